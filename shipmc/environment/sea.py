r"""The physical sea: wave loads from the hull, superposed as in marine-control practice.

Superposition (Fossen 2011, Handbook of Marine Craft Hydrodynamics and Motion Control, ch. 10-11):
the low-frequency (LF) manoeuvring model (Nomoto/Norrbin plus servo) is driven by the rudder and
by slowly varying loads, here the second-order wave drift (mean plus slowly varying part) in yaw
and sway; the wave-frequency (WF) yaw motion is the linear response of the hull to the
first-order wave moment and is added to the LF motion.  The total is what the ship does and what
the sensors see (``shipmc.control.sensors``).  Loads and motions (SI units)::

    phase of component i at the ship   Theta_i = omega_i t - k_i (x cos theta_w + y sin theta_w) + phi_i
    relative wave direction            beta = wrap(theta_w - psi)    (0: following, pi: head seas)
    encounter frequency                omega_e,i = omega_i - k_i U cos(beta),  k_i = omega_i^2 / g

    The hull model (``waves.sea.hydro``) gives each component's WF yaw per unit amplitude and its drift
    coefficient: the hull's data (``hydro.DataHull``: the ship's or the S175's yaw motion RAO and
    drift coefficients, Froude-scaled, ``shipmc/environment/hydro.py``; the default sea), or the closed forms
    of the box below (``BoxHull``, ``waves.sea.hydro=box``).  Box:

    WF yaw      psi_w = Re sum_i a_i N_i(beta) H(omega_e,i) e^{i Theta_i}              [rad]
                r_w   = Re sum_i i omega_e,i a_i N_i(beta) H(omega_e,i) e^{i Theta_i}  [rad/s]
                N_i: first-order Froude-Krylov yaw moment per unit amplitude on the box L x B x d
                (``waves.fk_box_yaw_moment_rao``) [N m / m];  H = 1 / (I_z (-omega_e^2 + i omega_e / T))
                the yaw response of the hull (rigid plus added inertia I_z, ``vessel.Ship.yaw_inertia``,
                with the Nomoto damping I_z / T), |omega_e| >= omega_e,min.
    drift       F_2(t) = 1/2 rho g G(beta) |sum_i a_i R(k_i d) e^{i Theta_i}|^2      (Newman)
                sway force with G = G_y [m], yaw moment with G = G_N [m^2]; its time mean is the
                mean drift sum_i 1/2 rho g G R_i^2 a_i^2, its difference-frequency terms the slowly
                varying drift (Newman's approximation in the geometric-mean form
                T_ij = sqrt(T_ii T_jj), which turns the double sum into one sum of phasors).
                G(beta): Faltinsen's (1990, Sea Loads, §5.6) short-wave asymptote of the mean drift,
                integral of sin^2(angle between the waterline and the wave) n dl over the lit side of
                the waterline y = +-B/2 (1 - |2x/L|^p), p = C_wp / (1 - C_wp), C_wp = (1 + 2 Cb) / 3;
                R(kd): Ursell's (1947) reflection coefficient of a vertical barrier of draught d in
                deep water, pi I1(kd) / sqrt(pi^2 I1(kd)^2 + K1(kd)^2): 1 for short waves, (pi/2)(kd)^2
                for long ones, so the drift vanishes smoothly with kd (no fitted polynomial).
                (the data: the same form for the positive and the negative parts of each coefficient,
                ``hydro.DataHull.drift``)
    into the LF model   yaw:  w = N_2 / I_z [rad/s^2];   sway: the force F_2y drives a sway state
                through the hull's inertia on a yaw-only plant (``waves.sea.sway_inertia``, the default,
                ``clarke.DriftSway``), or a quasi-static drift velocity v_d = F_2y / |Y_v| [m/s]
                (Clarke's (1983) linear sway damping Y_v = -1/2 rho L^2 U pi (d/L)^2 (1 + 0.4 Cb B/d),
                ``clarke.sway_damping``) added to the kinematics across the heading; on a 3-DOF plant
                (``ship.model=mmg|clarke``) the force F_2y drives its own sway.

Modelling choices: unidirectional sea, deep water; diffraction of the first-order moment, the
WF sway motion and the Munk moment are neglected; the surge drift (added resistance) acts only
with ``waves.sea.speed_loss`` (the data's surge drift coefficient, the box's Faltinsen integral
G_x), and then its time mean only, at the heading and surge speed of the last transfer update
(the data's table linear between its speeds; the encounter and the other tables stay at U), into the surge
state of ``clarke.DriftSway`` or of a 3-DOF plant: the ship's surge time constant (173 s for YULONG,
``shipmc/plants/propulsion.py``) filters the slowly varying part, which is left out; the
sea builds up with the same ramp as the calibrated sea (second-order loads with its square), but
for the mean added resistance, in full from t = 0 as the surge starts at its settled speed.
The phases are exact at every step (the encounter follows the ship's position and heading);
the heading-dependent transfer N_i(beta) H(omega_e,i) is re-evaluated every ``transfer_every``
steps (``waves.sea.transfer_update``, 2 s by default): the heading turns by at most 0.3 deg/s on the
built-in tracks, so beta moves by less than a degree between updates (and it costs a fifth of a
step's time at 1 s).
The drift loads are held over an integration step.  The phases are accumulated in double
precision and wrapped every transfer update; their cosines and sines are taken in single
precision (relative error about 1e-7 of every load and motion, far below the modelling error).
"""

from __future__ import annotations

from dataclasses import replace
from functools import partial
from pathlib import Path
from typing import Annotated as A

import numpy as np
from scipy.special import i1, k1

from shipmc.base.batchmath import wrap
from shipmc.base.contracts import Loads
from shipmc.base.errors import ConfigError
from shipmc.base.ranges import positive
from shipmc.environment import hydro as hydro_data
from shipmc.environment.waves import G, Realisation, SeaState, fk_box_yaw_moment_rao
from shipmc.plants.clarke import sway_damping
from shipmc.plants.vessel import RHO_WATER, Ship

#: rad/s, the box's default floor of |omega_e| in the WF response (components almost riding with the
#: ship; ``waves.sea.omega_e_min``)
OMEGA_E_MIN = 0.05


def ursell_reflection(kd):
    """Reflection coefficient [-] of a vertical barrier of draught d in deep water (Ursell 1947)."""
    kd = np.asarray(kd, float)
    a = np.pi * i1(kd)
    return a / np.sqrt(a * a + k1(kd) ** 2)


def waterline(ship: Ship, n: int = 2000):
    """Closed waterline polygon (x forward, y starboard) [m]: y = +-B/2 (1 - |2x/L|^p)."""
    cwp = (1 + 2 * ship.Cb) / 3
    p = cwp / (1 - cwp)
    x = np.linspace(-ship.L / 2, ship.L / 2, n + 1)
    y = ship.B / 2 * (1 - np.abs(2 * x / ship.L) ** p)
    # counter-clockwise seen with y to the right: starboard from stern to bow, port back
    return np.concatenate([x, x[::-1][1:]]), np.concatenate([y, -y[::-1][1:]])


def drift_geometry(xs, ys, beta):
    """Faltinsen's short-wave drift integrals of a closed waterline polygon (xs, ys) [m] for wave
    directions beta [rad] (relative to the bow): (G_x, G_y [m], G_N [m^2]) with
    F = 1/2 rho g a^2 G.  Segment midpoints are lit when the wave runs into their outside face."""
    x0, y0 = xs[:-1], ys[:-1]
    dx, dy = np.diff(xs), np.diff(ys)
    dl = np.hypot(dx, dy)
    tx, ty = dx / dl, dy / dl
    xm, ym = x0 + dx / 2, y0 + dy / 2
    area = 0.5 * np.sum(xs[:-1] * ys[1:] - xs[1:] * ys[:-1])
    # outward normal: the tangent turned away from the enclosed area
    sgn = -1.0 if area > 0 else 1.0
    nx, ny = -sgn * ty, sgn * tx
    out = []
    for b in np.atleast_1d(beta):
        kx, ky = np.cos(b), np.sin(b)
        lit = kx * nx + ky * ny < 0
        s2 = (tx * ky - ty * kx) ** 2 * lit * dl  # sin^2 of the angle between waterline and wave
        fx, fy = -(s2 * nx).sum(), -(s2 * ny).sum()  # pushes inwards
        out.append((fx, fy, (s2 * (xm * -ny - ym * -nx)).sum()))
    return np.array(out).T


class BoxHull:
    """The closed forms of the ship's L, B, d, Cb (the fallback ``waves.sea.hydro=box``): the WF yaw of
    the first-order Froude-Krylov moment on the box through the yaw inertia (module doc), |omega_e|
    floored at OMEGA_E_MIN; the drift of Faltinsen's waterline integrals times Ursell's reflection.
    Valid: the FK moment is the long- and medium-wave limit of the excitation (within 4-13 % of
    ShipX's for the S175 at omega <= 0.6 rad/s, docs/model.md), with no diffraction; the response
    1/omega_e^2 has no restoring, so components riding with the ship (following and
    stern-quartering seas) depend on the floor; the drift is the short-wave asymptote (no
    motion-induced drift near wavelength ~ L), 2-3x low against ShipX's at Hs 3-6 m."""

    def __init__(self, ship: Ship, omega: np.ndarray, a: np.ndarray, omega_e_min: float = OMEGA_E_MIN):
        self.ship, self.omega, self.a, self.floor = ship, omega, a, omega_e_min
        self.I = ship.yaw_inertia
        self.aR = a * ursell_reflection(omega**2 / G * ship.d)
        self.grid = np.linspace(-np.pi, np.pi, 721)
        self.Gx, self.Gy, self.GN = drift_geometry(*waterline(ship), self.grid)

    def yaw(self, beta, we):
        """(WF yaw [rad], yaw rate [rad/s]) per unit phasor at beta (N,) [rad], omega_e (N, n)."""
        we = np.where(np.abs(we) < self.floor, np.copysign(self.floor, we), we)
        moment = self.a * fk_box_yaw_moment_rao(self.omega, beta[:, None], self.ship)
        H = moment / (self.I * (-we * we + 1j * we / self.ship.T))
        return H, 1j * we * H

    def drift_rows(self, beta):
        """Rows of the drift's phasor sums (of cosines and of sines alike): a R."""
        return (self.aR,)

    def drift(self, re, im, beta, gain):
        """(sway force [N], yaw moment [N m]): 1/2 rho g |sum a_i R_i e^{i Theta_i}|^2 G(beta)."""
        q = 0.5 * RHO_WATER * G * gain * gain * (re[:, 0] ** 2 + im[:, 0] ** 2)
        return q * np.interp(beta, self.grid, self.Gy), q * np.interp(beta, self.grid, self.GN)

    def mean_drift(self, beta):
        """Time-mean (sway force [N], yaw moment [N m]) at beta (N,)."""
        q = 0.5 * RHO_WATER * G * np.sum(self.aR**2, axis=-1)
        return q * np.interp(beta, self.grid, self.Gy), q * np.interp(beta, self.grid, self.GN)

    def mean_surge(self, beta, u=None):
        """Time-mean surge drift force [N] at beta (N,): Faltinsen's short-wave added resistance (the
        same at every surge speed ``u``)."""
        return 0.5 * RHO_WATER * G * np.sum(self.aR**2, axis=-1) * np.interp(beta, self.grid, self.Gx)


class PhysicalSea:
    """The sea of one batch: phasors at the ship, WF yaw motion and second-order drift loads.

    ``theta_w`` [rad]: the direction the waves travel towards (NED, from north); ``hull``: the
    hull model of the components, ``hull(omega, a)`` (``hydro.DataHull`` of tables, or ``BoxHull``
    of the ship, the default);
    ``update(X, t, gain)`` evaluates everything at the state X (rows x, y, psi) and time t [s];
    afterwards ``psi_w``, ``r_w`` [rad, rad/s], ``w`` [rad/s^2], ``v_drift`` [m/s], the sway drift
    force ``Y_drift`` [N] and the elevation at the ship ``eta`` [m] hold the values (N,)."""

    def __init__(
        self, real: Realisation, ship: Ship, theta_w: float, transfer_every: int = 1, hull=None, surge: bool = False
    ):
        self.omega, self.a, self.phi = real.omega, real.a, real.phi
        self.k = self.omega**2 / G
        self.hull = (hull or partial(BoxHull, ship))(self.omega, self.a)
        self.ship, self.theta_w = ship, float(theta_w)
        self.c, self.s = np.cos(self.theta_w), np.sin(self.theta_w)
        self.I = ship.yaw_inertia
        self.Yv = sway_damping(ship)
        self.every, self.count = max(1, int(transfer_every)), 0
        self.theta = self.t_last = self.p_last = None  # phases at the ship (N, n) [rad]
        self.Cc = self.Cs = None  # (N, rows, n): what multiplies cos and sin of the phases
        N = self.a.shape[0]
        self.psi_w, self.r_w, self.w, self.v_drift, self.Y_drift, self.eta = (np.zeros(N) for _ in range(6))
        self.surge = surge  #: whether the loads carry the mean surge drift (``X_drift`` [N])
        self.X_drift, self._X_mean = np.zeros(N), np.zeros(N)
        self.active = self.a.size > 0 and bool(np.any(self.a > 0))

    def beta(self, psi):
        """Relative wave direction wrap(theta_w - psi) [rad], 0 following, +-pi head seas."""
        return wrap(self.theta_w - psi)

    def transfer(self, beta):
        """(a_i psi_i, i omega_e,i a_i psi_i) of every component at the relative direction beta
        (N,): WF yaw [rad] and yaw rate [rad/s] per unit phasor."""
        we = self.omega - self.k * self.ship.U * np.cos(beta[:, None])
        return self.hull.yaw(beta, we)

    def mean_drift(self, beta):
        """Time-mean (sway force [N], yaw moment [N m]) of the drift at beta (N,) [rad]."""
        return self.hull.mean_drift(beta)

    def mean_surge(self, beta, u=None):
        """Time-mean surge drift force [N] at beta (N,) [rad] and the surge speeds u (N,) [m/s] (None:
        the ship's U): minus the added resistance, which is never negative here [choice: the S175
        data's push ahead in following and stern-quartering seas at speed, up to 0.8 times the head
        seas' resistance, is ShipX's value near zero encounter frequency; model tests there show a
        small resistance, so it is taken as 0]."""
        return np.minimum(self.hull.mean_surge(beta, u), 0.0)

    def update(self, X, t, gain) -> Loads:
        """The loads at the state X and time t [s] (``contracts.Loads``: the drift's yaw
        acceleration, sway force and quasi-static drift velocity), to be held over the next step."""
        if self.active:
            # a replicate whose state went non-finite gets non-finite loads: the metrics flag it
            with np.errstate(invalid="ignore"):
                self._update(X, t, gain)
        return Loads(w=self.w, Y=self.Y_drift, v_drift=self.v_drift, X=self.X_drift if self.surge else None)

    def _update(self, X, t, gain):
        x, y, psi = X[0], X[1], X[2]
        beta = self.beta(psi)
        p = x * self.c + y * self.s  # position along the direction of travel [m]
        if self.theta is None:
            self.theta = self.omega * t - self.k * p[:, None] + self.phi
            # work arrays kept between steps, not a fresh (N, n) array per operation: half the
            # per-step time in isolation, within the scatter in the whole job (docs/performance.md)
            self._d, self._th = np.empty_like(self.theta), np.empty(self.theta.shape, np.float32)
            self._cos, self._sin = np.empty_like(self._th), np.empty_like(self._th)
        else:  # the phase advances by the encounter: omega dt - k dp
            d = np.multiply(self.k, (p - self.p_last)[:, None], out=self._d)
            self.theta += np.subtract(self.omega * (t - self.t_last), d, out=d)
        self.t_last, self.p_last = t, p
        if self.count % self.every == 0:
            # wrapped, so that single precision suffices for the trigonometry
            self.theta = wrap(self.theta)
            Hpsi, Hr = self.transfer(beta)
            drift = self.hull.drift_rows(beta)
            self.Cc = _stack32(self.Cc, [self.a, Hpsi.real, Hr.real, *drift])
            self.Cs = _stack32(self.Cs, [-Hpsi.imag, -Hr.imag, *drift])
            if self.surge:
                # at the plant's surge speed: with speed_loss the plant has rows of its own, u first
                # (clarke.DriftSway, contracts.ManoeuvringModel)
                self._X_mean = self.mean_surge(beta, X[5] if len(X) > 5 else None)
        self.count += 1
        # single-precision cos and sin: 10 times faster than double, errors ~1e-7 of each sum
        np.copyto(self._th, self.theta, casting="same_kind")
        re = np.einsum("icj,ij->ic", self.Cc, np.cos(self._th, out=self._cos)).astype(float)
        im = np.einsum("icj,ij->ic", self.Cs, np.sin(self._th, out=self._sin)).astype(float)
        self.eta = gain * re[:, 0]
        self.psi_w = gain * (re[:, 1] + im[:, 0])
        self.r_w = gain * (re[:, 2] + im[:, 1])
        self.Y_drift, N2 = self.hull.drift(re[:, 3:], im[:, 2:], beta, gain)
        self.w = N2 / self.I
        self.v_drift = self.Y_drift / self.Yv
        if self.surge:  # in full from the start, as the surge starts at its settled speed (no build-up)
            self.X_drift = self._X_mean


class HullSea:
    """The physical sea as the ``waves.sea`` plug-in (``contracts.SeaModel``; ``waves=physical``):
    the realised sea acting through the hull (module doc), one :class:`PhysicalSea` per batch.

    ``hydro``: where the hull's first-order yaw response and mean drift come from: ``box`` (the
    closed forms of L, B, d, Cb, :class:`BoxHull`), ``ship`` (the ship's own database,
    ``ship.hydro``, else the S175), ``s175`` (Fossen's MSS ShipX data of the S175, Froude-scaled)
    or an MSS vessel .mat file (``shipmc/environment/hydro.py``); ``transfer_update`` [s]: the period of
    re-evaluating the heading-dependent transfer; ``sway_inertia``: on a yaw-only plant the drift
    force drives a sway state through the hull's inertia (``clarke.DriftSway``, T_v = (m - Y_vdot)
    / |Y_v|), else the quasi-static v = Y_d / |Y_v|; ``omega_e_min`` [rad/s]: the box's floor of
    |omega_e| in its WF response; ``speed_loss``: the mean surge drift (the added resistance)
    acts on the ship, a yaw-only plant getting a surge state at a fixed propeller setting
    (``clarke.DriftSway`` with ``propulsion.Propulsion``; needs ``sway_inertia``)."""

    def __init__(
        self,
        hydro: str = "ship",
        transfer_update: A[float, positive("s")] = 2.0,
        sway_inertia: bool = True,
        omega_e_min: A[float, positive("rad/s")] = OMEGA_E_MIN,
        speed_loss: bool = False,
    ):
        if not (hydro in hydro_data.BUILT_IN or Path(hydro).expanduser().is_file()):
            raise ConfigError(
                f"waves.sea.hydro={hydro!r} is out of range: allowed {', '.join(hydro_data.BUILT_IN)} or an "
                "existing MSS vessel .mat file"
            )
        self.hydro, self.transfer_update = hydro, transfer_update
        self.sway_inertia, self.omega_e_min = sway_inertia, omega_e_min
        if speed_loss and not sway_inertia:
            raise ConfigError(
                "waves.sea.speed_loss=true needs waves.sea.sway_inertia=true (the surge state lives beside the sway's)"
            )
        self.speed_loss = speed_loss

    def database(self, ship: Ship) -> str:
        """The database ``hydro`` means for ``ship``: box, s175 or a file."""
        return hydro_data.resolve(self.hydro, ship.hydro)

    def hull(self, ship: Ship):
        """The hull model ``hull(omega, a)`` of the components: the database's tables
        (``hydro.DataHull``) or the closed forms (:class:`BoxHull`)."""
        name = self.database(ship)
        if name == "box":
            return partial(BoxHull, ship, omega_e_min=self.omega_e_min)
        return partial(hydro_data.DataHull, hydro_data.load(name, ship))

    def bind(self, real: Realisation, ship: Ship, theta_w: float, dt: float) -> PhysicalSea:
        """The sea of one batch: the realisation ``real`` on ``ship``, waves travelling towards
        theta_w [rad], integration step dt [s]."""
        every = max(1, round(self.transfer_update / dt))
        return PhysicalSea(real, ship, theta_w, every, self.hull(ship), surge=self.speed_loss)

    def wf_yaw_std(self, sea: SeaState, ship: Ship, betas) -> np.ndarray:
        """:func:`wf_yaw_std` on this hull."""
        return wf_yaw_std(sea, ship, betas, self.hull(ship))

    def expected_loads(self, sea: SeaState, ship: Ship, beta: float) -> dict:
        """:func:`expected_loads` on this hull."""
        return expected_loads(sea, ship, beta, hull=self.hull(ship))

    def settled(self, sea: SeaState, ship: Ship, beta: float, propulsion, n: int = 30) -> tuple[float, float]:
        """(steady surge speed [m/s], added resistance there [N]) of ``ship`` at a fixed propeller
        setting (``propulsion.Propulsion``) in ``sea`` at the relative direction beta [rad]: the
        surge balance with the spectrum's mean added resistance at the speed the ship settles at
        (the hull's tables at that speed, as the sea reads them), by fixed-point iteration from U until a step
        moves u by less than 1e-6 U (far below a realisation's 1 % scatter about it), at most ``n``
        steps (YULONG: 3-9 at Hs 1-3 m, up to the 30 at Hs 6 m in head seas, 1e-6 from converged)."""
        u, X = propulsion.U, 0.0
        for _ in range(n if sea.Hs > 0 else 0):  # calm water: U, exactly
            X = self.expected_loads(sea, replace(ship, U=u), beta)["X"]
            u, last = float(propulsion.steady_speed(X)), u
            if abs(u - last) <= 1e-6 * propulsion.U:
                break
        return u, 0.0 - X  # +0.0, not -0.0, in calm water

    def advisories(self, ship: Ship) -> list[str]:
        """A ship faster than its hydrodynamic data."""
        name = self.database(ship)
        beyond = hydro_data.load(name, ship).beyond if name != "box" else None
        return [beyond] if beyond else []


def _stack32(out, rows):
    """The (N, n) rows stacked on axis 1 in single precision, written into ``out`` once it exists."""
    if out is None:
        out = np.empty((rows[0].shape[0], len(rows), rows[0].shape[1]), np.float32)
    for i, row in enumerate(rows):
        out[:, i] = row
    return out


def _spectral_sea(sea: SeaState, ship: Ship, n: int = 2000, hull=None) -> PhysicalSea:
    """The sea state's spectrum on a fine grid of the realised band, as a one-replicate sea."""
    lo, hi = sea.f_lo * sea.omega_p, sea.f_hi * sea.omega_p
    dw = (hi - lo) / n
    omega = (lo + dw * (np.arange(n) + 0.5))[None]
    z = np.zeros_like(omega)
    return PhysicalSea(Realisation(omega, omega, np.sqrt(2 * sea.density(omega) * dw), z), ship, 0.0, hull=hull)


def wf_yaw_std(sea: SeaState, ship: Ship, betas, hull=None) -> np.ndarray:
    """Standard deviation [rad] of the WF yaw at each relative wave direction of ``betas`` [rad]
    (the ``psi_w_std`` of :func:`expected_loads`, for many directions at once)."""
    betas = np.atleast_1d(np.asarray(betas, float))
    if sea.Hs <= 0:
        return np.zeros_like(betas)
    grid = _spectral_sea(sea, ship, hull=hull)
    Hpsi = np.stack([grid.transfer(np.array([b]))[0][0] for b in betas])
    return np.sqrt(np.sum(np.abs(Hpsi) ** 2, axis=1) / 2)


def expected_loads(sea: SeaState, ship: Ship, beta: float, n: int = 2000, hull=None) -> dict:
    """What the sea state does on average at the relative direction beta [rad], from its spectrum
    on a fine grid of the realised band (not a realisation, so the same for every batch):
    ``psi_w_std`` [rad] of the WF yaw, mean yaw drift ``w`` [rad/s^2], mean sway drift ``v`` [m/s],
    mean surge drift force ``X`` [N] (minus the added resistance, as the sea takes it: no push ahead)."""
    if sea.Hs <= 0:
        return dict(psi_w_std=0.0, w=0.0, v=0.0, X=0.0)
    grid = _spectral_sea(sea, ship, n, hull)
    b = np.array([beta])
    Hpsi, _ = grid.transfer(b)
    Y, N = grid.mean_drift(b)
    return dict(
        psi_w_std=float(np.sqrt(np.sum(np.abs(Hpsi) ** 2) / 2)),
        w=float(N[0] / grid.I),
        v=float(Y[0] / grid.Yv),
        X=float(grid.mean_surge(b)[0]),
    )
