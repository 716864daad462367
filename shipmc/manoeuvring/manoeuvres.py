r"""Manoeuvres: the standard trials of a truth plant, open loop, and the design models fitted to them.

Definitions (IMO MSC.137(76) and its explanatory notes MSC/Circ.1053), all from a straight run
at the approach speed U, rudder commanded through the configured servo (angle and rate limits),
to starboard (``side=1``) or to port (``side=-1``; the indices are then given as if mirrored to
starboard, positive, so the two sides compare directly)::

    turning circle   rudder delta to starboard at t = 0 and held
                     advance   = distance along the original course when the heading has changed 90 deg
                     transfer  = distance across it at 90 deg;  tactical diameter = across it at 180 deg
    zig-zag a/b      rudder a to starboard; reversed to -a when the heading has changed b to starboard,
                     back to +a at b to port, ...; the n-th overshoot angle is how far the heading
                     goes beyond +-b after the n-th reversal
    spiral           (Dieudonne) steady yaw rate r at each rudder angle, from a long run per angle

The plant is the same :class:`~shipmc.plants.vessel.Truth` the closed loop integrates (servo, kinematics,
the plant's u, v rows), by RK4 at ``dt``; the command is held over each step (a helmsman's or
autopilot's zero-order hold).

The same index functions (:func:`overshoots`, :func:`turning_indices`) read measured trials
(``shipmc.manoeuvring.trials``), so that a simulated and a measured index are the same computation.

Nomoto fit [the identification procedure the ship configs' K, T come from]: the model
r' = -a1 r - a2 r^3 + b (delta - delta_0) (Nomoto's first order with a2 = 0, Norrbin's cubic with
a2 fitted) is simulated with the rudder angle delta(t) of a trial (the 10/10 zig-zag of the truth
plant, or a measured one), and (a1, b, delta_0[, a2]) minimise the squared heading and yaw-rate
errors (each scaled by its range) over the trial (scipy ``least_squares``); K = b/a1, T = 1/a1.
In (a1, b) the fit is unbounded unless bounds are asked for, so a course-unstable ship (a1 < 0:
T < 0, K < 0) is found, not clipped; a bound that holds the optimum is reported by name in
``at_bound``.  delta_0 takes up an asymmetry such as the propeller's, which the controllers' ESO
estimates as a disturbance.  ``python -m pipelines.manoeuvres`` writes the fits beside the trials.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import least_squares

from shipmc.plants.vessel import Ship, Truth, ideal_rudder


def initial_state(truth: Truth, N: int = 1, x0=None) -> np.ndarray:
    """The state rows (truth.rows, N) of a straight run (psi = 0, heading north, at the plant's
    approach speed), or of ``x0`` = (x, y, psi, u, v, r) [m, m, rad, m/s, m/s, rad/s] (each a
    number or an array (N,)) with the rudder amidships; a yaw-only plant has no
    (u, v) rows and moves at the ship's speed U."""
    X = np.zeros((truth.rows, N))
    if truth.ip:
        X[truth.ip] = truth.plant.init(N)
    if x0 is not None:
        x, y, psi, u, v, r = x0
        X[0], X[1], X[2], X[3] = x, y, psi, r
        if truth.ip:
            X[truth.ip.start], X[truth.ip.start + 1] = u, v
    return X


def run(truth: Truth, command, duration: float, dt: float, N: int = 1, x0=None, before_step=None) -> dict:
    """Integrate ``truth`` for ``duration`` [s] from :func:`initial_state` (a straight run, or ``x0``).
    ``command(t, X)`` gives the rudder command delta_E [rad] (N,) at the start of each step;
    ``before_step(t, X)``, if given, sets what else the step holds (a replay's propeller rate) and
    returns the environment's loads held over it (``contracts.Loads``, a replay's wind) or None.
    Returns arrays (n_t, N): t [s], x, y [m], psi [rad] (unwrapped), r [rad/s], delta [rad], u, v [m/s]."""
    X = initial_state(truth, N, x0)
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
        loads = before_step(i * dt, X) if before_step is not None else None
        dE = command(i * dt, X)
        if truth.ideal_servo:  # the step's rudder is the command itself: no servo row to hold it
            out["delta"][i] = ideal_rudder(dE, truth.ship)
        truth.rates(X, dE, 0.0, k[0], loads)
        truth.rates(X + 0.5 * dt * k[0], dE, 0.0, k[1], loads)
        truth.rates(X + 0.5 * dt * k[1], dE, 0.0, k[2], loads)
        truth.rates(X + dt * k[2], dE, 0.0, k[3], loads)
        X = X + (k[0] + 2 * k[1] + 2 * k[2] + k[3]) * (dt / 6)
    if truth.ideal_servo:
        out["delta"][n] = out["delta"][n - 1] if n else 0.0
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


def turning_indices(t, x, y, psi, r, u, v, U0: float, side: float = 1.0) -> dict:
    """The turning circle's indices of a trace from its execute (t = 0 there; x along the
    original course, y across it, psi from it [m, m, rad], r [rad/s], u, v [m/s] arrays) at
    approach speed U0 [m/s], the turn to ``side`` (+1 starboard, -1 port) mirrored to starboard:
    advance, transfer, tactical diameter [m] (at 90 and 180 deg), steady turning diameter [m], time
    to 90 deg [s], steady yaw rate [deg/s], speed ratio and drift angle [deg] (means over the last
    full circle, so that a measured trial's noise averages out), the largest drift [deg]; NaN where
    the heading never reaches 180 deg (or 540 deg for the steady values)."""
    y, psi, r, v = side * y, side * psi, side * r, side * v
    drift = max_drift_deg({"u": u, "v": v})
    nan = {k: np.nan for k in ("advance_m", "transfer_m", "tactical_diameter_m", "time_90_s")}
    if psi[-1] < np.pi:
        return nan | {"max_drift_deg": drift}
    t90, t180 = _cross(t, psi, np.pi / 2), _cross(t, psi, np.pi)
    out = {
        "advance_m": float(np.interp(t90, t, x)),
        "transfer_m": float(np.interp(t90, t, y)),
        "tactical_diameter_m": float(np.interp(t180, t, y)),
        "time_90_s": float(t90),
        "max_drift_deg": drift,
    }
    last = psi >= psi[-1] - 2 * np.pi  # the last full circle: steady turning
    steady = psi[-1] - 2 * np.pi > np.pi
    out["steady_diameter_m"] = float(max(np.ptp(x[last]), np.ptp(y[last]))) if steady else np.nan
    out["steady_r_deg_s"] = float(np.rad2deg(r[last].mean())) if steady else np.nan
    out["steady_speed_ratio"] = float(np.hypot(u[last], v[last]).mean() / U0) if steady else np.nan
    out["steady_drift_deg"] = float(np.rad2deg(np.arctan2(-v[last], u[last]).mean())) if steady else np.nan
    return out


def turning_circle(
    truth: Truth, delta: float, dt: float = 0.5, duration: float | None = None, side: float = 1.0
) -> dict:
    """Turning circle at rudder delta [rad] to ``side`` (+1 starboard, -1 port): :func:`turning_indices`."""
    return turning_circles(truth, delta, dt, duration, side)[0]


def turning_circles(
    truth: Truth, delta: float, dt: float = 0.5, duration: float | None = None, side: float = 1.0, N: int = 1
) -> list[dict]:
    """:func:`turning_circle` of each of the N replicates of ``truth`` (one coefficient set per
    column, say), integrated together."""
    ship = truth.ship
    duration = duration or 40 * ship.L / ship.U
    tr = run(truth, lambda t, X: np.full(X.shape[1], side * delta), duration, dt, N)
    keys = ("t", "x", "y", "psi", "r", "u", "v")
    return [turning_indices(*(tr[k][:, j] for k in keys), ship.U, side) for j in range(N)]


def overshoots(psi, reversals, psi_switch: float | None, first: float = 1.0) -> list[float]:
    """Overshoot angles [deg] of a zig-zag: after each rudder reversal (``reversals``: sample
    indices, in order), how far the heading psi [rad, from the initial course] goes beyond
    +-psi_switch [rad] (None: beyond the heading at that reversal, for a measured trial whose
    reference course is not known) before the next reversal; ``first`` is the sign of the first
    turn (+1 starboard).  The n-th value follows the n-th reversal; NaN where the heading had not
    turned back before the next reversal or the trace's end."""
    bounds = list(reversals) + [len(psi)]
    sgn, out = first, []
    for a, b in zip(bounds[:-1], bounds[1:]):
        seg = sgn * psi[a:b]
        k = int(np.argmax(seg))
        level = seg[0] if psi_switch is None else psi_switch
        out.append(float(np.rad2deg(seg[k] - level)) if k < len(seg) - 1 else np.nan)
        sgn = -sgn
    return out


def _zigzag_run(truth: Truth, delta, psi_switch, dt, reversals, side, N):
    """The zig-zag's trace (:func:`run`) and, per replicate, the sample indices of its reversals."""
    ship = truth.ship
    state = np.full(N, side)
    at = [[] for _ in range(N)]

    def command(t, X):
        psi = X[2]
        new = np.where(
            (state > 0) & (psi >= psi_switch), -1.0, np.where((state < 0) & (psi <= -psi_switch), 1.0, state)
        )
        for j in np.flatnonzero(new != state):
            at[j].append(int(round(t / dt)))
        state[:] = new
        return delta * state

    duration = (reversals + 1.5) * 12 * ship.L / ship.U
    return run(truth, command, duration, dt, N), at


def zigzag(
    truth: Truth, delta: float, psi_switch: float, dt: float = 0.1, reversals: int = 4, side: float = 1.0
) -> dict:
    """Zig-zag delta/psi_switch [rad], the first turn to ``side`` (+1 starboard, -1 port): the
    overshoot angles [deg] (:func:`overshoots`), the reversal times [s] and the trace."""
    tr, (at,) = _zigzag_run(truth, delta, psi_switch, dt, reversals, side, 1)
    psi, dl = tr["psi"][:, 0], tr["delta"][:, 0]
    # reversal n happens at the n-th crossing of +-psi_switch
    o = overshoots(psi, at[: reversals + 1], psi_switch, side)
    return {
        "overshoots_deg": o[:reversals],
        "t_reversals_s": [i * dt for i in at[:reversals]],
        "trace": tr,
        "delta": dl,
    }


def zigzag_overshoots(
    truth: Truth, delta: float, psi_switch: float, dt: float = 0.1, reversals: int = 2, side: float = 1.0, N: int = 1
) -> np.ndarray:
    """The first ``reversals`` overshoot angles [deg] of :func:`zigzag` for each of the N
    replicates of ``truth``, integrated together: (N, reversals), NaN where one was not reached."""
    tr, at = _zigzag_run(truth, delta, psi_switch, dt, reversals, side, N)
    o = [overshoots(tr["psi"][:, j], at[j][: reversals + 1], psi_switch, side) for j in range(N)]
    return np.array([(row + [np.nan] * reversals)[:reversals] for row in o])


def spiral(truth_for, deltas, duration: float, dt: float = 0.5) -> np.ndarray:
    """Steady yaw rate [rad/s] at each rudder angle in ``deltas`` [rad] (one replicate each);
    ``truth_for(N)`` builds the plant for a batch of N."""
    deltas = np.asarray(deltas, float)
    tr = run(truth_for(deltas.size), lambda t, X: deltas, duration, dt, N=deltas.size)
    return tr["r"][-1]


def nomoto_response(t, delta, a1, b, r0: float = 0.0, a2=0.0):
    """r(t) [rad/s] of r' = -a1 r - a2 r^3 + b delta on the uniform grid t [s], delta [rad] held at
    its step mean; a1, b, a2 numbers or arrays with a value per step (a speed-scheduled model).
    Linear (a2 = 0): exact for any sign of a1 (to second order in a rudder linear over each step),
    else RK4 per step."""
    h = t[1] - t[0]
    dm = 0.5 * (delta[1:] + delta[:-1])
    n = len(dm)
    a1, b, a2 = (np.broadcast_to(np.asarray(c, float), (n,)) for c in (a1, b, a2))
    r = np.empty_like(np.asarray(t, float))
    r[0] = r0
    if not a2.any():
        a = np.exp(-a1 * h)
        small = np.abs(a1 * h) < 1e-12
        gain = np.where(small, b * h, b * -np.expm1(-a1 * h) / np.where(small, 1.0, a1)) * dm
        for i in range(n):
            r[i + 1] = a[i] * r[i] + gain[i]
        return r
    for i in range(n):
        x, u, c1, c2, c3 = r[i], dm[i], a1[i], a2[i], b[i]

        def f(x):
            return -c1 * x - c2 * x**3 + c3 * u

        k1 = f(x)
        k2 = f(x + 0.5 * h * k1)
        k3 = f(x + 0.5 * h * k2)
        k4 = f(x + h * k3)
        r[i + 1] = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return r


def heading(t, r):
    """psi(t) [rad] from r(t) by the trapezoidal rule, psi(0) = 0."""
    return np.concatenate([[0.0], np.cumsum(0.5 * (r[1:] + r[:-1]) * np.diff(t))])


#: the fit's default bounds: a neutral rudder within +-0.2 rad (11 deg), a cubic damping that
#: bounds the turn (a2 >= 0: an unstable ship's spiral loop, not a runaway); the rest free
FIT_BOUNDS = {"delta_0": (-0.2, 0.2), "a2": (0.0, np.inf)}


def fit_nomoto(t, delta, psi, r, K0: float, T0: float, cubic: bool = False, bounds=None, U=None, L=None) -> dict:
    """r' = -a1 r - a2 r^3 + b (delta - delta_0) fitted to the heading psi(t) [rad] and yaw rate
    r(t) [rad/s] of a trial with rudder delta(t) [rad] on a uniform grid t [s] (residuals scaled by
    their ranges; the module docstring), from the guess K0 [1/s], T0 [s]; a2 = 0 (Nomoto) unless
    ``cubic`` (Norrbin).  ``bounds``: {name: (lo, hi)} over a1 [1/s], b [1/s^2], a2 [s/rad^2],
    delta_0 [rad] (default :data:`FIT_BOUNDS`).

    With the trial's speed U(t) [m/s] and the ship's length L [m] the model is Nomoto's scaled
    one, K' = K L/U, T' = T U/L and n3' = n3 (U/L)^2 held (``Ship.at_speed``): a1 = (U/L)/T',
    b = (U/L)^2 K'/T', a2 = (n3'/T') L/U per step, and (a1, b, a2) are reported at the mean
    speed; a slowly accelerating pond trial is then one model, not a blend.

    Returns K = b/a1 [1/s], T = 1/a1 [s] (negative for a course-unstable ship; infinite at
    a1 = 0), a1, b, a2, alpha = a2/b [s^3] (the ship config's Norrbin coefficient), delta_0 [rad],
    the speed ``U`` [m/s] they hold at, ``stable`` (a1 > 0), the RMS heading [rad] and yaw-rate
    [rad/s] errors, and ``at_bound``: the names of the parameters a bound holds."""
    ps, rs = np.ptp(psi) or 1.0, np.ptp(r) or 1.0
    names = ["a1", "b", "delta_0"] + (["a2"] if cubic else [])
    lim = {**FIT_BOUNDS, **(bounds or {})}
    lo = [lim.get(n, (-np.inf, np.inf))[0] for n in names]
    hi = [lim.get(n, (-np.inf, np.inf))[1] for n in names]
    if U is None:
        Um, per_step = None, (1.0, 1.0, 1.0)
    else:  # the scale of each step's coefficients against their values at the mean speed
        Us = 0.5 * (U[1:] + U[:-1])
        Um = float(np.mean(U))
        per_step = (Us / Um, (Us / Um) ** 2, Um / Us)
    # three starts, from the guess's damping, a tenth of it and its negative (a course-unstable
    # ship's basin), the fit with the least cost kept
    starts = [np.clip([c / T0, K0 / T0, 0.0] + ([0.0] if cubic else []), lo, hi) for c in (1.0, 0.1, -0.1)]

    def model(p):
        a1, b, a2 = p[0] * per_step[0], p[1] * per_step[1], (p[3] if cubic else 0.0) * per_step[2]
        return nomoto_response(t, delta - p[2], a1, b, r[0], a2)

    def resid(p):
        rm = model(p)
        return np.concatenate([(heading(t, rm) + psi[0] - psi) / ps, (rm - r) / rs])

    with np.errstate(over="ignore", invalid="ignore"):  # a trial step of the search can run away
        fits = [least_squares(resid, x0, bounds=(lo, hi), x_scale="jac") for x0 in starts]
    res = min(fits, key=lambda f: f.cost if np.isfinite(f.cost) else np.inf)
    p = dict(zip(names, map(float, res.x)))
    p.setdefault("a2", 0.0)
    rm = model(res.x)
    span = np.subtract(hi, lo)
    held = [n for n, v, a, z, w in zip(names, res.x, lo, hi, span) if min(v - a, z - v) <= 1e-6 * min(w, 1.0)]
    a1, b = p["a1"], p["b"]
    return {
        "K": b / a1 if a1 else np.inf,
        "T": 1 / a1 if a1 else np.inf,
        **p,
        "alpha": p["a2"] / b if b else np.nan,
        "U": Um,
        "stable": a1 > 0,
        "psi_rms": float(np.sqrt(np.mean((heading(t, rm) + psi[0] - psi) ** 2))),
        "r_rms": float(np.sqrt(np.mean((rm - r) ** 2))),
        "at_bound": held,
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
