r"""Sensors: what a gyrocompass, a rate gyro and a GNSS receiver deliver at each autopilot sample.

    heading   psi_m = psi + psi_w + b_psi + v_psi,   v_psi ~ N(0, heading_std^2)   [rad]
    yaw rate  r_m   = r + r_w + v_r,                 v_r ~ N(0, rate_std^2)        [rad/s]
    position  (x_m, y_m) = (x, y) + v_p,             v_p ~ N(0, position_std^2 I)  [m]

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

    @property
    def noisy(self) -> bool:
        return self.heading_std > 0 or self.rate_std > 0 or self.position_std > 0 or self.heading_bias_std > 0


class Sensors:
    """Measurements of a batch; ``rngs``: one Generator per replicate (the sensor stream)."""

    BLOCK = 256  #: samples drawn per replicate at a time

    def __init__(self, spec: SensorSpec, rngs):
        self.spec, self.rngs = spec, rngs
        self.bias = spec.heading_bias_std * np.array([g.standard_normal() for g in rngs])
        self.block, self.i, self.count = None, self.BLOCK, 0
        self.xy = None

    def _noise(self):
        if self.i == self.BLOCK:
            self.block = np.stack([g.standard_normal((self.BLOCK, 4)) for g in self.rngs], axis=1)
            self.i = 0
        v = self.block[self.i]
        self.i += 1
        return v

    def measure(self, x, y, psi, r):
        """(x_m, y_m, psi_m, r_m) of the true total position [m], heading [rad], rate [rad/s]."""
        s = self.spec
        v = self._noise()
        if self.count % s.position_every == 0:
            self.xy = (x + s.position_std * v[:, 0], y + s.position_std * v[:, 1])
        self.count += 1
        return (*self.xy, psi + self.bias + s.heading_std * v[:, 2], r + s.rate_std * v[:, 3])
