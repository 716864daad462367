r"""Waves: sea spectra, encounter frequency, seeded realisations and the yaw disturbance w(t).

Pierson-Moskowitz spectrum (paper eq. 38, 40; docs/model.md, Two seas)::

    S(omega) = A omega^-5 exp(-B omega^-4),  A = 8.1e-3 g^2,  B = 3.11 / Hs^2     [m^2 s]
    omega_p  = (4 B / 5)^(1/4) = 1.2559 / sqrt(Hs)                                [rad/s]
    m0       = A / (4 B) = 1.0025 Hs^2 / 16,   so 4 sqrt(m0) = 1.0013 Hs
    (the paper's 3.11 rounds 4 A / g^2 = 3.118, which would make 4 sqrt(m0) = Hs exact)

Encounter frequency (Fossen, MSS ``encounter.m``): omega_e = omega - omega^2 U cos(chi) / g,
chi = 0 following seas, 180 deg head seas.  The paper's eq. 39 uses the opposite angle origin.

Other spectra behind the same contract (``shipmc.base.contracts.Spectrum``): JONSWAP and the ITTC
two-parameter spectrum; ``waves.spectrum=jonswap`` selects, ``waves.spectrum._target_=...`` a
user's own.

Realisation per replicate: eta(t) = sum_i a_i cos(omega_e,i t + phi_i), a_i = sqrt(2 S(omega_i) dw),
omega_i jittered uniformly inside equal bins of [f_lo, f_hi] * omega_p, phi_i uniform.

The calibrated wave-to-yaw models below act as a yaw disturbance w(t) at a fixed encounter angle
[choice]: chi is the wave direction relative to the track's mean course; on the paper's
sinusoid the heading swings +-20.7 deg about it, and the change of encounter frequency and of
the yaw-moment transfer with heading is neglected, so that the forcing is an exact sum of
cosines advanced by phasor rotation.  ``physical`` (the default, ``shipmc.environment.sea``) is the sea
acting through the hull with an encounter that follows the ship.

Yaw disturbance w(t) [rad/s^2] (the paper says nothing; docs/model.md, Two seas):

* ``equivalent_rudder`` (``scenario=paper``, calibrated to the paper's rudder response): the wave acts like
  a rudder angle proportional to the elevation at the ship: w = b * k_eta * eta(t),
  k_eta [rad/m] from ``rudder_deg_per_m``.
* ``froude_krylov``: first-order Froude-Krylov yaw moment on a box L x B x d, closed form
  (derived by integrating the undisturbed pressure rho g a e^{kz} cos(...) over the box sides):
  N = 4 rho g a D(k) [ sin(k_y B/2) G(k_x, L/2) - sin(k_x L/2) G(k_y, B/2) ],
  D(k) = (1 - e^{-k d}) / k, G(q, l) = sin(q l)/q^2 - l cos(q l)/q, k_x = k cos chi,
  k_y = k sin chi; long-wave limit (1/24) rho g d B L (L^2 - B^2) a k^2 sin(2 chi).
  w = N / I_zz (rigid plus added yaw inertia, see ``vessel.Ship.yaw_inertia``).
* ``mean_drift``: second-order mean yaw moment, Daidola coefficients
  C_N(x) = -0.11 + 0.68 x - 0.79 x^2 + 0.21 x^3, x = wavelength / L,
  N = sum_i 0.5 rho g L^2 sin(chi) C_N(x_i) a_i^2, a constant per replicate (x clipped at the
  cubic's minimum 1.956, ``daidola_cn``).
* ``none``: the sea is realised (elevation recorded) but does not act on yaw.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Annotated as A

import numpy as np

from shipmc.base.errors import ConfigError
from shipmc.base.ranges import between
from shipmc.plants.vessel import RHO_WATER, Ship

G = 9.81  # m/s^2


def pm_spectrum(omega, Hs):
    """Pierson-Moskowitz spectrum S(omega) [m^2 s] for significant wave height Hs [m]."""
    omega = np.asarray(omega, float)
    if Hs <= 0:
        return np.zeros_like(omega)
    A = 8.1e-3 * G**2
    B = 3.11 / Hs**2
    with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
        S = A * omega**-5.0 * np.exp(-B * omega**-4.0)
    return np.where(omega > 0, S, 0.0)


def pm_peak_frequency(Hs):
    """PM peak frequency omega_p = (4B/5)^(1/4) [rad/s] (paper eq. 40)."""
    return (0.8 * 3.11 / np.asarray(Hs, float) ** 2) ** 0.25


def encounter_frequency(omega, U, chi):
    """Encounter frequency omega_e = omega - omega^2 U cos(chi) / g [rad/s]; chi [rad], 0 = following."""
    return omega - omega**2 * U * np.cos(chi) / G


class PiersonMoskowitz:
    """The paper's PM spectrum (eq. 38) for significant wave height Hs [m]."""

    def __init__(self, Hs: A[float, between(0, 20, "m")]):
        self.Hs = float(Hs)
        self.peak_frequency = float(pm_peak_frequency(Hs)) if Hs > 0 else 0.0

    def __call__(self, omega):
        return pm_spectrum(omega, self.Hs)


def dnv_gamma(Hs, Tp):
    """DNV-RP-C205's peak enhancement for Hs [m], Tp [s]."""
    if Hs <= 0:
        return 1.0
    r = Tp / np.sqrt(Hs)
    return 5.0 if r <= 3.6 else (float(np.exp(5.75 - 1.15 * r)) if r < 5 else 1.0)


class Jonswap:
    r"""JONSWAP (DNV-RP-C205 §3.5.5), Hs [m], peak period Tp [s] (None: the PM peak of Hs), peak
    enhancement gamma [-] (None: DNV's rule, gamma = 5 for Tp/sqrt(Hs) <= 3.6,
    exp(5.75 - 1.15 Tp/sqrt(Hs)) up to 5, 1 beyond; at the PM peak Tp/sqrt(Hs) = 5.0, so the
    default is PM; a younger sea, e.g. Tp = 3.6 sqrt(Hs), gets gamma = 5)::

        S(w) = A_gamma S_PM(w) gamma^exp(-(w - wp)^2 / (2 sigma^2 wp^2)),
        S_PM(w) = 5/16 Hs^2 wp^4 w^-5 exp(-5/4 (wp/w)^4),  A_gamma = 1 - 0.287 ln(gamma),
        sigma = 0.07 (w <= wp), 0.09 (w > wp)

    A_gamma keeps 4 sqrt(m0) = Hs to about 1 % for 1 <= gamma <= 7 (the range admitted); gamma = 1
    is PM.  Tp (and the ITTC spectrum's T1) admitted from 1 to 30 s [choice]: every wind sea and
    swell (DNV-RP-C205's scatter diagrams reach Tp of about 20 s, long swell 25 s), where a period
    of 1e-9 s or 1e9 s put the whole spectrum outside any finite frequency grid.
    """

    def __init__(
        self,
        Hs: A[float, between(0, 20, "m")],
        Tp: A[float | None, between(1, 30, "s", "or null: from Hs")] = None,
        gamma: A[float | None, between(1, 7, note="or null: DNV's from Hs, Tp")] = None,
    ):
        self.Hs = float(Hs)
        self.peak_frequency = (2 * np.pi / Tp if Tp else float(pm_peak_frequency(Hs))) if Hs > 0 else 0.0
        self.gamma = (
            float(gamma) if gamma is not None else dnv_gamma(Hs, 2 * np.pi / self.peak_frequency if Hs > 0 else 0)
        )

    def __call__(self, omega):
        w = np.asarray(omega, float)
        if self.Hs <= 0:
            return np.zeros_like(w)
        wp = self.peak_frequency
        with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
            pm = 5 / 16 * self.Hs**2 * wp**4 * w**-5.0 * np.exp(-1.25 * (wp / w) ** 4)
            sigma = np.where(w <= wp, 0.07, 0.09)
            peak = self.gamma ** np.exp(-((w - wp) ** 2) / (2 * sigma**2 * wp**2))
            S = (1 - 0.287 * np.log(self.gamma)) * pm * peak
        return np.where(w > 0, S, 0.0)


class ITTC:
    r"""ITTC two-parameter spectrum (15th ITTC, 1978), Hs [m], mean period T1 [s] (None: the
    PM value 1.086^-1 * 2 pi / wp ... i.e. T1 = 0.772 Tp of the PM peak)::

        S(w) = 173 Hs^2 T1^-4 w^-5 exp(-691 T1^-4 w^-4),   peak at (4 * 691 / 5)^(1/4) / T1,
        m0 = 173 Hs^2 / (4 * 691) = 0.0626 Hs^2, so 4 sqrt(m0) = 1.0008 Hs
    """

    def __init__(
        self, Hs: A[float, between(0, 20, "m")], T1: A[float | None, between(1, 30, "s", "or null: from Hs")] = None
    ):
        self.Hs = float(Hs)
        if Hs > 0 and not T1:
            T1 = 0.772 * 2 * np.pi / float(pm_peak_frequency(Hs))
        self.T1 = T1
        self.peak_frequency = (4 * 691 / 5) ** 0.25 / T1 if Hs > 0 else 0.0

    def __call__(self, omega):
        w = np.asarray(omega, float)
        if self.Hs <= 0:
            return np.zeros_like(w)
        with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
            S = 173 * self.Hs**2 / self.T1**4 * w**-5.0 * np.exp(-691 / self.T1**4 * w**-4.0)
        return np.where(w > 0, S, 0.0)


@dataclass(frozen=True)
class SeaState:
    """Sea-state parameters. chi [rad] encounter angle (0 following, pi head seas); the spectrum
    (any ``contracts.Spectrum``) carries Hs; components span [f_lo, f_hi] x its peak frequency."""

    spectrum: object
    chi: float
    n_components: int = 64
    f_lo: float = 0.5  #: lowest frequency as a multiple of omega_p
    f_hi: float = 5.0  #: highest frequency as a multiple of omega_p

    @property
    def Hs(self) -> float:
        return self.spectrum.Hs

    @property
    def omega_p(self) -> float:
        return self.spectrum.peak_frequency

    def density(self, omega):
        return self.spectrum(omega)


@dataclass
class Realisation:
    """Wave components of a batch of replicates, arrays of shape (N, n).

    omega: wave frequency [rad/s], omega_e: encounter frequency [rad/s], a: amplitude [m],
    phi: phase [rad].
    """

    omega: np.ndarray
    omega_e: np.ndarray
    a: np.ndarray
    phi: np.ndarray

    def elevation(self, t):
        """eta(t) [m] at the ship for scalar t, shape (N,)."""
        return np.sum(self.a * np.cos(self.omega_e * t + self.phi), axis=-1)


def realise(sea: SeaState, U: float, rngs) -> Realisation:
    """One realisation per replicate; ``rngs`` is a sequence of numpy Generators (one per replicate)."""
    n = sea.n_components
    N = len(rngs)
    if sea.Hs <= 0 or n == 0:
        z = np.zeros((N, max(n, 0)))
        return Realisation(z, z.copy(), z.copy(), z.copy())
    lo, hi = sea.f_lo * sea.omega_p, sea.f_hi * sea.omega_p
    dw = (hi - lo) / n
    edges = lo + dw * np.arange(n)
    draws = np.stack([r.random(2 * n) for r in rngs])  # per replicate: jitter then phase
    omega = edges + dw * draws[:, :n]
    phi = 2 * np.pi * draws[:, n:]
    a = np.sqrt(2 * sea.density(omega) * dw)
    return Realisation(omega, encounter_frequency(omega, U, sea.chi), a, phi)


def fk_box_yaw_moment_rao(omega, chi, ship: Ship):
    """First-order Froude-Krylov yaw moment per unit wave amplitude on a box [N m / m].

    Deep water, k = omega^2 / g. Sign: positive moment turns the bow to starboard when the
    crest is at the ship's centre.
    """
    k = omega**2 / G
    kx, ky = k * np.cos(chi), k * np.sin(chi)
    depth = -np.expm1(-k * ship.d) / k
    hx, hy = kx * (ship.L / 2), ky * (ship.B / 2)
    sx, sy = np.sin(hx), np.sin(hy)  # each sine serves both terms

    def gfun(q, l, ql, s, c):
        # sin(q l)/q^2 - l cos(q l)/q, with its series q l^3/3 where q l is small
        small = np.abs(ql) < 1e-3
        qs = np.where(small, 1.0, q)
        exact = s / qs**2 - l * c / qs
        return np.where(small, q * l**3 / 3 * (1 - ql**2 / 10), exact)

    return (
        4
        * RHO_WATER
        * G
        * depth
        * (sy * gfun(kx, ship.L / 2, hx, sx, np.cos(hx)) - sx * gfun(ky, ship.B / 2, hy, sy, np.cos(hy)))
    )


DAIDOLA_X_MAX = 1.956  #: the cubic's minimum; beyond it C_N grows without bound (C_N(5) = 9.8)


def daidola_cn(x):
    """Daidola's mean-drift yaw-moment coefficient C_N(wavelength / L), x clipped to
    [0, DAIDOLA_X_MAX].  The sources available here give the cubic without its fitted range; past
    its minimum it is meaningless (C_N(3) = 0.49, C_N(5) = 9.8, so the drift would not even be
    monotonic in Hs), so longer waves keep C_N(1.956) = -0.23 instead of a vanishing drift: one
    reason the physical sea (``shipmc.environment.sea``) uses Ursell's reflection factor instead."""
    x = np.clip(x, 0.0, DAIDOLA_X_MAX)
    return -0.11 + 0.68 * x - 0.79 * x**2 + 0.21 * x**3


@dataclass
class YawForcing:
    """w(t) = mean + sum_i c_i cos(omega_e,i t + phi_i) [rad/s^2], arrays (N,), (N, n)."""

    mean: np.ndarray
    c: np.ndarray
    real: Realisation


def yaw_forcing(model, real: Realisation, sea: SeaState, ship: Ship, b, rudder_deg_per_m: float = 0.0) -> YawForcing:
    """The yaw disturbance of a realisation under one of the wave-to-yaw models (module doc).

    ``model`` is a name, or a ``contracts.YawModel`` (a user's wave-to-yaw model, built from
    ``waves.yaw_model._target_``; b [1/s^2] per replicate)."""
    if callable(model):
        return model(real, sea, ship, b)
    N = real.a.shape[0]
    zero = np.zeros(N)
    if model == "none":
        return YawForcing(zero, np.zeros_like(real.a), real)
    if model == "equivalent_rudder":
        k_eta = np.deg2rad(rudder_deg_per_m)
        return YawForcing(zero, np.asarray(b)[:, None] * k_eta * real.a if np.ndim(b) else b * k_eta * real.a, real)
    if model == "froude_krylov":
        return YawForcing(zero, fk_box_yaw_moment_rao(real.omega, sea.chi, ship) * real.a / ship.yaw_inertia, real)
    if model == "mean_drift":
        wavelength = 2 * np.pi * G / np.where(real.omega > 0, real.omega, np.inf) ** 2
        N_mean = np.sum(
            0.5 * RHO_WATER * G * ship.L**2 * np.sin(sea.chi) * daidola_cn(wavelength / ship.L) * real.a**2, axis=-1
        )
        return YawForcing(N_mean / ship.yaw_inertia, np.zeros_like(real.a), real)
    raise ConfigError(
        f"waves.yaw_model: unknown '{model}'; allowed: equivalent_rudder, froude_krylov, mean_drift, none"
    )
