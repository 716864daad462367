r"""MMG coefficients identified from measured free-running trials (system identification).

A few coefficients theta of an MMG set (``shipmc/plants/mmg.py``; by default the hull's linear and
cross-flow terms) are fitted so that the trials' replays (``shipmc.manoeuvring.openloop.replay``: the measured
rudder, propeller rate and wind, open loop from the measured state) follow the records::

    min_theta  sum_i (1 / n_i) sum_k [ (psi_sim - psi)^2 + (beta_sim - beta)^2 ]_ik ,   lo <= theta <= hi

    i over the trials, k over each replay's samples at 1 s (n_i of them), psi the heading [rad],
    beta = atan2(v, u) the drift angle [rad]; every trial weighs the same whatever its length

Choices [documented]: heading and drift angle, both in radians, so no weights are chosen (a
turn's heading error grows with its turn-rate error, its drift error is what widens or tightens
the circle; position and speed are left to check the fit, not to make it); bounds are the
authors' search bounds (``shipmc.plants.osaka.bounds``); scipy's bounded trust-region least squares
(``trf``) from the set's own values, its Jacobian by forward differences of relative step
``STEP``.  Every residual evaluation replays each trial once for the current theta and each
perturbed one together: the replicate axis carries one coefficient set per column.  A replay
that diverges (non-finite state) gives residuals of ``PENALTY`` rad.  The Osaka group
(Miyauchi et al. 2022) search every coefficient; these few are the ones the starting set gets
wrong in the turns (drift angle half the measured), and fewer free coefficients fit fewer trials
without following their noise: ``pipelines.trials --fit-mmg`` reports each trial's replay with the
coefficients fitted on the *other* trials (leave one out) beside the in-sample fit.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
from scipy.optimize import least_squares

from shipmc.manoeuvring import openloop
from shipmc.plants.mmg import MMG, MMGParams
from shipmc.plants.vessel import Ship, Truth

FREE = ("Y_v", "Y_r", "N_v", "N_r", "C_D", "C_rY", "C_rN")  #: the fitted coefficients by default
STEP = 1e-3  #: the Jacobian's forward-difference step, relative to max(|theta|, 0.1)
SAMPLE = 1.0  #: s: the residuals' sampling interval
PENALTY = 10.0  #: rad: the residual of a diverged replay


def residuals(ship: Ship, params: MMGParams, names, thetas: np.ndarray, records, windage=None) -> np.ndarray:
    """The residual vectors (m, B) of the coefficient sets ``thetas`` (p, B) over ``records``
    (trials), each replayed from its default start to its end with the wind where ``windage``."""
    B = thetas.shape[1]
    ones = np.ones(B)
    plant = MMG(replace(params, **{n: thetas[i] for i, n in enumerate(names)}))  # column j: set j
    truth = Truth(ship, plant.bind(ship.perturbed(ones, ones, ones)))
    out = []
    for rec in records:
        i0 = openloop.replay_start(rec)
        tr = openloop.replay(truth, rec, start=i0, windage=windage, N=B)
        w = rec.window(i0, i0 + tr["t"].shape[0])
        k = slice(None, None, max(int(round(SAMPLE / w.dt)), 1))
        d_psi = tr["psi"][k] - w.psi[k, None]
        d_beta = np.arctan2(tr["v"][k], tr["u"][k]) - np.arctan2(w.v[k], w.u[k])[:, None]
        r = np.concatenate([d_psi, d_beta]) / np.sqrt(d_psi.shape[0])
        out.append(np.where(np.isfinite(r), r, PENALTY))
    return np.concatenate(out)


def fit(ship: Ship, params: MMGParams, records, bounds: dict, windage=None, max_nfev: int = 40) -> dict:
    """The coefficients ``bounds`` names ({field: (lo, hi)}) fitted to ``records`` (module
    docstring) from their values in ``params``: :func:`fit_residuals` of :func:`residuals`."""
    return fit_residuals(
        lambda names, th: residuals(ship, params, names, th, records, windage), params, bounds, max_nfev
    )


def fit_residuals(
    residual, params: MMGParams, bounds: dict, max_nfev: int = 40, step: float = STEP, floor: float = 0.1
) -> dict:
    """min ||residual(names, theta)||^2 over the coefficients ``bounds`` names ({field: (lo,
    hi)}), from their values in ``params``; ``residual(names, thetas (p, B)) -> (m, B)`` evaluates
    B coefficient sets at once (the start and its forward differences together, of step
    ``step * max(|theta|, floor)``).  Returns
    {"values": {field: value}, "start": {field: value}, "cost_start", "cost" (the objective),
    "at_bound" (fields on a bound), "nfev", "status" (scipy's message)}."""
    names = list(bounds)
    lo = np.array([bounds[n][0] for n in names], float)
    hi = np.array([bounds[n][1] for n in names], float)
    x0 = np.clip(np.array([getattr(params, n) for n in names], float), lo, hi)
    cache: dict = {}

    def evaluate(x):
        key = x.tobytes()
        if key not in cache:
            h = step * np.maximum(np.abs(x), floor)
            h = np.where(x + h > hi, -h, h)  # step inwards at an upper bound
            thetas = np.column_stack([x, x[:, None] + np.diag(h)])
            R = residual(names, thetas)
            cache.clear()
            cache[key] = R[:, 0], (R[:, 1:] - R[:, :1]) / h
        return cache[key]

    r0 = evaluate(x0)[0]  # the start's residuals: least_squares' first call finds them cached
    res = least_squares(
        lambda x: evaluate(x)[0], x0, jac=lambda x: evaluate(x)[1], bounds=(lo, hi), method="trf", max_nfev=max_nfev
    )
    near = (res.x - lo <= 1e-4 * (hi - lo)) | (hi - res.x <= 1e-4 * (hi - lo))  # trf nears a bound, never on it
    return {
        "values": dict(zip(names, map(float, res.x))),
        "start": dict(zip(names, map(float, x0))),
        "cost_start": float(np.sum(r0**2)),
        "cost": float(np.sum(res.fun**2)),
        "at_bound": [n for n, b in zip(names, near) if b],
        "nfev": int(res.nfev),
        "status": str(res.message),
    }
