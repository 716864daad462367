r"""MMG: the 3-DOF manoeuvring model of the MMG standard method (Yasukawa and Yoshimura 2015).

Equations of motion at midship (J Mar Sci Technol 20:37-52, eq. 4), u surge, v sway at midship,
r yaw rate, hull (H), propeller (P) and rudder (R) forces::

    (m + m_x) u' - (m + m_y) v r - x_G m r^2            = X_H + X_R + X_P
    (m + m_y) v' + (m + m_x) u r + x_G m r'              = Y_H + Y_R  (+ Y_d)
    (I_zG + x_G^2 m + J_z) r' + x_G m (v' + u r)         = N_H + N_R            (+ w in r')

    U = sqrt(u^2 + v^2),  beta = atan2(-v, u),  v' = v/U,  r' = r L/U
    X_H = 1/2 rho L d U^2 (-R_0 + X_vv v'^2 + X_vr v' r' + X_rr r'^2 + X_vvvv v'^4)
    Y_H = 1/2 rho L d U^2 (Y_v v' + Y_r r' + Y_vvv v'^3 + Y_vvr v'^2 r' + Y_vrr v' r'^2 + Y_rrr r'^3)
    N_H = 1/2 rho L^2 d U^2 (N_v v' + N_r r' + N_vvv v'^3 + N_vvr v'^2 r' + N_vrr v' r'^2 + N_rrr r'^3)
    X_P = (1 - t_P) rho n^2 D_P^4 K_T(J),  K_T = k0 + k1 J + k2 J^2,  J = u (1 - w_P) / (n D_P)
          (evaluated as n^2 K_T = k0 n^2 + k1 n u_P / D_P + k2 (u_P / D_P)^2, u_P = u (1 - w_P): finite
          at n = 0, a locked propeller's drag k2 u_P^2, and at u = 0, a propeller starting the ship)
    beta_P = beta - x_P' r',  1 - w_P = (1 - w_P0) (1 + (1 - exp(-C1 |beta_P|)) (C2 - 1))
             (C2 = C2_plus for beta_P > 0, else C2_minus; ``wake="exp"``: w_P = w_P0 exp(-4 beta_P^2))
    u_R = eps u (1 - w_P) sqrt(eta (1 + kappa (sqrt(1 + 8 K_T / (pi J^2)) - 1))^2 + 1 - eta),  eta = D_P / H_R
          (evaluated as eps sqrt(eta ((1 - kappa) u_P + kappa sqrt(u_P^2 + 8 D_P^2 n^2 K_T / pi))^2
          + (1 - eta) u_P^2), the same for u_P > 0 and finite at J = 0 or infinity; the slipstream's
          radicand is held at >= 0 where a windmilling propeller's K_T < 0)
    v_R = U gamma_R beta_R,  beta_R = beta - l_R' r',  gamma_R = gamma_R_minus (beta_R < 0) | gamma_R_plus
    F_N = 1/2 rho A_R (u_R^2 + v_R^2) f_alpha sin(delta - atan2(v_R, u_R))
    X_R = -(1 - t_R) F_N sin(delta),  Y_R = -(1 + a_H) F_N cos(delta),  N_R = -(x_R + a_H x_H) F_N cos(delta)

Modelling choices [documented]: the propeller turns at a constant rate n [1/s]: ``n_P`` if set (a
trial's measured rate), else solved so that the ship is in surge equilibrium at the configured
speed U going straight (the SIMMAN convention); a replay (``shipmc.manoeuvring.trials``) sets it per step from
the trial's record; I_zG = m (k_zz L)^2, k_zz = 0.25 unless set; m = rho nabla, rho = 1025 kg/m^3
(sea water) unless set (998 for a fresh-water pond); the wave drift sway force Y_d [N] and the yaw
disturbance w [rad/s^2] (as an acceleration of the hull) are added; the sign convention is the
project's (x north, y east, psi clockwise, delta > 0 turns to starboard, as in the paper).

Parameters: the ship config's ``mmg`` block (``conf/ship/kvlcc2.yaml``), nondimensional ('primed')
as in Yasukawa and Yoshimura's Tables; x_G, D_P, H_R [m], A_R [m^2], nabla [m^3]; the positions
x_P, x_R, x_H, l_R are divided by L; m_x, m_y by 1/2 rho L^2 d, J_z by 1/2 rho L^4 d.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Annotated as A

import numpy as np

from shipmc.base.errors import ConfigError
from shipmc.base.ranges import between, positive
from shipmc.plants.vessel import RHO_WATER

#: the non-dimensional coefficients' ranges: every published hull has them well inside +-10 (beyond,
#: a coefficient makes a ship that diverges at its first step, not a ship)
COEF = between(-10, 10)
COEF_NONNEG = between(0, 10)
COEF_POSITIVE = between(0, 10, lo_open=True)


@dataclass
class MMGParams:
    """MMG parameters of one hull (units in the module docstring)."""

    nabla: A[float, positive("m^3")]  #: displacement volume [m^3]
    x_G: A[float, between(-50, 50, "m")]  #: centre of gravity forward of midship [m]
    D_P: A[float, between(0.01, 20, "m")]  #: propeller diameter [m]
    H_R: A[float, between(0.01, 50, "m")]  #: rudder span [m]
    A_R: A[float, between(1e-4, 1000, "m^2")]  #: rudder area [m^2]
    m_x: A[float, COEF_NONNEG]  #: surge added mass [-]
    m_y: A[float, COEF_NONNEG]  #: sway added mass [-]
    J_z: A[float, COEF_NONNEG]  #: yaw added inertia [-]
    R_0: A[float, COEF_NONNEG]  #: straight-ahead resistance coefficient [-]
    X_vv: A[float, COEF]
    X_vr: A[float, COEF]
    X_rr: A[float, COEF]
    X_vvvv: A[float, COEF]
    Y_v: A[float, COEF]
    Y_r: A[float, COEF]
    Y_vvv: A[float, COEF]
    Y_vvr: A[float, COEF]
    Y_vrr: A[float, COEF]
    Y_rrr: A[float, COEF]
    N_v: A[float, COEF]
    N_r: A[float, COEF]
    N_vvv: A[float, COEF]
    N_vvr: A[float, COEF]
    N_vrr: A[float, COEF]
    N_rrr: A[float, COEF]
    k0: A[float, COEF]  #: propeller open-water K_T polynomial
    k1: A[float, COEF]
    k2: A[float, COEF]
    t_P: A[float, between(0, 0.9)]  #: thrust deduction [-]
    w_P0: A[float, between(0, 0.9)]  #: wake fraction going straight [-]
    x_P: A[float, COEF]  #: propeller position / L [-]
    C1: A[float, COEF]  #: wake change in manoeuvres [-]
    C2_plus: A[float, COEF]
    C2_minus: A[float, COEF]
    t_R: A[float, between(0, 0.9)]  #: steering resistance deduction [-]
    a_H: A[float, COEF_NONNEG]  #: rudder force increase factor [-]
    x_H: A[float, COEF]  #: position of the additional lateral force / L [-]
    x_R: A[float, COEF]  #: rudder position / L [-]
    gamma_R_minus: A[float, COEF_NONNEG]  #: flow straightening, beta_R < 0 [-]
    gamma_R_plus: A[float, COEF_NONNEG]  #: flow straightening, beta_R >= 0 [-]
    l_R: A[float, COEF]  #: effective rudder position / L in beta_R [-]
    epsilon: A[float, COEF_POSITIVE]  #: wake ratio (1 - w_R) / (1 - w_P) [-]
    kappa: A[float, COEF_POSITIVE]  #: propeller-slipstream constant [-]
    f_alpha: A[float, COEF_POSITIVE]  #: rudder lift gradient [-]
    k_zz: A[float, between(0, 0.5, lo_open=True)] = 0.25  #: yaw radius of gyration / L [-]
    #: water density [kg/m^3]: fresh (998) to the densest sea water
    rho: A[float, between(990, 1040, "kg/m^3")] = RHO_WATER
    #: propeller rate [1/s]; None: the rate that holds the ship's speed U going straight
    n_P: A[float | None, between(0, 100, "1/s", "or null: the self-propulsion point at U")] = None
    wake: str = "yasukawa"  #: yasukawa (C1, C2) | exp (w_P0 exp(-4 beta_P^2)) | quadratic (tau_P, C_P)
    tau_P: A[float, COEF] = 0.0  #: wake="quadratic": w_P = w_P0 - tau_P |b_P| - C_P b_P^2, b_P = v' + x_P r' [-]
    C_P: A[float, COEF] = 0.0
    #: polynomial (Yasukawa and Yoshimura's X_vv ... N_rrr) | crossflow (Yoshimura's low-speed model:
    #: X_0F, X_0A, X_vr, Y_v, Y_r, N_v, N_r and the cross-flow drag C_D, C_rY, C_rN)
    hull: str = "polynomial"
    X_0F: A[float, COEF] = 0.0  #: crossflow: resistance coefficient going ahead [-]
    X_0A: A[float, COEF] = 0.0  #: crossflow: resistance coefficient going astern [-]
    C_D: A[float, COEF_NONNEG] = 0.0  #: crossflow: sway drag coefficient [-]
    C_rY: A[float, COEF] = 0.0  #: crossflow: yaw-rate factor of the local sway velocity in Y [-]
    C_rN: A[float, COEF] = 0.0  #: crossflow: the same in N [-]


def crossflow_integral(a, b, k: int):
    """int_{-1/2}^{1/2} |a + b x| (a + b x) x^k dx, k = 0 or 1, in closed form: where a + b x keeps
    its sign over the hull, sign(a) (a^2 + b^2/12) and sign(a) a b/6; where it changes sign, with
    z = a + b x, [z^2 |z| / (3 b)] and [(z^3 |z| / 4 - a z^2 |z| / 3) / b^2] between the ends."""
    a, b = np.broadcast_arrays(np.asarray(a, float), np.asarray(b, float))
    same = np.abs(b) <= 2 * np.abs(a)
    bs = np.where(same, 1.0, b)  # the crossing branch only where |b| > 2 |a| >= 0: b != 0 there
    z1, z0 = a + 0.5 * bs, a - 0.5 * bs
    if k == 0:
        keep = np.sign(a) * (a * a + b * b / 12)
        cross = (z1 * z1 * np.abs(z1) - z0 * z0 * np.abs(z0)) / (3 * bs)
    else:
        keep = np.sign(a) * a * b / 6
        F = lambda z: z**3 * np.abs(z) / 4 - a * z * z * np.abs(z) / 3  # noqa: E731
        cross = (F(z1) - F(z0)) / (bs * bs)
    return np.where(same, keep, cross)


class MMG:
    """MMG 3-DOF truth plant (``ship.model=mmg``) for the ship config's ``mmg`` parameters.
    States after (x, y, psi, r, delta): u, v [m/s] at midship."""

    n_states = 2

    def __init__(self, params: MMGParams | dict | None = None):
        self.p = MMGParams(**params) if isinstance(params, dict) else params
        self.n = None

    def bind(self, batch):
        """Dimensional constants of the nominal ship and the propeller rate for its speed U."""
        ship = batch.nominal if hasattr(batch, "nominal") else batch
        if self.p is None:
            raise ConfigError(f"ship.model=mmg: ship={ship.name} has no ship.mmg parameters (ship=kvlcc2 has them)")
        p, L, d = self.p, ship.L, ship.d
        if p.wake not in ("yasukawa", "exp", "quadratic"):
            raise ConfigError(f"ship.mmg.wake={p.wake!r}: allowed yasukawa, exp, quadratic")
        if p.hull not in ("polynomial", "crossflow"):
            raise ConfigError(f"ship.mmg.hull={p.hull!r}: allowed polynomial, crossflow")
        self.L, self.d, self.U = L, d, ship.U
        self.rho = p.rho
        self.m = m = p.rho * p.nabla
        q = 0.5 * p.rho * L**2 * d
        self.mx, self.my, self.Jz = p.m_x * q, p.m_y * q, p.J_z * q * L**2
        self.Iz = m * (p.k_zz * L) ** 2 + p.x_G**2 * m + self.Jz
        self.eta = p.D_P / p.H_R
        self.n = self.propeller_rate(ship.U) if p.n_P is None else p.n_P
        if not (np.isfinite(self.n) and self.n > 0):  # the plant would be NaN from its first step
            raise ConfigError(
                f"ship.mmg: no propeller rate drives {ship.name} straight ahead at U = {ship.U:g} m/s with "
                f"K_T = {p.k0:g} + {p.k1:g} J + {p.k2:g} J^2, t_P = {p.t_P:g}, R_0 = {p.R_0:g}; allowed: "
                "coefficients of a propeller that pushes"
                if p.n_P is None
                else f"ship.mmg.n_P={p.n_P:g}: allowed (0, 100] 1/s (a propeller that turns)"
            )
        return self

    def propeller_rate(self, U):
        """n [1/s] with X_P = R_0 1/2 rho L d U^2 going straight at U: a quadratic in n."""
        p = self.p
        ua = (1 - p.w_P0) * U
        # (1 - t_P) D^2 (k0 n^2 D^2 + k1 ua n D + k2 ua^2) = 1/2 L d U^2 R_0
        a = p.k0 * p.D_P**2
        b = p.k1 * ua * p.D_P
        c = p.k2 * ua**2 - 0.5 * self.L * self.d * U**2 * p.R_0 / ((1 - p.t_P) * p.D_P**2)
        return (-b + np.sqrt(b * b - 4 * a * c)) / (2 * a)

    def init(self, N):
        """(u, v) at t = 0: straight ahead at U."""
        return np.stack([np.full(N, self.U), np.zeros(N)])

    def forces(self, u, v, r, delta):
        """(X, Y, N) [N, N, N m] of hull, propeller and rudder at midship."""
        p, L, n, rho = self.p, self.L, self.n, self.rho
        U2 = np.maximum(u * u + v * v, 1e-12)  # finite at rest (the hull model is for a ship under way)
        U = np.sqrt(U2)
        beta = np.arctan2(-v, u)
        vp, rp = v / U, r * L / U
        X_H, Y_H, N_H = (self._crossflow if p.hull == "crossflow" else self._polynomial)(u, v, r, U, U2, vp, rp)
        beta_P = beta - p.x_P * rp
        if p.wake == "exp":
            one_w = 1 - p.w_P0 * np.exp(-4.0 * beta_P * beta_P)
        elif p.wake == "quadratic":  # held in (0, 1]: no wake beyond the propeller's own flow
            one_w = np.clip(1 - p.w_P0 + p.tau_P * np.abs(beta_P) + p.C_P * beta_P * beta_P, 1e-6, 1.0)
        else:
            C2 = np.where(beta_P > 0, p.C2_plus, p.C2_minus)
            one_w = (1 - p.w_P0) * (1 + (1 - np.exp(-p.C1 * np.abs(beta_P))) * (C2 - 1))
        uP = u * one_w
        nKT = p.k0 * n * n + (p.k1 * n + p.k2 * uP / p.D_P) * uP / p.D_P  # n^2 K_T [1/s^2]
        X_P = (1 - p.t_P) * rho * p.D_P**4 * nKT
        beta_R = beta - p.l_R * rp
        v_R = U * np.where(beta_R < 0, p.gamma_R_minus, p.gamma_R_plus) * beta_R
        jet = np.sqrt(np.maximum(uP * uP + (8 / np.pi) * p.D_P**2 * nKT, 0.0))  # u_P sqrt(1 + 8 K_T / (pi J^2))
        slip = (1 - p.kappa) * uP + p.kappa * jet
        u_R = p.epsilon * np.sqrt(self.eta * slip * slip + (1 - self.eta) * uP * uP)  # ahead (u_P >= 0) only
        F_N = 0.5 * rho * p.A_R * (u_R * u_R + v_R * v_R) * p.f_alpha * np.sin(delta - np.arctan2(v_R, u_R))
        cd = np.cos(delta)
        X = X_H + X_P - (1 - p.t_R) * F_N * np.sin(delta)
        Y = Y_H - (1 + p.a_H) * F_N * cd
        N = N_H - (p.x_R + p.a_H * p.x_H) * L * F_N * cd
        return X, Y, N

    def _polynomial(self, u, v, r, U, U2, vp, rp):
        """Yasukawa and Yoshimura's hull: 1/2 rho L d U^2 times the polynomials in v', r'."""
        p = self.p
        vp2, rp2 = vp * vp, rp * rp
        qh = 0.5 * self.rho * self.L * self.d * U2
        X_H = qh * (-p.R_0 + p.X_vv * vp2 + p.X_vr * vp * rp + p.X_rr * rp2 + p.X_vvvv * vp2 * vp2)
        Y_H = qh * (
            p.Y_v * vp + p.Y_r * rp + p.Y_vvv * vp2 * vp + p.Y_vvr * vp2 * rp + p.Y_vrr * vp * rp2 + p.Y_rrr * rp2 * rp
        )
        N_H = (
            qh
            * self.L
            * (
                p.N_v * vp
                + p.N_r * rp
                + p.N_vvv * vp2 * vp
                + p.N_vvr * vp2 * rp
                + p.N_vrr * vp * rp2
                + p.N_rrr * rp2 * rp
            )
        )
        return X_H, Y_H, N_H

    def _crossflow(self, u, v, r, U, U2, vp, rp):
        """Yoshimura's low-speed hull (module docstring): linear terms in v, r L and the cross-flow
        drag of each section, C_D int |v + C_r r L x'| (v + C_r r L x') [x'] dx' over x' in [-1/2, 1/2]."""
        p, L = self.p, self.L
        q = 0.5 * self.rho * L * self.d
        absbeta = np.abs(np.arctan2(v, u))
        X_H = q * ((p.X_0F + (p.X_0A - p.X_0F) * absbeta / np.pi) * u * U + p.X_vr * v * r * L)
        Y_H = q * (p.Y_v * v * np.abs(u) + p.Y_r * r * L * u - p.C_D * crossflow_integral(v, p.C_rY * r * L, 0))
        N_H = q * L * (p.N_v * v * u + p.N_r * r * L * np.abs(u) - p.C_D * crossflow_integral(v, p.C_rN * r * L, 1))
        return X_H, Y_H, N_H

    def rates(self, q, r, delta, w, Y, X=None):
        """(q' = (u', v') (2, N), r' [rad/s^2]) from q = (u, v) [m/s], r [rad/s], delta [rad],
        w [rad/s^2], the sway drift force Y [N] (or None) and an external surge force X [N] (or None)."""
        u, v = q[0], q[1]
        m, mx, my, xG = self.m, self.mx, self.my, self.p.x_G
        Xf, Yf, N = self.forces(u, v, r, delta)
        if Y is not None:
            Yf = Yf + Y
        if X is not None:
            Xf = Xf + X
        u_dot = (Xf + (m + my) * v * r + xG * m * r * r) / (m + mx)
        # the sway-yaw pair is coupled through x_G m: solve the 2x2 system
        Fy, Fn = Yf - (m + mx) * u * r, N - xG * m * u * r
        A, B, C = m + my, xG * m, self.Iz
        det = A * C - B * B
        v_dot = (C * Fy - B * Fn) / det
        r_dot = (A * Fn - B * Fy) / det + w
        return np.stack([u_dot, v_dot]), r_dot
