r"""Wind loads on the hull above water: Blendermann's (1994) coefficients, as in Fossen's MSS
(``blendermann94.m``, MIT licence; Fossen 2021, §10.1.2).

    X_w = 1/2 rho_a V_r^2 A_F C_X,  Y_w = 1/2 rho_a V_r^2 A_L C_Y,  N_w = 1/2 rho_a V_r^2 A_L L C_N

    C_X = -C_Dl,AF cos(gamma) / D,   C_Y = C_Dt sin(gamma) / D,   D = 1 - delta/2 (1 - C_Dl/C_Dt) sin^2(2 gamma)
    C_N = (x_L/L - 0.18 (gamma - pi/2)) C_Y      for gamma in [0, pi], mirrored for gamma < 0
    C_Dl = C_Dl,AF A_F / A_L;  C_Dl,AF its bow value for |gamma| <= pi/2, its stern value beyond

gamma [rad]: the angle of the air's velocity relative to the ship, Fossen's gamma_rw =
-atan2(v_rw, u_rw): 0 for wind from ahead, -pi/2 for wind from starboard (the side force is then
to port: C_Y < 0).  The yaw moment's formula is Blendermann's for gamma in [0, pi]; a wind from
the other side gives the mirror moment [choice: MSS evaluates the formula at negative angles as
it stands, which is not antisymmetric].  x_L [m]: the lateral area's centroid forward of midship
(MSS's ``sL``); L: the length the moment is referred to (L_oa in Blendermann; L_pp here, [choice]).
rho_a = 1.224 kg/m^3 (MSS).  The roll moment is not used (no roll).

In a simulation (:class:`HullWind`, the ``wind`` group on a 3-DOF truth plant) the true wind
blows towards the track's initial course plus ``wind.gamma_deg``, at the mean speed plus the
Harris gusts of ``shipmc.environment.wind`` (the same draws), and the loads follow the ship's own heading and
velocity over ground each step: a turn changes the apparent wind.  On a yaw-only plant the
``wind`` group stays the yaw moment of ``shipmc.environment.wind`` on the nominal course.

=================  ====  ===================================================
name               unit  meaning
=================  ====  ===================================================
A_F, A_L           m^2   frontal and lateral projected areas above water
C_Dt, C_Dl,AF      -     Blendermann's drag coefficients per ship type (TYPES)
delta              -     his cross-force parameter
=================  ====  ===================================================
"""

from __future__ import annotations

import numpy as np

from shipmc.base.contracts import Loads

RHO_AIR = 1.224  #: kg/m^3 (MSS blendermann94.m)

#: Blendermann's (1994) table via MSS: (C_Dt, C_Dl,AF bow, C_Dl,AF stern, delta) per ship type
TYPES = {
    "car_carrier": (0.95, 0.55, 0.60, 0.80),
    "cargo_loaded": (0.85, 0.65, 0.55, 0.40),
    "cargo_container_on_deck": (0.85, 0.55, 0.50, 0.40),
    "container_loaded": (0.90, 0.55, 0.55, 0.40),
    "destroyer": (0.85, 0.60, 0.65, 0.65),
    "diving_support": (0.90, 0.60, 0.80, 0.55),
    "drilling": (1.00, 0.85, 0.925, 0.10),
    "ferry": (0.90, 0.45, 0.50, 0.80),
    "fishing": (0.95, 0.70, 0.70, 0.40),
    "lng_tanker": (0.70, 0.60, 0.65, 0.50),
    "offshore_supply": (0.90, 0.55, 0.80, 0.55),
    "passenger_liner": (0.90, 0.40, 0.40, 0.80),
    "research": (0.85, 0.55, 0.65, 0.60),
    "speed_boat": (0.90, 0.55, 0.60, 0.60),
    "tanker_loaded": (0.70, 0.90, 0.55, 0.40),
    "tanker_ballast": (0.70, 0.75, 0.55, 0.40),
    "tender": (0.85, 0.55, 0.55, 0.65),
}


def coefficients(gamma, kind: str, A_F: float, A_L: float, x_L: float, L: float):
    """(C_X, C_Y, C_N) at gamma [rad] (module docstring) for the ship type ``kind``."""
    CDt, bow, stern, delta = TYPES[kind]
    g = np.asarray(gamma, float)
    a = np.abs(g)
    CDlAF = np.where(a <= np.pi / 2, bow, stern)
    den = 1 - 0.5 * delta * (1 - CDlAF * A_F / A_L / CDt) * np.sin(2 * a) ** 2
    CX = -CDlAF * np.cos(a) / den
    CY_abs = CDt * np.sin(a) / den
    sign = np.where(g < 0, -1.0, 1.0)
    CN = sign * (x_L / L - 0.18 * (a - np.pi / 2)) * CY_abs
    return CX, sign * CY_abs, CN


def loads(u_rw, v_rw, kind: str, A_F: float, A_L: float, x_L: float, L: float):
    """(X, Y, N) [N, N, N m] in the ship's axes at midship from the ship's velocity relative to the
    air (u_rw, v_rw) [m/s] (ship velocity less wind velocity, in the ship's axes)."""
    gamma = -np.arctan2(v_rw, u_rw)
    q = 0.5 * RHO_AIR * (u_rw * u_rw + v_rw * v_rw)
    CX, CY, CN = coefficients(gamma, kind, A_F, A_L, x_L, L)
    return q * A_F * CX, q * A_L * CY, q * A_L * L * CN


def air_loads(truth, X, air_north, air_east, windage: dict) -> Loads:
    """The loads (``contracts.Loads``) of the air moving at (air_north, air_east) [m/s] over ground
    on the ship of state X (its velocity over ground, current included), for the ship's
    ``windage`` (``build.windage``): surge and sway forces, the yaw moment over ``truth.yaw_inertia``."""
    psi = X[2]
    gx, gy = truth.velocity(psi, truth.states(X))
    rx, ry = gx - air_north, gy - air_east  # the ship against the air, over ground
    c, s = np.cos(psi), np.sin(psi)
    Xw, Yw, Nw = loads(rx * c + ry * s, -rx * s + ry * c, **windage)
    return Loads(w=Nw / truth.yaw_inertia, Y=Yw, X=Xw)


class HullWind:
    """The ``wind`` group's wind on a 3-DOF plant's hull (module docstring), per replicate: mean
    speed V [m/s], gust components (``wind.gusts``: frequencies f [Hz], amplitudes [m/s], phases
    [rad], arrays (N, n)), the direction it blows towards theta [rad, from north] and the ship's
    windage (``build.windage``)."""

    def __init__(self, V: float, theta: float, gusts, windage: dict):
        self.V, self.windage = V, windage
        self.c, self.s = np.cos(theta), np.sin(theta)
        self.f, self.amp, self.phi = gusts

    def loads(self, truth, X, t: float) -> Loads:
        """The loads at time t [s] and state X, to be held over the next step."""
        V = self.V + np.sum(self.amp * np.cos(2 * np.pi * self.f * t + self.phi), axis=-1)
        return air_loads(truth, X, V * self.c, V * self.s, self.windage)
