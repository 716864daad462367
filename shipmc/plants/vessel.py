r"""Vessel: Norrbin yaw dynamics, planar kinematics and the steering servo.

Governing equations (paper eq. 4-7, with the sign typo of a1 corrected, docs/model.md, Plant)::

    x'     = u cos(psi) - v sin(psi) + Vc_x
    y'     = u sin(psi) + v cos(psi) + Vc_y
    psi'   = r
    r'     = -a1 r - a2 r^3 + b delta + w(t)
    delta' = sat_rate( (sat_angle(K_E delta_E) - delta) / T_E )

with the Norrbin form r' = -(K/T) H(r) + (K/T) delta, H(r) = alpha r^3 + beta r.
The paper prints a1 = -K beta / T; only beta = 1/K gives the Nomoto damping 1/T, so

    a1 = 1/T,   a2 = alpha K / T,   b = K / T.

x is north (longitudinal), y east (lateral), psi is measured clockwise from north (NED).
v (sway) is zero: a Nomoto model has no sway; current adds a kinematic drift instead.

Speed scaling [choice]: the nondimensional indices K' = K L / U, T' = T U / L and
n3' = n3 (U / L)^2 with n3 = alpha K are held fixed, so K(U) = K' U / L, T(U) = T' L / U
(standard Nomoto scaling).  A ship with a speed table (frigate) interpolates the table instead.

Servo [choice, the paper gives no values]: the commanded angle times K_E is clipped to the
angle limit, the first-order lag's rate is clipped to the rate limit; T_E = 0 is an ideal servo
(delta = clipped command, no state).

Parameters (SI units, angles in the configs in degrees):

=============  ======  ===================================================
name           unit    meaning
=============  ======  ===================================================
L, B, d        m       length, beam, draught
Cb             -       block coefficient
U              m/s     speed (surge u)
K              1/s     Nomoto gain
T              s       Nomoto time constant
alpha          s^3     Norrbin cubic coefficient of H(r) (paper's alpha' = 30 for YULONG)
K_E            -       servo gain
T_E            s       servo time constant (0: ideal servo)
delta_max      rad     rudder angle limit
rate_max       rad/s   rudder rate limit
=============  ======  ===================================================
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

RHO_WATER = 1025.0  # kg/m^3


@dataclass(frozen=True)
class Ship:
    """A ship's manoeuvring and steering-gear data at one speed (SI units)."""

    name: str
    L: float  #: length between perpendiculars [m]
    B: float  #: beam [m]
    d: float  #: draught [m]
    Cb: float  #: block coefficient [-]
    U: float  #: speed [m/s]
    K: float  #: Nomoto gain [1/s]
    T: float  #: Nomoto time constant [s]
    alpha: float  #: Norrbin cubic coefficient [s^3]
    K_E: float  #: servo gain [-]
    T_E: float  #: servo time constant [s]; 0 = ideal servo
    delta_max: float  #: rudder angle limit [rad]
    rate_max: float  #: rudder rate limit [rad/s]
    beta: float | None = None  #: Norrbin's linear coefficient of H(r) [-]; None: 1/K, so a1 = 1/T
    hydro: str | None = None  #: the ship's own hydrodynamic database (``ship.hydro``; ``shipmc.environment.hydro``)

    @property
    def a1(self) -> float:
        """Linear yaw damping a1 = K beta / T [1/s]: 1/T with beta = 1/K (the default)."""
        return 1.0 / self.T if self.beta is None else self.K * self.beta / self.T

    @property
    def a2(self) -> float:
        """Cubic yaw damping a2 = alpha K / T [s/rad^2]."""
        return self.alpha * self.K / self.T

    @property
    def b(self) -> float:
        """Rudder effectiveness b = K/T [1/s^2]."""
        return self.K / self.T

    @property
    def mass(self) -> float:
        """Displacement mass rho Cb L B d [kg]."""
        return RHO_WATER * self.Cb * self.L * self.B * self.d

    @property
    def yaw_inertia(self) -> float:
        """Yaw inertia plus added inertia [kg m^2].

        Rigid body: radius of gyration 0.25 L. Added inertia: Clarke's (1982) regression
        -N_rdot' = pi (d/L)^2 (1/12 + 0.017 Cb B/d - 0.33 B/L), scaled by rho/2 L^5.
        For YULONG this gives 2.67e10 kg m^2 (docs/model.md, Two seas).
        """
        rigid = self.mass * (0.25 * self.L) ** 2
        added = (
            np.pi
            * (self.d / self.L) ** 2
            * (1 / 12 + 0.017 * self.Cb * self.B / self.d - 0.33 * self.B / self.L)
            * 0.5
            * RHO_WATER
            * self.L**5
        )
        return rigid + added

    def at_speed(self, U: float) -> Ship:
        """The same ship at speed U, by Nomoto scaling (K', T', n3' held fixed)."""
        ratio = U / self.U
        K = self.K * ratio
        T = self.T / ratio
        n3 = self.alpha * self.K / ratio**2  # n3 = alpha K scales with (L/U)^2
        return replace(self, U=U, K=K, T=T, alpha=n3 / K)

    def perturbed(self, fK, fT, falpha) -> ShipBatch:
        """Per-replicate multiplicative perturbations of K, T, alpha (arrays)."""
        return ShipBatch(self, self.K * np.asarray(fK), self.T * np.asarray(fT), self.alpha * np.asarray(falpha))


@dataclass(frozen=True)
class ShipBatch:
    """Per-replicate manoeuvring coefficients (arrays of shape (N,)) of one nominal ship."""

    nominal: Ship
    K: np.ndarray
    T: np.ndarray
    alpha: np.ndarray

    @property
    def a1(self):
        beta = self.nominal.beta
        return 1.0 / self.T if beta is None else self.K * beta / self.T

    @property
    def a2(self):
        return self.alpha * self.K / self.T

    @property
    def b(self):
        return self.K / self.T

    def yaw_accel(self, r, delta, w):
        """The plant's yaw acceleration r' [rad/s^2] (Norrbin; ``contracts.PlantModel``)."""
        return yaw_accel(r, delta, w, self.a1, self.a2, self.b)


def ship_from_table(name: str, U: float, table_U, table_K, table_T, table_n3, **kw) -> Ship:
    """A ship whose K, T, n3 are tabulated against speed; linear interpolation in U.

    Outside the table the rows are extrapolated by Nomoto scaling from the nearest row.
    """
    tU, tK, tT, tn3 = (np.asarray(a, float) for a in (table_U, table_K, table_T, table_n3))
    if tU[0] <= U <= tU[-1]:
        K, T, n3 = (float(np.interp(U, tU, a)) for a in (tK, tT, tn3))
    else:
        j = 0 if U < tU[0] else -1
        ratio = U / tU[j]
        K, T, n3 = tK[j] * ratio, tT[j] / ratio, tn3[j] / ratio**2
    return Ship(name=name, U=U, K=K, T=T, alpha=n3 / K, **kw)


def yaw_accel(r, delta, w, a1, a2, b):
    """Norrbin yaw acceleration r' = -a1 r - a2 r^3 + b delta + w  [rad/s^2]."""
    return -a1 * r - a2 * r * r * r + b * delta + w


def servo(delta, delta_E, ship: Ship):
    """Rudder rate [rad/s] of the first-order servo with angle and rate limits.

    The target K_E delta_E is clipped to +-delta_max, so delta never leaves the limits
    (it approaches the clipped target monotonically).
    """
    dm, rm = ship.delta_max, ship.rate_max
    target = np.minimum(np.maximum(ship.K_E * delta_E, -dm), dm)
    return np.minimum(np.maximum((target - delta) * (1.0 / ship.T_E), -rm), rm)


def ideal_rudder(delta_E, ship: Ship):
    """Rudder angle of an ideal servo (T_E = 0): the clipped command [rad]."""
    return np.clip(ship.K_E * delta_E, -ship.delta_max, ship.delta_max)


def _with_yaw_load(w, loads):
    """The yaw forcing w [rad/s^2] plus the loads' yaw acceleration, if any."""
    return w if loads is None or loads.w is None else w + loads.w


class Truth:
    """The truth plant's derivatives: servo, yaw (or surge-sway-yaw) dynamics and kinematics.

    Rows of the state: x, y, psi, r, delta, then a 3-DOF plant's own rows (u, v first;
    ``contracts.ManoeuvringModel``).  A yaw-only plant (``ShipBatch`` or ``contracts.PlantModel``)
    moves at U along the heading, plus the sea's drift velocity ``loads.v_drift`` across it; a
    3-DOF plant moves with R(psi) (u, v), its sway driven by the sway force ``loads.Y``.  The
    environment's loads (``contracts.Loads``: the sea's, the wind's on the hull) come in as one
    argument, held over a step by the caller (None: none)."""

    def __init__(self, ship: Ship, plant, current=(0.0, 0.0)):
        self.ship, self.plant, self.current = ship, plant, current
        p = getattr(plant, "n_states", 0)
        self.ip = slice(5, 5 + p) if p else None  #: a 3-DOF plant's rows (u, v, ...)
        self.rows = 5 + p
        self.ideal_servo = ship.T_E <= 0

    @property
    def yaw_inertia(self) -> float:
        """I_z [kg m^2] that turns an external yaw moment into ``Loads.w``: the plant's ``Iz`` if it
        has one, else the ship's (rigid plus added, ``Ship.yaw_inertia``)."""
        return getattr(self.plant, "Iz", None) or self.ship.yaw_inertia

    def _plant_rates(self, q, r, delta, w, loads):
        if loads is None:
            return self.plant.rates(q, r, delta, w, None)
        w = _with_yaw_load(w, loads)
        if loads.X is None:
            return self.plant.rates(q, r, delta, w, loads.Y)
        return self.plant.rates(q, r, delta, w, loads.Y, X=loads.X)

    def states(self, X):
        """A 3-DOF plant's rows of X (u, v, ...), or None."""
        return X[self.ip] if self.ip else None

    def velocity(self, psi, q=None, loads=None):
        """Ground velocity (north, east) [m/s]: a 3-DOF plant's R(psi) (u, v) plus the current; on a
        yaw-only plant surge U along psi plus the current, plus the drift velocity across the
        heading of ``loads`` where it has one."""
        cur, U = self.current, self.ship.U
        c, s = np.cos(psi), np.sin(psi)
        if q is not None:
            u, v = q[0], q[1]
            return u * c - v * s + cur[0], u * s + v * c + cur[1]
        if loads is None or loads.v_drift is None:
            return U * c + cur[0], U * s + cur[1]
        v = loads.v_drift
        return U * c - v * s + cur[0], U * s + v * c + cur[1]

    def yaw_accel(self, X, delta, w, loads=None):
        """r' [rad/s^2] at the state X and rudder angle delta [rad]."""
        if self.ip:
            return self._plant_rates(X[self.ip], X[3], delta, w, loads)[1]
        return self.plant.yaw_accel(X[3], delta, _with_yaw_load(w, loads))

    def rates(self, X, delta_E, w, out, loads=None, v=None):
        """Derivatives of the plant rows into out; returns the rudder angle acting [rad].
        delta_E: the command [rad]; w: the yaw forcing [rad/s^2]; loads: the environment's
        (``contracts.Loads`` or None); v: the ground velocity if the caller has it already."""
        psi, r = X[2], X[3]
        if self.ideal_servo:
            delta = ideal_rudder(delta_E, self.ship)
            out[4] = 0.0
        else:
            delta = X[4]
            out[4] = servo(delta, delta_E, self.ship)
        if self.ip:
            q = X[self.ip]
            out[self.ip], out[3] = self._plant_rates(q, r, delta, w, loads)
            out[0], out[1] = v if v is not None else self.velocity(psi, q)
        else:
            out[0], out[1] = v if v is not None else self.velocity(psi, None, loads)
            out[3] = self.plant.yaw_accel(r, delta, _with_yaw_load(w, loads))
        out[2] = r
        return delta
