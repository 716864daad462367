r"""MMG coefficients fitted to published manoeuvre indices (a basin's overshoots and turning indices).

Where a facility publishes only the indices of its free-running tests (SIMMAN 2008's KVLCC2:
zig-zag overshoots, turning-circle advance, transfer, tactical diameter, time to 90 deg), a few
coefficients theta of an MMG set (``shipmc/plants/mmg.py``) are fitted so that the simulated
manoeuvres give those indices::

    min_theta  sum_i sum_j r_ij^2 ,   lo <= theta <= hi

    zig-zag i, overshoot j:   r_ij = (o_sim - o_meas) / TOL_OVERSHOOT     [deg / deg]
    turning circle i, index j: r_ij = (x_sim / x_meas - 1) / TOL_TURNING  [- / -]

Choices [documented]: each residual is measured in its tolerance (2 deg of overshoot, 7 % of a
turning index: the benchmark's own acceptance bands), so no other weights are chosen; a manoeuvre
that cannot be simulated to its index (the heading never reaches the switch, a non-finite state)
gives ``PENALTY`` tolerances.  Zig-zags are integrated at ``DT_ZIGZAG`` (0.25 s: overshoots
within 0.05 deg of 0.1 s for KVLCC2's 10/10) and turning circles at 0.5 s, RK4 (``manoeuvres.run``);
scipy's bounded trust-region least squares from the set's own values (``mmgfit.fit_residuals``:
every evaluation integrates each manoeuvre once for the current theta and its forward
differences, one coefficient set per replicate column).  The differences step ``STEP`` (3 %) of
each coefficient: a zig-zag reverses its rudder at the first sample past the switching heading,
so an overshoot is piecewise constant in theta at the step's scale (jumps of about 0.1 deg at
0.25 s), and a difference of 0.1 % would measure those jumps, not the slope.  Bounds: each coefficient keeps its
published sign within a factor ``FACTOR`` of its published value (:func:`bounds`).  A fit that
sees a manoeuvre can match it by memorising; ``pipelines.simman --fit`` therefore predicts each
manoeuvre with the coefficients fitted on the others (leave one manoeuvre out).

Parameters:

============== ====== ===========================================================
TOL_OVERSHOOT  deg    2.0: an overshoot residual's unit
TOL_TURNING    \-     0.07: a turning index's relative residual unit
PENALTY        \-     10: the residual (in tolerances) of a manoeuvre without its index
FACTOR         \-     3: the bounds, sign kept, |theta| within [|theta_0| / 3, 3 |theta_0|]
STEP           \-     0.03: the forward differences' step, relative to |theta|
YAW            \-     N_v, N_r, N_vvv, N_vvr, N_vrr, N_rrr: the yaw coefficients fitted by default
============== ====== ===========================================================
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from shipmc.manoeuvring import manoeuvres as mv
from shipmc.manoeuvring.mmgfit import fit_residuals
from shipmc.plants.mmg import MMG, MMGParams
from shipmc.plants.vessel import Ship, Truth

TOL_OVERSHOOT = 2.0  #: deg
TOL_TURNING = 0.07  #: relative
PENALTY = 10.0  #: tolerances
FACTOR = 3.0
STEP = 0.03
YAW = ("N_v", "N_r", "N_vvv", "N_vvr", "N_vrr", "N_rrr")
DT_ZIGZAG = 0.25  #: s
DT_TURNING = 0.5  #: s
TURNING = ("advance_L", "transfer_L", "tactical_diameter_L", "time_90_s")  #: the fitted turning indices
OVERSHOOTS = ("overshoot1_deg", "overshoot2_deg", "overshoot3_deg")  #: a zig-zag's, in order


@dataclass(frozen=True)
class Manoeuvre:
    """One manoeuvre with its measured indices: ``kind`` "zigzag" (rudder ``delta`` and switching
    heading ``psi_switch`` [rad]; ``measured`` {"overshoot1_deg": ...}) or "turning" (rudder
    ``delta`` [rad]; ``measured`` {index of :data:`TURNING`: value}, distances over L, time in s),
    first turn to ``side`` (+1 starboard, -1 port), on ``ship`` (its approach speed) with the MMG
    set ``params``.  NaN measurements are left out."""

    name: str
    kind: str
    ship: Ship
    params: MMGParams
    delta: float
    side: float
    measured: dict = field(default_factory=dict)
    psi_switch: float = 0.0


def bounds(params: MMGParams, names=YAW) -> dict:
    """{name: (lo, hi)}: the published sign kept, the magnitude within a factor FACTOR."""
    out = {}
    for n in names:
        v = getattr(params, n)
        out[n] = tuple(sorted((v / FACTOR, v * FACTOR)))
    return out


def turning_indices(tc: dict, L: float) -> dict:
    """A turning circle's indices as a basin publishes them: distances over L [m], time to 90 deg
    [s], steady speed over the approach speed (:data:`TURNING` and ``steady_speed_ratio``)."""
    return {
        "advance_L": tc["advance_m"] / L,
        "transfer_L": tc["transfer_m"] / L,
        "tactical_diameter_L": tc["tactical_diameter_m"] / L,
        "time_90_s": tc["time_90_s"],
        "steady_speed_ratio": tc["steady_speed_ratio"],
    }


def indices(m: Manoeuvre, names, thetas: np.ndarray, dt: float | None = None) -> list[dict]:
    """The simulated indices of ``m`` for each coefficient set (column) of ``thetas`` (p, B)."""
    B = thetas.shape[1]
    ones = np.ones(B)
    plant = MMG(replace(m.params, **{n: thetas[i] for i, n in enumerate(names)}))
    truth = Truth(m.ship, plant.bind(m.ship.perturbed(ones, ones, ones)))
    if m.kind == "turning":
        tcs = mv.turning_circles(truth, m.delta, dt or DT_TURNING, side=m.side, N=B)
        return [turning_indices(tc, m.ship.L) for tc in tcs]
    n = 1 + max((j for j, k in enumerate(OVERSHOOTS) if np.isfinite(m.measured.get(k, np.nan))), default=1)
    o = mv.zigzag_overshoots(truth, m.delta, m.psi_switch, dt or DT_ZIGZAG, reversals=n, side=m.side, N=B)
    return [dict(zip(OVERSHOOTS, o[b])) for b in range(B)]


def residuals(manoeuvres, names, thetas: np.ndarray) -> np.ndarray:
    """The residuals (m, B) of the coefficient sets ``thetas`` (p, B) over ``manoeuvres``, in
    tolerances (module docstring)."""
    out = []
    for m in manoeuvres:
        sims = indices(m, names, thetas)
        for k, meas in m.measured.items():
            if not np.isfinite(meas):
                continue
            sim = np.array([s[k] for s in sims])
            r = (sim - meas) / TOL_OVERSHOOT if m.kind == "zigzag" else (sim / meas - 1) / TOL_TURNING
            out.append(np.where(np.isfinite(r), r, PENALTY))
    return np.array(out)


def fit(manoeuvres, params: MMGParams, names=YAW, max_nfev: int = 30) -> dict:
    """The coefficients ``names`` of ``params`` fitted to ``manoeuvres`` (module docstring):
    ``mmgfit.fit_residuals``' result, its cost in squared tolerances."""

    def residual(ns, thetas):
        return residuals(manoeuvres, ns, thetas)

    return fit_residuals(residual, params, bounds(params, names), max_nfev, step=STEP, floor=0.0)
