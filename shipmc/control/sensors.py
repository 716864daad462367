r"""Sensors: what a gyrocompass, a rate gyro and a GNSS receiver deliver at each autopilot sample.

    heading   psi_m = psi + psi_w + b_psi + g_psi + v_psi,   v_psi ~ N(0, heading_std^2)   [rad]
              g_psi as b_p, at every autopilot sample Ts, with heading_gm_std and heading_gm_tau
    yaw rate  r_m   = r + r_w + v_r,                 v_r ~ N(0, rate_std^2)        [rad/s]
    position  (x_m, y_m) = (x, y) + b_p + v_p,       v_p ~ N(0, position_std^2 I)  [m]
              b_p(t_k+1) = phi b_p(t_k) + sqrt(1 - phi^2) position_gm_std n_k,  phi = exp(-dt_p / tau)
    velocity  (vx_m, vy_m) = (vx, vy) + b_v + v_v,   v_v ~ N(0, velocity_std^2 I)  [m/s]
              b_v as b_p, with velocity_gm_std and velocity_gm_tau

b_p: the slow part of the GNSS error, a first-order Gauss-Markov (Ornstein-Uhlenbeck) process per
axis with standard deviation ``position_gm_std`` and correlation time ``position_gm_tau`` (dt_p: the
GNSS update period; b_p starts from its stationary distribution).  Single-frequency GNSS position
error is mostly slow: it is correlated over minutes, and a white-noise model of the same size
overstates its fast part (Soundy et al. 2020, Sensors 20(21) 6050, fit an Ornstein-Uhlenbeck
process to days of stationary L1 GPS positions; Wilson's measured autocorrelation of horizontal
errors bends near one minute and decays over tens of minutes, www.erols.com/dlwilson/gpscorr.htm).

The velocity is the receiver's Doppler ground velocity (the speed and course over ground of NMEA
RMC/VTG), at the fixes' rate.  Velocity accuracy of a current single-frequency receiver: 0.05 m/s
(u-blox NEO-M8 data sheet, UBX-15031086, "velocity accuracy 0.05 m/s", 50 % at 30 m/s; 0.1 kn =
0.05 m/s for marine receivers' SOG): ``sensors=marine`` takes 0.05 m/s white per axis and a slow
part of 0.02 m/s over 60 s [choice: multipath and the atmosphere change the Doppler bias slowly;
no figure for it is published beside the total].  ``sensors.velocity`` says whether the
receiver outputs it at all (false: a receiver of positions only); with it, ``velocity_std =
velocity_gm_std = 0`` is an exact velocity (a study of the other errors).

The heading sensor's error is mostly slow, as a gyrocompass's or a fibre-optic gyro (FOG)
compass's is: g_psi, a Gauss-Markov process at every autopilot sample (Ts), carries the stated
heading accuracy, and the white part is only the output's short-term noise.  IMO Res. A.424(XI)
(performance standards for gyro-compasses) bounds the settle-point error at +-0.75 deg sec(latitude)
and sets it as the slow error of a Schuler-tuned compass, not sample-to-sample scatter.
``sensors=marine`` [choice, the FOG class, no single data sheet read here]: g_psi of 0.1 deg over
600 s (a FOG compass's "0.1 deg secant latitude" accuracy), 0.01 deg white, and a rate of turn of
0.002 deg/s white (a navigation-grade FOG's angle random walk of about 0.05 deg/sqrt(h) seen at
10 Hz: 0.05 / 60 deg/sqrt(s) x sqrt(5 Hz)).  A white heading error of 0.1 deg at 10 Hz, the old
default, moves the rudder at every sample and is no heading sensor's spectrum.

psi, r: the low-frequency state; psi_w, r_w: the wave-frequency yaw motion (``sea``); b_psi: a
constant compass bias per replicate, b_psi ~ N(0, heading_bias_std^2) (0 by default).  The
position is the GNSS antenna's, updated every ``position_every`` samples and held in between.
Every replicate draws its noise from its own generator on its own stream (``montecarlo``), in
blocks of samples, so replicate i sees the same noise whatever the batch, and the other streams
(sea, model, start) are untouched.  ``ideal`` sensors (all stds 0) build no Sensors: the
autopilot reads the true total motion.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class SensorSpec:
    """Noise levels (from the ``sensors`` config group), SI units."""

    heading_std: float  #: gyrocompass white noise [rad]
    rate_std: float  #: rate-gyro white noise [rad/s]
    position_std: float  #: GNSS white noise per axis [m]
    heading_bias_std: float  #: spread of the constant compass bias [rad]
    position_every: int  #: GNSS update every n autopilot samples
    position_gm_std: float = 0.0  #: stationary std of the slow (Gauss-Markov) GNSS error per axis [m]
    position_gm_phi: float = 0.0  #: its correlation from one GNSS update to the next, exp(-dt_p/tau) [-]
    velocity: bool = False  #: whether the receiver outputs its (Doppler) ground velocity
    velocity_std: float = 0.0  #: GNSS (Doppler) velocity white noise per axis [m/s]
    velocity_gm_std: float = 0.0  #: its slow (Gauss-Markov) part per axis [m/s]
    velocity_gm_phi: float = 0.0  #: its correlation from one update to the next [-]
    heading_gm_std: float = 0.0  #: stationary std of the slow (Gauss-Markov) heading error [rad]
    heading_gm_phi: float = 0.0  #: its correlation from one autopilot sample to the next [-]

    @property
    def noisy(self) -> bool:
        return (
            self.heading_std > 0
            or self.rate_std > 0
            or self.position_std > 0
            or self.heading_bias_std > 0
            or self.heading_gm_std > 0
            or self.position_gm_std > 0
            or self.velocity
        )


class NormalBlocks:
    """Standard normals (N, width) per call, one row of each replicate's own Generator, drawn in
    blocks of ``BLOCK`` calls (so that replicate i sees the same numbers whatever the batch)."""

    BLOCK = 256

    def __init__(self, rngs, width: int):
        self.rngs, self.width = rngs, width
        self.block, self.i = None, self.BLOCK

    def next(self):
        if self.i == self.BLOCK:
            self.block = np.stack([g.standard_normal((self.BLOCK, self.width)) for g in self.rngs], axis=1)
            self.i = 0
        v = self.block[self.i]
        self.i += 1
        return v


class GaussMarkov:
    """A first-order Gauss-Markov error (axes, N) per axis of stationary std ``std``, correlation
    ``phi`` from one update to the next, started stationary; ``rngs``: one Generator per replicate."""

    def __init__(self, std: float, phi: float, rngs, axes: int = 2):
        self.std, self.phi = std, phi
        self.b = std * np.stack([g.standard_normal(axes) for g in rngs], axis=1)
        self.noise = NormalBlocks(rngs, axes)

    def step(self):
        """The error at this update, then advanced to the next."""
        b = self.b
        self.b = self.phi * b + np.sqrt(1 - self.phi**2) * self.std * self.noise.next().T
        return b


class Sensors:
    """Measurements of a batch; ``rngs``: one Generator per replicate (the sensor stream)."""

    def __init__(self, spec: SensorSpec, rngs, gm_rngs=None, velocity_rngs=None, heading_rngs=None):
        """``gm_rngs``: one Generator per replicate for the Gauss-Markov position error,
        ``velocity_rngs`` for the velocity's errors and ``heading_rngs`` for the slow heading error
        (streams of their own, so that the other noises are the same with and without them)."""
        self.spec = spec
        self.bias = spec.heading_bias_std * np.array([g.standard_normal() for g in rngs])
        self.white, self.count = NormalBlocks(rngs, 4), 0
        self.xy, self.v, self.fresh = None, None, False
        self.gm = GaussMarkov(spec.position_gm_std, spec.position_gm_phi, gm_rngs) if spec.position_gm_std > 0 else None
        self.v_gm = self.v_white = None
        if spec.velocity:
            # the white part first on the stream, then the Gauss-Markov one's start and steps
            self.v_white = NormalBlocks(velocity_rngs, 2)
            self.v_gm = GaussMarkov(spec.velocity_gm_std, spec.velocity_gm_phi, velocity_rngs)
        self.psi_gm = None
        if spec.heading_gm_std > 0:
            self.psi_gm = GaussMarkov(spec.heading_gm_std, spec.heading_gm_phi, heading_rngs, 1)

    def measure(self, x, y, psi, r, vx=None, vy=None):
        """(x_m, y_m, psi_m, r_m) of the true total position [m], heading [rad], rate [rad/s]; with
        a velocity output the fix's ground velocity (vx_m, vy_m) [m/s] of the true (vx, vy) is
        ``self.v`` after the call, held between fixes like the position."""
        s = self.spec
        v = self.white.next()
        self.fresh = self.count % s.position_every == 0  # a new fix at this sample
        if self.fresh:
            self.xy = (x + s.position_std * v[:, 0], y + s.position_std * v[:, 1])
            if self.gm is not None:
                b = self.gm.step()
                self.xy = (self.xy[0] + b[0], self.xy[1] + b[1])
            if self.v_gm is not None:
                n, b = self.v_white.next(), self.v_gm.step()
                self.v = (vx + s.velocity_std * n[:, 0] + b[0], vy + s.velocity_std * n[:, 1] + b[1])
        self.count += 1
        psi_m = psi + self.bias + s.heading_std * v[:, 2]
        if self.psi_gm is not None:
            psi_m = psi_m + self.psi_gm.step()[0]
        return (*self.xy, psi_m, r + s.rate_std * v[:, 3])
