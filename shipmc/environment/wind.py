r"""Wind: mean wind plus gusts, as a yaw disturbance w(t) [rad/s^2].

Yaw moment (Fossen 2011, §8.1; Isherwood-type shape, [choice])::

    N_wind = 0.5 rho_a V_r^2 A_L L C_N(gamma_r),   C_N(gamma) = -c_N sin(2 gamma)

V_r, gamma_r: apparent wind speed [m/s] and the direction [rad] the apparent wind blows towards,
relative to the ship's course, from the true wind V (blowing towards gamma relative to the
course, 0 = along the course) and the ship's speed U:
V_r = |V (cos gamma, sin gamma) - (U, 0)|.  c_N = 0.1 [choice, typical of cargo-ship data],
A_L [m^2] the lateral windage area (ship config; default 0.1 L^2), rho_a = 1.226 kg/m^3.

Gusts: the Harris spectrum (Fossen 2011, eq. 8.5) of the along-wind speed,
S(f) = 4 kappa L_s V10 / (2 + (L_s f / V10)^2)^(5/6) [m^2/s^2 / Hz], kappa = 0.0026, L_s = 1800 m,
realised as a sum of cosines (random phases per replicate, like the waves), f in
[0.001, 0.5] Hz.  The moment is linearised in the gust: N = N(V) + dN/dV v(t), so w(t) keeps the
sum-of-cosines form of the wave forcing.  The apparent-wind angle is taken on the nominal course,
like the waves' encounter angle.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shipmc.environment.waves import Realisation, YawForcing

RHO_AIR = 1.226  # kg/m^3


def harris(f, V10, kappa=0.0026, Ls=1800.0):
    """Harris gust spectrum [m^2/s^2 per Hz] at frequency f [Hz]."""
    return 4 * kappa * Ls * V10 / (2 + (Ls * f / V10) ** 2) ** (5 / 6)


@dataclass(frozen=True)
class Wind:
    """Wind settings (from the ``wind`` config group)."""

    speed: float  #: mean true wind speed [m/s]
    gamma: float  #: direction the wind blows towards, relative to the course [rad]
    gusts: bool  #: Harris-spectrum gusts on
    n_components: int  #: gust components
    c_N: float  #: yaw-moment coefficient amplitude [-]


def yaw_moment(V, gamma, U, A_L, L, c_N):
    """Wind yaw moment [N m] for true wind V [m/s] towards gamma [rad], ship speed U [m/s]."""
    vx, vy = V * np.cos(gamma) - U, V * np.sin(gamma)
    gr = np.arctan2(vy, vx)
    return 0.5 * RHO_AIR * (vx * vx + vy * vy) * A_L * L * (-c_N * np.sin(2 * gr))


def gusts(V10, n, rngs, f_lo=0.001, f_hi=0.5):
    """Gust components per replicate: frequency f [Hz] jittered in n equal bins, speed amplitude
    [m/s] sqrt(2 S(f) df), phase [rad]; arrays (N, n)."""
    df = (f_hi - f_lo) / n
    draws = np.stack([r.random(2 * n) for r in rngs])
    f = f_lo + df * (np.arange(n) + draws[:, :n])
    return f, np.sqrt(2 * harris(f, V10) * df), 2 * np.pi * draws[:, n:]


def wind_forcing(wind: Wind, ship, A_L: float, rngs) -> YawForcing:
    """Mean plus linearised-gust yaw forcing per replicate (one Generator each)."""
    N = len(rngs)
    I = ship.yaw_inertia
    args = (wind.gamma, ship.U, A_L, ship.L, wind.c_N)
    mean = np.full(N, yaw_moment(wind.speed, *args) / I)
    n = wind.n_components if (wind.gusts and wind.speed > 0) else 0
    if n == 0:
        z = np.zeros((N, 0))
        return YawForcing(mean, z, Realisation(z, z, z, z))
    f, amp, phi = gusts(wind.speed, n, rngs)
    dV = 1e-3 * max(wind.speed, 1.0)
    slope = (yaw_moment(wind.speed + dV, *args) - yaw_moment(wind.speed - dV, *args)) / (2 * dV)
    omega = 2 * np.pi * f
    real = Realisation(omega, omega, np.zeros_like(f), phi)
    return YawForcing(mean, slope * amp / I, real)


def combine(*forcings: YawForcing) -> YawForcing:
    """One forcing from several: means add, components are concatenated."""
    cat = lambda name: np.concatenate([getattr(f.real, name) for f in forcings], axis=1)  # noqa: E731
    return YawForcing(
        sum(f.mean for f in forcings),
        np.concatenate([f.c for f in forcings], axis=1),
        Realisation(cat("omega"), cat("omega_e"), cat("a"), cat("phi")),
    )
