r"""Manoeuvres: the standard trials of a truth plant, open loop, and the Nomoto fit to them.

Definitions (IMO MSC.137(76) and its explanatory notes MSC/Circ.1053), all from a straight run
at the approach speed U, rudder commanded through the configured servo (angle and rate limits)::

    turning circle   rudder delta to starboard at t = 0 and held
                     advance   = distance along the original course when the heading has changed 90 deg
                     transfer  = distance across it at 90 deg;  tactical diameter = across it at 180 deg
    zig-zag a/b      rudder a to starboard; reversed to -a when the heading has changed b to starboard,
                     back to +a at b to port, ...; the n-th overshoot angle is how far the heading
                     goes beyond +-b after the n-th reversal
    spiral           (Dieudonne) steady yaw rate r at each rudder angle, from a long run per angle

The plant is the same :class:`~shipmc.vessel.Truth` the closed loop integrates (servo, kinematics,
the plant's u, v rows), by RK4 at ``dt``; the command is held over each step (a helmsman's or
autopilot's zero-order hold).

Nomoto fit [the identification procedure the ship configs' K, T come from]: the first-order model
T r' + r = K (delta - delta_0) is simulated with the rudder angle delta(t) recorded in the 10/10
zig-zag of the truth plant, and (K, T, delta_0) minimise the squared heading and yaw-rate errors
(each scaled by its range) over the trial (four reversals; scipy ``least_squares``); delta_0 takes
up an asymmetry such as the propeller's, which the controllers' ESO estimates as a disturbance.
``python -m pipelines.manoeuvres`` writes the fits beside the trials.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import least_squares

from .vessel import Ship, Truth


def run(truth: Truth, command, duration: float, dt: float, N: int = 1) -> dict:
    """Integrate ``truth`` from a straight run (psi = 0, heading north) for ``duration`` [s].
    ``command(t, X)`` gives the rudder command delta_E [rad] (N,) at the start of each step.
    Returns arrays (n_t, N): t [s], x, y [m], psi [rad] (unwrapped), r [rad/s], delta [rad], u, v [m/s]."""
    X = np.zeros((truth.rows, N))
    if truth.ip:
        X[truth.ip] = truth.plant.init(N)
    n = int(round(duration / dt))
    out = {k: np.empty((n + 1, N)) for k in ("x", "y", "psi", "r", "delta", "u", "v")}
    k = [np.empty_like(X) for _ in range(4)]
    for i in range(n + 1):
        q = truth.states(X)
        for j, key in enumerate(("x", "y", "psi", "r", "delta")):
            out[key][i] = X[j]
        out["u"][i] = q[0] if q is not None else truth.ship.U
        out["v"][i] = q[1] if q is not None else 0.0
        if i == n:
            break
        dE = command(i * dt, X)
        truth.rates(X, dE, 0.0, k[0])
        truth.rates(X + 0.5 * dt * k[0], dE, 0.0, k[1])
        truth.rates(X + 0.5 * dt * k[1], dE, 0.0, k[2])
        truth.rates(X + dt * k[2], dE, 0.0, k[3])
        X = X + (k[0] + 2 * k[1] + 2 * k[2] + k[3]) * (dt / 6)
    out["t"] = np.arange(n + 1)[:, None] * dt * np.ones((1, N))
    return out


def max_drift_deg(trace) -> float:
    """The largest drift angle |beta| = |atan2(-v, u)| of a trial [deg]."""
    return float(np.rad2deg(np.abs(np.arctan2(-trace["v"], trace["u"])).max()))


def _cross(t, y, level):
    """First time y(t) reaches level (linear interpolation), NaN if never."""
    i = np.nonzero(y >= level)[0]
    if not i.size or i[0] == 0:
        return np.nan
    j = i[0]
    return np.interp(level, [y[j - 1], y[j]], [t[j - 1], t[j]])


def turning_circle(truth: Truth, delta: float, dt: float = 0.5, duration: float | None = None) -> dict:
    """Turning circle to starboard at rudder delta [rad]: advance, transfer, tactical diameter [m],
    steady turning diameter [m], steady speed and drift angle, time to 90 deg [s], the largest
    drift angle of the trial [deg]."""
    ship = truth.ship
    duration = duration or 40 * ship.L / ship.U
    tr = run(truth, lambda t, X: np.full(X.shape[1], delta), duration, dt)
    t, x, y, psi = tr["t"][:, 0], tr["x"][:, 0], tr["y"][:, 0], tr["psi"][:, 0]
    drift = max_drift_deg(tr)
    if psi[-1] < np.pi:
        return {"advance_m": np.nan, "transfer_m": np.nan, "tactical_diameter_m": np.nan, "max_drift_deg": drift}
    t90, t180 = _cross(t, psi, np.pi / 2), _cross(t, psi, np.pi)
    last = psi >= psi[-1] - 2 * np.pi  # the last full circle: steady turning
    U_end = np.hypot(tr["u"][-1, 0], tr["v"][-1, 0])
    return {
        "advance_m": float(np.interp(t90, t, x)),
        "transfer_m": float(np.interp(t90, t, y)),
        "tactical_diameter_m": float(np.interp(t180, t, y)),
        "steady_diameter_m": float(max(np.ptp(x[last]), np.ptp(y[last]))) if psi[-1] - 2 * np.pi > np.pi else np.nan,
        "time_90_s": float(t90),
        "steady_r_deg_s": float(np.rad2deg(tr["r"][-1, 0])),
        "steady_speed_ratio": float(U_end / ship.U),
        "steady_drift_deg": float(np.rad2deg(np.arctan2(-tr["v"][-1, 0], tr["u"][-1, 0]))),
        "max_drift_deg": drift,
    }


def zigzag(truth: Truth, delta: float, psi_switch: float, dt: float = 0.1, reversals: int = 4) -> dict:
    """Zig-zag delta/psi_switch [rad] to starboard first: overshoot angles [deg] and the trace."""
    ship = truth.ship
    side = np.ones(1)

    def command(t, X):
        psi = X[2]
        side[:] = np.where(
            (side > 0) & (psi >= psi_switch), -1.0, np.where((side < 0) & (psi <= -psi_switch), 1.0, side)
        )
        return delta * side

    duration = (reversals + 1.5) * 12 * ship.L / ship.U
    tr = run(truth, command, duration, dt)
    psi, dl = tr["psi"][:, 0], tr["delta"][:, 0]
    overshoots, t_rev = [], []
    # reversal n happens at the n-th crossing of +-psi_switch; its overshoot is the heading's
    # excursion beyond that level before the heading turns back
    sgn = 1.0
    i = 0
    while len(overshoots) < reversals:
        hit = np.nonzero(sgn * psi[i:] >= psi_switch)[0]
        if not hit.size:
            break
        j = i + hit[0]
        back = np.nonzero(sgn * np.diff(psi[j:]) < 0)[0]
        if not back.size:
            break
        k = j + back[0]
        overshoots.append(float(np.rad2deg(sgn * psi[k] - psi_switch)))
        t_rev.append(float(tr["t"][j, 0]))
        sgn, i = -sgn, k
    return {"overshoots_deg": overshoots, "t_reversals_s": t_rev, "trace": tr, "delta": dl}


def spiral(truth_for, deltas, duration: float, dt: float = 0.5) -> np.ndarray:
    """Steady yaw rate [rad/s] at each rudder angle in ``deltas`` [rad] (one replicate each);
    ``truth_for(N)`` builds the plant for a batch of N."""
    deltas = np.asarray(deltas, float)
    tr = run(truth_for(deltas.size), lambda t, X: deltas, duration, dt, N=deltas.size)
    return tr["r"][-1]


def nomoto_response(t, delta, K: float, T: float, r0: float = 0.0):
    """r(t) [rad/s] of T r' + r = K delta on the uniform grid t, delta held at its step mean
    (exact for a rudder linear over each step to second order)."""
    a = np.exp(-(t[1] - t[0]) / T)
    dm = 0.5 * (delta[1:] + delta[:-1])
    r = np.empty_like(np.asarray(t, float))
    r[0] = r0
    for i in range(len(dm)):
        r[i + 1] = a * r[i] + K * (1 - a) * dm[i]
    return r


def heading(t, r):
    """psi(t) [rad] from r(t) by the trapezoidal rule, psi(0) = 0."""
    return np.concatenate([[0.0], np.cumsum(0.5 * (r[1:] + r[:-1]) * np.diff(t))])


def fit_nomoto(t, delta, psi, r, K0: float, T0: float) -> dict:
    """T r' + r = K (delta - delta_0) fitted to the heading psi(t) and yaw rate r(t) of a trial
    (residuals scaled by their ranges): K [1/s], T [s], delta_0 [rad] (the rudder the plant needs
    to go straight, e.g. a propeller's asymmetry), RMS heading error [rad]."""
    ps, rs = np.ptp(psi) or 1.0, np.ptp(r) or 1.0

    def resid(p):
        rm = nomoto_response(t, delta - p[2], p[0], p[1], r[0])
        return np.concatenate([(heading(t, rm) + psi[0] - psi) / ps, (rm - r) / rs])

    res = least_squares(resid, [K0, T0, 0.0], bounds=([1e-6, 1.0, -0.2], [10.0, 1e4, 0.2]))
    K, T, d0 = res.x
    rm = nomoto_response(t, delta - d0, K, T, r[0])
    return {
        "K": float(K),
        "T": float(T),
        "delta_0": float(d0),
        "psi_rms": float(np.sqrt(np.mean((heading(t, rm) + psi[0] - psi) ** 2))),
    }


def nomoto_from_zigzag(truth: Truth) -> dict:
    """The ship config's Nomoto K, T (with delta_0 and the fit's RMS heading error, see
    :func:`fit_nomoto`) from the truth's 10/10 zig-zag (four reversals), and the trial's largest
    drift angle [deg]."""
    tr = zigzag(truth, np.deg2rad(10), np.deg2rad(10), dt=0.5)["trace"]
    ship: Ship = truth.ship
    fit = fit_nomoto(tr["t"][:, 0], tr["delta"][:, 0], tr["psi"][:, 0], tr["r"][:, 0], ship.K, ship.T)
    fit["max_drift_deg"] = max_drift_deg(tr)
    return fit
