"""A lab's own parts for shipmc, outside the package (docs/extending.md)."""
import numpy as np

from shipmc.tracks import Track


class LosPd:
    """Heading PD autopilot for LOS guidance: delta_E = -(Kp e1 + Kd (r - psi_d')) [rad].

    Kp [-], Kd [s]; no internal state, no observer."""

    n_states, state_names, uses_eso = 0, (), False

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
        return (R * c, R * s, dR * c - R * s, dR * s + R * c,
                -2 * dR * s - R * c, 2 * dR * c - R * s)
