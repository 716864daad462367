r"""Forcing: the yaw disturbance w(t) of a batch, advanced by half steps in phasor form.

    w(t) = ramp(t) [ mean + sum_i c_i cos(omega_e,i t + phi_i) ]            [rad/s^2]

The phasors Z_i = exp(i (omega_e,i t + phi_i)) are rotated by exp(i omega_e,i dt/2) every half
step, so w is exact at every RK4 stage time (t, t + dt/2, t + dt) at the cost of two complex
multiplications per component and step, with no cosine evaluated in the loop.

ramp(t) = (1 - cos(pi t / t_ramp)) / 2 for t < t_ramp, then 1 (``waves.ramp`` [s]): the sea
builds up smoothly instead of striking a ship whose rudder and observer start from rest.
"""

from __future__ import annotations

import numpy as np

from shipmc.environment.waves import YawForcing


class Forcing:
    """w(t) of a :class:`~shipmc.environment.waves.YawForcing` on the half-step grid t_k = k dt / 2."""

    def __init__(self, f: YawForcing, dt: float, ramp: float = 0.0, with_elevation: bool = False):
        self.mean, self.c, self.a = f.mean, f.c, f.real.a if with_elevation else None
        self.Z = np.exp(1j * f.real.phi)
        self.R = np.exp(0.5j * dt * f.real.omega_e)
        self.active = self.c.size > 0 and np.any(self.c != 0)
        self.half, self.ramp, self.k = 0.5 * dt, ramp, 0
        self._cached = (-1, None)

    def gain(self):
        t = self.k * self.half
        return 0.5 * (1 - np.cos(np.pi * t / self.ramp)) if t < self.ramp else 1.0

    def value(self):
        """w at the current half step, computed once per half step (stage 4 and the next
        step's stage 1 share it)."""
        if self._cached[0] != self.k:
            g = self.gain()
            w = g * self.mean if not self.active else g * (self.mean + np.einsum("ij,ij->i", self.c, self.Z.real))
            self._cached = (self.k, w)
        return self._cached[1]

    def elevation(self):
        """Wave elevation at the ship [m] now (only with ``with_elevation``)."""
        if self.a is None or not self.a.size:
            return 0.0
        return self.gain() * np.einsum("ij,ij->i", self.a, self.Z.real)

    def half_step(self):
        self.k += 1
        if self.Z.size:
            self.Z *= self.R
