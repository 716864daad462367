r"""Open loop: a measured trial's rudder and propeller replayed through a plant, and the
measured-against-simulated figures (the trial record: ``shipmc.manoeuvring.trials``).

Replay: the plant is integrated by RK4 at the record's own step with the measured rudder angle
(its mean over each step; ``servo=True`` sends it through the ship's servo as an order instead)
and, where the plant has a propeller and the record a rate, the measured rate over each step; a
yaw-only plant moves at its ship's speed U.  What is compared over the replay: RMS heading
[deg], yaw-rate [deg/s], speed [m/s] and position [m] errors, and the trial's indices computed
alike on both (``shipmc.manoeuvring.manoeuvres``: overshoots after each measured rudder reversal, beyond the
heading at the reversal; turning advance, transfer, tactical diameter, steady turn rate and
drift).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from shipmc.environment import windload
from shipmc.manoeuvring import manoeuvres as mv
from shipmc.manoeuvring.trials import LEAD, Trial
from shipmc.plants.vessel import Truth


def replay_start(trial: Trial) -> int:
    """Index where a replay starts by default: :data:`LEAD` before the execute."""
    return max(trial.execute - int(round(LEAD / trial.dt)), 0)


def filled_in(truth: Truth, trial: Trial, start: int) -> list[str]:
    """What a replay of ``trial`` through ``truth`` takes from the config, not from the record: the
    propeller rate of a plant with a propeller where the record has none, the speed of a yaw-only
    plant (its kinematics run at the ship's U, whatever the record's speed)."""
    said = []
    if hasattr(truth.plant, "n") and trial.n is None:
        said.append(f"propeller rate: the plant's n = {truth.plant.n:g} rps (the record has none)")
    if not truth.ip:
        u = float(np.hypot(trial.u[start], trial.v[start]))
        said.append(f"speed: the config's U = {truth.ship.U:g} m/s, yaw-only plant (the record's is {u:.3g} m/s)")
    return said


def replay(
    truth: Truth,
    trial: Trial,
    start: int | None = None,
    end: int | None = None,
    servo: bool = False,
    windage: dict | None = None,
    N: int = 1,
) -> dict:
    """The trial's rudder (and propeller rate) through ``truth`` from the measured state at
    ``start`` (default: :func:`replay_start`) to ``end`` (default: the trial's end); with
    ``windage`` (``build.windage``) and a record with wind, a 3-DOF plant also takes the wind's
    loads (``shipmc.environment.windload``) from the measured air velocity and the simulated ship's motion,
    held over each step.  ``N``: the replicates ``truth`` is bound to (one replay each: the same
    record through plants whose coefficients differ per replicate, ``shipmc.manoeuvring.mmgfit``).  Returns a
    :func:`shipmc.manoeuvring.manoeuvres.run` trace (arrays (n, N)) on the trial's times."""
    i0 = replay_start(trial) if start is None else start
    i1 = trial.end if end is None else end
    w = trial.window(i0, i1)
    dt, t0 = w.dt, w.t[0]
    run_truth = truth if servo else Truth(replace(truth.ship, T_E=0.0), truth.plant, truth.current)
    held = lambda a: np.append(0.5 * (a[1:] + a[:-1]), a[-1])  # noqa: E731  (the mean over each step)
    d = w.delta
    step = held(d)

    def command(t, X):
        return np.full(X.shape[1], step[min(int(round(t / dt)), len(step) - 1)])

    nstep = held(w.n) if w.n is not None and hasattr(truth.plant, "n") else None
    air = w.air_velocity() if windage is not None and truth.ip else None
    if air is not None:
        air = held(air[0]), held(air[1])

    def before(t, X):
        i = min(int(round(t / dt)), len(d) - 1)
        if nstep is not None:
            truth.plant.n = nstep[i]
        return windload.air_loads(run_truth, X, air[0][i], air[1][i], windage) if air is not None else None

    x0 = (w.x[0], w.y[0], w.psi[0], w.u[0], w.v[0], w.r[0])
    n_saved = getattr(truth.plant, "n", None)
    try:
        tr = mv.run(run_truth, command, (len(w.t) - 1) * dt, dt, N, x0=x0, before_step=before)
    finally:
        if n_saved is not None:
            truth.plant.n = n_saved
    tr["t"] = tr["t"] + t0
    return tr


def _frame(t, x, y, psi, i):
    """Time, along, across and heading from sample i (the execute's position and course)."""
    c, s = np.cos(psi[i]), np.sin(psi[i])
    dx, dy = x - x[i], y - y[i]
    return t - t[i], dx * c + dy * s, -dx * s + dy * c, psi - psi[i]


def indices(trial: Trial) -> dict:
    """The trial's indices (``shipmc.manoeuvring.manoeuvres``): a zig-zag's overshoots [deg], each beyond the
    heading at its rudder reversal (a pond's zig-zag reverses at headings that are not symmetric
    about the course at the execute: wind, and the operator's reference); a turn's advance,
    transfer, tactical diameter [m], steady turn rate [deg/s], speed ratio and drift [deg],
    mirrored to starboard."""
    i, kind = trial.execute, trial.kind
    t, x, y, psi = _frame(trial.t, trial.x, trial.y, trial.psi, i)
    if kind == "zigzag":
        o = mv.overshoots(psi[: trial.end], trial.reversals, None, trial.side)
        return {f"overshoot{k + 1}_deg": v for k, v in enumerate(o)}
    if kind == "turn":
        U0 = float(np.hypot(trial.u[i], trial.v[i]))
        sl = slice(i, trial.end)
        return mv.turning_indices(t[sl], x[sl], y[sl], psi[sl], trial.r[sl], trial.u[sl], trial.v[sl], U0, trial.side)
    return {}


def simulated(trial: Trial, tr: dict, i0: int) -> Trial:
    """The replay's trace as a trial on the measured record's indices: samples before ``i0`` (the
    replay's start) and after the replay's end hold the measured values, so that the execute,
    the reversals and the end found on it are the measured ones."""
    sim = trial.window(0, len(trial.t))
    m = tr["t"].shape[0]
    for k in ("x", "y", "psi", "u", "v", "r"):
        a = getattr(sim, k).copy()
        a[i0 : i0 + m] = tr[k][:, 0]
        setattr(sim, k, a)
    return sim


def compare(trial: Trial, tr: dict, i0: int) -> dict:
    """Measured against replayed: RMS heading [deg], yaw-rate [deg/s], speed [m/s] and position
    [m] errors over the replay, and each index measured, simulated and their difference."""
    m = tr["t"].shape[0]
    sl = slice(i0, i0 + m)
    sim = simulated(trial, tr, i0)
    rms = lambda a: float(np.sqrt(np.mean(a**2)))  # noqa: E731
    out = {
        "kind": trial.kind,
        "duration_s": float(tr["t"][-1, 0] - tr["t"][0, 0]),
        "heading_rms_deg": rms(np.rad2deg(sim.psi[sl] - trial.psi[sl])),
        "yaw_rate_rms_deg_s": rms(np.rad2deg(sim.r[sl] - trial.r[sl])),
        "speed_rms_m_s": rms(np.hypot(sim.u[sl], sim.v[sl]) - np.hypot(trial.u[sl], trial.v[sl])),
        "position_rms_m": rms(np.hypot(sim.x[sl] - trial.x[sl], sim.y[sl] - trial.y[sl])),
    }
    ms, ss = indices(trial), indices(sim)
    for k, v in ms.items():
        out[f"{k}_measured"], out[f"{k}_simulated"] = v, ss.get(k, np.nan)
        out[f"{k}_error"] = ss.get(k, np.nan) - v
    return out
