"""A lab's own parts for shipmc, outside the package (docs/extending.md)."""

import numpy as np

from shipmc.base.contracts import Loads
from shipmc.control.controllers import Tune
from shipmc.control.tracks import Track
from shipmc.environment.waves import YawForcing


class LosPd:
    """Heading PD autopilot for LOS guidance: delta_E = -(Kp e1 + Kd (r - psi_d')) [rad].

    Kp [-], Kd [s]; no internal state, no observer."""

    n_states, uses_eso = 0, False
    label, colour = "LOS-PD", "#17becf"  # its name and colour in tables, figures and recordings
    #: what pipelines.tune searches (log-uniform): a heading loop from very soft to stiff
    SEARCH = {"Kp": Tune(0.05, 20.0), "Kd": Tune(1.0, 500.0)}

    def __init__(self, Kp: float = 1.0, Kd: float = 60.0):
        self.Kp, self.Kd = Kp, Kd

    def bind(self, ship):  # the nominal ship model, here unused
        return self

    def init(self, sig):
        return np.zeros((0, sig.e1.shape[0]))

    def __call__(self, sig, states):
        delta_E = -(self.Kp * sig.e1 + self.Kd * (sig.r - sig.psi_d_dot))
        return delta_E, states, {}


class Spiral(Track):
    """Archimedean spiral r = r0 + a theta [m] entered at (r0, 0) heading east, parameter theta [rad]."""

    def __init__(self, r0: float = 3000.0, a: float = 150.0, turns: float = 0.5):
        self.r0, self.a = r0, a
        self.sigma_end = 2 * np.pi * turns

    def curve(self, t):
        R, c, s = self.r0 + self.a * t, np.cos(t), np.sin(t)
        dR = self.a
        return (R * c, R * s, dR * c - R * s, dR * s + R * c, -2 * dR * s - R * c, 2 * dR * c - R * s)


class WeakRudder:
    """Truth model whose rudder is weaker than the design model thinks: r' as Norrbin but with
    b_true = factor * b (model mismatch the ESO must absorb). factor [-]."""

    def __init__(self, factor: float = 0.7):
        self.factor = factor

    def bind(self, batch):  # the configured ship's per-replicate Norrbin data
        self.batch = batch
        return self

    def yaw_accel(self, r, delta, w):
        return self.batch.yaw_accel(r, self.factor * delta, w)


class SteadyMoment:
    """Wave-to-yaw model of a constant yaw disturbance w [rad/s^2] (e.g. an unbalanced thrust)."""

    def __init__(self, w: float = 2e-4):
        self.w = w

    def __call__(self, real, sea, ship, b):
        N = real.a.shape[0]
        return YawForcing(np.full(N, self.w), np.zeros_like(real.a), real)


class SteadySway:
    """A sea acting through the hull as a constant sway force Y [N] (``contracts.SeaModel``), with
    no wave-frequency motion: a steady beam wind or current load, say. ``sway_inertia``: a yaw-only
    plant gets the sway state the force drives."""

    sway_inertia = True

    def __init__(self, Y: float = 1e5):
        self.Y = Y

    def bind(self, real, ship, theta_w, dt):  # the batch: one row of the realisation per replicate
        N = real.a.shape[0]
        self.psi_w = self.r_w = self.eta = np.zeros(N)
        self.force = np.full(N, self.Y)
        return self

    def update(self, X, t, gain):
        return Loads(Y=gain * self.force)

    def wf_yaw_std(self, sea, ship, betas):  # no wave-frequency yaw for the wave filter to remove
        return np.zeros(np.size(betas))
