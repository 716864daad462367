"""Benchmark: python -m pipelines.bench [--quick] writes results/bench/bench.csv and prints it.

Throughput in simulated ship-seconds per wall-clock second, for three presets: ``paper``
(``scenario=paper``: ESO-BFTSM, paper gains, continuous-time control, w0 = 100 rad/s, ETD-RK4 at
dt = 0.25 s), ``robust`` (the robust preset as a 10 Hz sampled autopilot on the paper's calibrated
sea) and ``physical`` (the default config: the physical sea, marine sensors, the
Kalman wave filter and the robust ESO-BFTSM at 10 Hz).  Rows:

- batch sizes 1, 16, 256, 4096 in one process (4096: the fastest of three runs), and the whole
  machine (all cores, mc.workers);
- the baseline a user would otherwise write: the same closed loop as a plain scalar Python loop,
  one replicate at a time through scipy.integrate.solve_ivp (RK45, rtol 1e-6), on three replicates,
  with its metrics checked against shipmc's;
- accuracy: relative difference of cross-track RMS, rudder travel and max rudder against a run
  with a 10x smaller step;
- memory: peak traced allocation per replicate (numpy reports its buffers to tracemalloc);
- the cost of each part of the physical sea (sea, sensors, wave filter) and of the 3-DOF truth
  plants (Clarke, MMG), batch 4096, one core;
- the 10,000-replicate study of the robust preset over the full duration in one job;
- with numba installed, the compiled probe (``pipelines.fused``) on the paper preset's 4096
  replicates, against the numpy row at the same step.

``--accuracy``, ``--batches``, ``--grid``, ``--fused`` and ``--profile`` (the default job's time by
stage, ``pipelines.stages``) run one study each (their docstrings).
"""

from __future__ import annotations

import math
import os
import time
import tracemalloc
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.integrate import solve_ivp

from pipelines import common, fused, stages
from pipelines.args import ArgumentParser
from shipmc.assembly import build, montecarlo
from shipmc.simulation.metrics import STEP_INVARIANT

PRESETS = {
    "paper": ["scenario=paper"],
    "robust": ["scenario=paper", "experiment=robust_10hz"],
    "physical": [],  # the default config
}
#: the metrics of the throughput runs' step check (``accuracy``)
STEP_CHECKED = ("xte_rms_m", "rudder_travel_deg", "rudder_max_deg")
OUT = Path("results/bench")


def cfg_of(preset, *over):
    return common.cfg_of(*PRESETS[preset], *over)


def timed(cfg, n, workers=1, repeat=1):
    """(metrics, wall [s], ship-s/s) of the fastest of ``repeat`` runs: single runs of the same
    job scatter by 20 % here."""
    walls = []
    for _ in range(repeat):
        t = time.perf_counter()
        df = montecarlo.run(cfg, workers=workers)
        walls.append(time.perf_counter() - t)
    wall = min(walls)
    return df, wall, n * cfg.sim.duration / wall


def scalar_closed_loop(cfg, i):
    """Replicate ``i`` of the paper preset written as a user would without shipmc: the closed loop
    in plain Python floats (the ``math`` module), one replicate, scipy's ``solve_ivp`` (RK45,
    rtol 1e-6, atol 1e-9), the metrics from its dense output at the sample instants.  Only the data
    come from shipmc (the ship's coefficients, the sea's draw, the start), so that its metrics can
    be checked against shipmc's.  Returns (metrics, wall seconds)."""
    loop = build.build_loop(cfg, [i])
    sh, g, c, f, tr = loop.ship, loop.guidance, loop.controller, loop.forcing, loop.track
    a1, a2, b = float(loop.plant.a1[0]), float(loop.plant.a2[0]), float(loop.plant.b[0])
    A, k = float(tr.A[0, 0]), float(tr.k[0, 0])
    amp, om, ph = (np.asarray(v)[0].tolist() for v in (f.c, f.real.omega_e, f.real.phi))
    w0, ramp, U = c.w0, cfg.waves.ramp, sh.U
    x0, y0, psi0, r0, d0 = (float(v) for v in loop.x0[:, 0])
    sigma = [x0]  # the warm start of the nearest-point search, as any tracker keeps it

    def spow(v, a):
        return math.copysign(abs(v) ** a, v)

    def frame(x, y):
        s = sigma[0]
        for _ in range(2):  # Newton on the squared distance to (s, A sin ks)
            ex, ey = s - x, A * math.sin(k * s) - y
            dyds, d2 = A * k * math.cos(k * s), -A * k * k * math.sin(k * s)
            s -= (ex + ey * dyds) / max(1 + dyds * dyds + ey * d2, 0.1 * (1 + dyds * dyds))
        sigma[0] = s
        dyds, d2 = A * k * math.cos(k * s), -A * k * k * math.sin(k * s)
        n = math.hypot(1.0, dyds)
        tx, ty = 1 / n, dyds / n
        dy = -(x - s) * ty + (y - A * math.sin(k * s)) * tx
        return dy, math.atan2(dyds, 1.0), d2 / n**3, tx, ty

    def wrap(a):
        return (a + math.pi) % (2 * math.pi) - math.pi

    def autopilot(X):
        x, y, psi, r, delta, dpsi_d, z1, z2, z3, r_d, E = X
        dy, psi_p, kappa, tx, ty = frame(x, y)
        vx, vy = U * math.cos(psi), U * math.sin(psi)
        dy_dot = -vx * ty + vy * tx
        psi_p_dot = kappa * (vx * tx + vy * ty) / (1 - kappa * dy)
        rate = -g.l2 * math.tanh(dy_dot + g.l1 * math.tanh(g.l0 * dy))
        e1 = wrap(psi - (dpsi_d + psi_p))
        rbar = -c.c1 * e1 + rate + psi_p_dot
        r_d_dot = (rbar - r_d) / c.tau
        e2 = r - r_d
        sv = E + c.alpha * spow(E, c.gamma) + c.beta * spow(e2, c.lam)
        gain = (1 + c.alpha * c.gamma * abs(E) ** (c.gamma - 1)) / (c.beta * c.lam)
        delta_E = -(z3 - r_d_dot + gain * spow(e2, 2 - c.lam) + c.mu * spow(sv, c.m_over_n) + c.eta * sv) / b
        return dy, e1, vx, vy, rate, r_d_dot, e2, delta_E

    def rhs(t, X):
        x, y, psi, r, delta, dpsi_d, z1, z2, z3, r_d, E = X
        dy, e1, vx, vy, rate, r_d_dot, e2, delta_E = autopilot(X)
        gw = 0.5 * (1 - math.cos(math.pi * t / ramp)) if t < ramp else 1.0
        w = gw * sum(a * math.cos(o * t + p) for a, o, p in zip(amp, om, ph))
        target = min(max(sh.K_E * delta_E, -sh.delta_max), sh.delta_max)
        ddelta = min(max((target - delta) / sh.T_E, -sh.rate_max), sh.rate_max)
        e = z1 - psi
        return [
            vx,
            vy,
            r,
            -a1 * r - a2 * r**3 + b * delta + w,
            ddelta,
            rate,
            z2 - 3 * w0 * e,
            z3 - 3 * w0**2 * e + b * delta,
            -(w0**3) * e,
            r_d_dot,
            e2,
        ]

    # initial state: psi_d on the path tangent, r_d on the virtual yaw rate, the ESO on (psi, r, 0)
    dy, psi_p, kappa, tx, ty = frame(x0, y0)
    vx, vy = U * math.cos(psi0), U * math.sin(psi0)
    rbar = -c.c1 * wrap(psi0 - psi_p) + kappa * (vx * tx + vy * ty) / (1 - kappa * dy)
    X0 = [x0, y0, psi0, r0, d0, 0.0, psi0, r0, 0.0, rbar, 0.0]
    T, dt = cfg.sim.duration, cfg.sim.dt
    t_k = np.arange(round(T / dt) + 1) * dt
    t = time.perf_counter()
    sol = solve_ivp(rhs, (0.0, T), X0, method="RK45", rtol=1e-6, atol=1e-9, dense_output=True)
    wall = time.perf_counter() - t
    Xk = sol.sol(t_k)
    sigma[0] = x0
    dys = np.array([autopilot(Xk[:, j])[0] for j in range(len(t_k))])
    delta = Xk[4]
    metrics = dict(
        xte_rms_m=float(np.sqrt(np.mean(dys**2))),
        rudder_travel_deg=float(np.rad2deg(np.abs(np.diff(delta)).sum())),
        rudder_max_deg=float(np.rad2deg(np.abs(delta).max())),
    )
    return metrics, wall


def solve_ivp_baseline(cfg, indices):
    """Ship-seconds per second of :func:`scalar_closed_loop` over ``indices``, and the largest
    relative difference of its metrics from shipmc's on the same replicates (the check that it is
    the same closed loop)."""
    wall, worst = 0.0, 0.0
    ref = montecarlo.run_batch(cfg, list(indices))
    for j, i in enumerate(indices):
        m, w = scalar_closed_loop(cfg, i)
        wall += w
        worst = max(worst, *(abs(m[k] - ref[k].iloc[j]) / abs(ref[k].iloc[j]) for k in m))
    return len(indices) * cfg.sim.duration / wall, worst


def time_fused(cfg, ref):
    """(ship-s/s, wall [s], metrics' largest relative difference from ``ref``) of the compiled
    probe (pipelines.fused) on the replicates of the shipmc run ``ref``, setup included as in
    :func:`timed`, fastest of three; numba compiles in an untimed first call."""
    fused.run(cfg_of("paper", "sim.duration=1", "mc.runs=1"), [0])
    walls = []
    for _ in range(3):
        t = time.perf_counter()
        m, _ = fused.run(cfg, range(len(ref)))
        walls.append(time.perf_counter() - t)
    diff = max(float(np.max(np.abs(m[k] - ref[k].to_numpy()) / np.abs(ref[k].to_numpy()))) for k in fused.METRICS)
    return len(ref) * cfg.sim.duration / min(walls), min(walls), diff


def row_of(rows, preset, what, batch=4096):
    return next(r for r in rows if (r["preset"], r["what"], r["batch"]) == (preset, what, batch))


def fused_row(add, rows, ref, cfg):
    """The probe's row: its speed-up over the numpy path's batch-4096 row (same replicates, step)."""
    thr, wall, diff = time_fused(cfg, ref)
    ratio = thr / row_of(rows, "paper", "vectorised, one process")["ship_s_per_s"]
    add("paper", "fused numba kernel (probe)", len(ref), 1, thr, wall, vs_numpy_same_step=round(ratio, 2))
    rows[-1]["metrics_vs_shipmc_rel"] = diff
    print(f"        {ratio:.2f} times the numpy path at the same step; metrics within {diff:.1e}")


def peak_bytes_per_replicate(cfg):
    peaks = {}
    for n in (256, 2048):
        tracemalloc.start()
        montecarlo.run_batch(cfg, np.arange(n))
        peaks[n] = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
    return (peaks[2048] - peaks[256]) / (2048 - 256)


def accuracy(cfg, preset, n):
    small = cfg.sim.dt / 10
    ref_over = [f"sim.dt={small}"]
    ref = montecarlo.run(
        cfg_of(preset, f"sim.duration={cfg.sim.duration}", f"mc.runs={n}", *ref_over), workers=os.cpu_count() or 1
    )
    run = montecarlo.run(cfg, workers=os.cpu_count() or 1)
    return {m: float(np.max(np.abs(run[m] - ref[m]) / np.abs(ref[m]))) for m in STEP_CHECKED}


ACCURACY_METRICS = STEP_INVARIANT
TOLERANCE = 0.01  # worst-replicate relative difference allowed against the fine reference
#: the accuracy study's cases: name -> (overrides, candidate steps [s], replicates, duration [s]).
#: Continuous control (the paper preset with each of its controllers) any step the scheme takes;
#: a 10 Hz autopilot (robust, physical) a step that divides its sample time Ts = 0.1 s; and the
#: robustness study's hardest cells (pipelines.robustness: the paper preset on a 2.3 deg/s gear,
#: where the paper-style controllers ride the rate limit), with its replicates and duration
_PAPER_STEPS = (0.05, 0.1, 0.2, 0.25, 0.4, 0.5)
_SLOW = ["ship.rate_max_deg_s=2.3", "metrics.steady_after=400"]
_UNC = ["mc.perturb.K_pct=20", "mc.perturb.T_pct=20", "mc.perturb.alpha_pct=20"]
STUDY = {
    "paper": (PRESETS["paper"], _PAPER_STEPS, 32, 600.0),
    **{
        f"paper/{c}": ([*PRESETS["paper"], f"controller={c}"], (0.1, 0.25, 0.4), 32, 600.0)
        for c in ("eso_bntsm", "backstepping", "pid")
    },
    "robust": (PRESETS["robust"], (0.025, 0.05, 0.1), 32, 600.0),
    "physical": (PRESETS["physical"], (0.025, 0.05, 0.1), 32, 600.0),
    **{
        f"robustness/{c}, 2.3 deg/s, +-20 %": (
            [*PRESETS["paper"], f"controller={c}", *_SLOW, *_UNC],
            (0.05, 0.1, 0.25),
            16,
            800.0,
        )
        for c in ("eso_bntsm", "backstepping")
    },
    "robustness/backstepping, 2.3 deg/s, offset, Hs 5 m": (
        [*PRESETS["paper"], "controller=backstepping", *_SLOW, "start=offset", "waves.Hs=5"],
        (0.05, 0.1, 0.25),
        16,
        800.0,
    ),
}
REFERENCE_DT = 0.01  # s, checked against dt = 0.005 s below


def accuracy_study(case, quick=False, steps=None) -> pd.DataFrame:
    """For each candidate step of a case of :data:`STUDY`, the worst and median relative difference
    of each metric across the replicates against the reference step, and that of the mean over
    the replicates (what a table reports); the reference itself against half its step."""
    over, candidates, runs, duration = STUDY[case]
    runs, duration = (4, 60.0) if quick else (runs, duration)

    def at(dt):
        return montecarlo.run(
            common.cfg_of(*over, f"sim.dt={dt}", f"mc.runs={runs}", f"sim.duration={duration}"),
            workers=os.cpu_count() or 1,
        )

    ref = at(REFERENCE_DT)
    rows = []
    for dt in (*(steps or candidates), REFERENCE_DT / 2):
        t = time.perf_counter()
        run = at(dt)
        wall = time.perf_counter() - t
        both = (run.status != "diverged") & (ref.status != "diverged")
        for m in ACCURACY_METRICS:
            rel = np.abs(run[m][both] - ref[m][both]) / np.abs(ref[m][both])
            rows.append(
                dict(
                    preset=case,
                    dt=dt,
                    metric=m,
                    worst_rel=float(rel.max()),
                    median_rel=float(rel.median()),
                    mean_rel=float(abs(run[m][both].mean() - ref[m][both].mean()) / abs(ref[m][both].mean())),
                    n=int(both.sum()),
                    n_diverged_diff=int((run.status == "diverged").sum() - (ref.status == "diverged").sum()),
                    wall_s=round(wall, 2),
                )
            )
    return pd.DataFrame(rows)


def largest_step(acc: pd.DataFrame) -> float:
    """The largest candidate step whose every metric stays within TOLERANCE on every replicate
    and which makes no replicate diverge that the reference does not."""
    ok = (
        acc[acc.dt != REFERENCE_DT / 2]
        .groupby("dt")
        .apply(
            lambda g: bool((g.worst_rel <= TOLERANCE).all() and (g.n_diverged_diff == 0).all()), include_groups=False
        )
    )
    good = ok[ok].index
    return float(good.max()) if len(good) else float("nan")


def accuracy_main(args) -> None:
    """The whole study, or the cases ``--case`` names (their rows replace theirs in the CSV)."""
    frames = []
    for case in args.case or STUDY:
        acc = accuracy_study(case, quick=args.quick)
        frames.append(acc)
        worst = acc.pivot_table(index="dt", columns="metric", values="worst_rel")
        print(f"\n{case}: worst-replicate relative difference against dt = {REFERENCE_DT} s")
        print(worst.to_string(float_format=lambda v: f"{v:.2e}"))
        print(f"{case}: largest step within {TOLERANCE:.0%} on every metric: dt = {largest_step(acc):g} s", flush=True)
    df = pd.concat(frames, ignore_index=True)
    OUT.mkdir(parents=True, exist_ok=True)
    path = OUT / ("accuracy_quick.csv" if args.quick else "accuracy.csv")
    if args.case and path.exists():
        old = pd.read_csv(path)
        df = pd.concat([old[~old.preset.isin(args.case)], df], ignore_index=True)
    df.to_csv(path, index=False)
    print(f"\nwritten {path}")


BATCHES = (256, 512, 1024, 2048, 4096, 8192, 16384)


def batches_main(args) -> None:
    """Throughput against the batch size on one core, the same replicates in every row: where the
    arrays of one batch stop fitting the caches the throughput falls (results/bench/batches.csv)."""
    runs, dur = (2048, 5.0) if args.quick else (16384, 30.0)
    rows = []
    for preset in ("paper", "physical"):
        for batch in BATCHES:
            cfg = cfg_of(preset, f"sim.duration={dur}", f"mc.runs={runs}", f"mc.batch={batch}")
            _, wall, thr = timed(cfg, runs, repeat=2)
            rows.append(dict(preset=preset, batch=batch, runs=runs, ship_s_per_s=round(thr), wall_s=round(wall, 2)))
            print(f"{preset:8s} batch={batch:6d} {thr:10,.0f} ship-s/s ({wall:.1f} s)", flush=True)
    df = pd.DataFrame(rows)
    OUT.mkdir(parents=True, exist_ok=True)
    name = "batches_quick.csv" if args.quick else "batches.csv"
    df.to_csv(OUT / name, index=False)
    best = df.loc[df.groupby("preset").ship_s_per_s.idxmax()]
    print("fastest batch: " + ", ".join(f"{r.preset} {r.batch}" for r in best.itertuples()))
    print(f"written {OUT / name}")


def grid_main(args) -> None:
    """The grid sweep's projected wall time: a sample of its jobs timed in one process, scaled
    to all of them on this machine's cores (joblib), and per Slurm task with the start-up measured
    in docs/cluster.md."""
    from shipmc.running import cli

    jobs = cli.sweep_jobs(["+sweep=grid", *(["sim.duration=60"] if args.quick else [])])
    k = 4 if args.quick else 24
    sample = [jobs[i] for i in np.linspace(0, len(jobs) - 1, k).astype(int)]  # spread over every factor
    walls = []
    for over in sample:
        t = time.perf_counter()
        montecarlo.run(common.cfg_of(*over), workers=1)
        walls.append(time.perf_counter() - t)
    per_job = float(np.mean(walls))
    cores = os.cpu_count() or 1
    row = dict(
        jobs=len(jobs),
        sampled=k,
        job_s_mean=round(per_job, 2),
        job_s_max=round(max(walls), 2),
        joblib_wall_min=round(len(jobs) * per_job / cores / 60, 1),
        slurm_cpu_h=round(len(jobs) * (per_job + SLURM_STARTUP_S) / 3600, 2),
    )
    print(
        f"grid: {len(jobs)} jobs, {per_job:.2f} s each on one core (mean of {k}, max {max(walls):.2f} s): "
        f"about {row['joblib_wall_min']:g} min on {cores} cores with joblib, "
        f"{row['slurm_cpu_h']:g} CPU-hours as Slurm tasks (with {SLURM_STARTUP_S} s start-up each)"
    )
    OUT.mkdir(parents=True, exist_ok=True)
    name = "grid_quick.csv" if args.quick else "grid.csv"
    pd.DataFrame([row]).to_csv(OUT / name, index=False)
    print(f"written {OUT / name}")


def fused_main(args) -> None:
    """The compiled probe against the numpy path at equal steps (equal accuracy: the same scheme),
    4096 replicates on one core, fastest of three each (results/bench/fused.csv)."""
    if not fused.COMPILED:
        raise SystemExit("pipelines.bench --fused needs numba: pip install numba")
    dur = 20.0 if args.quick else 120.0
    rows = []
    for dt in (0.1, 0.25):
        cfg = cfg_of("paper", f"sim.duration={dur}", f"sim.dt={dt}", "mc.runs=4096", "mc.batch=4096")
        ref, _, thr = timed(cfg, 4096, repeat=3)
        fthr, _, diff = time_fused(cfg, ref)
        rows.append(
            dict(
                dt=dt,
                numpy_ship_s_per_s=round(thr),
                fused_ship_s_per_s=round(fthr),
                speedup=round(fthr / thr, 2),
                metrics_rel=diff,
            )
        )
        print(
            f"dt = {dt} s: numpy {thr:,.0f}, fused numba {fthr:,.0f} ship-s/s: {fthr / thr:.2f}x; "
            f"metrics within {diff:.1e}",
            flush=True,
        )
    OUT.mkdir(parents=True, exist_ok=True)
    name = "fused_quick.csv" if args.quick else "fused.csv"
    pd.DataFrame(rows).to_csv(OUT / name, index=False)
    print(f"written {OUT / name}")


SLURM_STARTUP_S = 3.1  # s per task beyond its simulation: Python, Hydra, the package, scheduling (docs/cluster.md)


def main(argv=None):
    p = ArgumentParser(description="shipmc benchmark")
    p.add_argument("--quick", action="store_true", help="short runs (for tests)")
    p.add_argument("--accuracy", action="store_true", help="the step accuracy study only (results/bench/accuracy.csv)")
    p.add_argument("--case", action="append", choices=list(STUDY), help="with --accuracy: only this case (repeatable)")
    p.add_argument(
        "--batches", action="store_true", help="throughput against mc.batch only (results/bench/batches.csv)"
    )
    p.add_argument("--grid", action="store_true", help="the grid sweep's projected wall time (results/bench/grid.csv)")
    p.add_argument(
        "--fused", action="store_true", help="the compiled probe against numpy at equal steps (results/bench/fused.csv)"
    )
    p.add_argument("--profile", action="store_true", help="the default job's time by stage (results/bench/profile.csv)")
    args = p.parse_args(argv)
    if args.profile:
        return stages.main(args.quick)
    if args.grid:
        return grid_main(args)
    if args.fused:
        return fused_main(args)
    if args.accuracy:
        return accuracy_main(args)
    if args.batches:
        return batches_main(args)
    dur = 20.0 if args.quick else 120.0
    cores = os.cpu_count() or 1
    rows = []

    def add(preset, what, batch, workers, thr, wall, **extra):
        rows.append(
            dict(
                preset=preset,
                what=what,
                batch=batch,
                workers=workers,
                ship_s_per_s=round(thr),
                wall_s=round(wall, 2),
                **extra,
            )
        )
        print(
            f"{preset:7s} {what:28s} batch={batch:5d} workers={workers} {thr:12,.0f} ship-s/s ({wall:.1f} s)",
            flush=True,
        )

    for preset in PRESETS:
        for n in (1, 16, 256, 4096):
            d = dur if n >= 16 else dur / 4
            cfg = cfg_of(preset, f"sim.duration={d}", f"mc.runs={n}", "mc.batch=4096")
            df, wall, thr = timed(cfg, n, repeat=3 if n == 4096 else 1)
            add(preset, "vectorised, one process", n, 1, thr, wall)
        if preset == "paper" and fused.COMPILED:
            fused_row(add, rows, df, cfg)
        n = 4096 * cores
        cfg = cfg_of(preset, f"sim.duration={dur}", f"mc.runs={n}", "mc.batch=4096")
        _, wall, thr = timed(cfg, n, workers=cores)
        add(preset, "whole machine", 4096, cores, thr, wall)
        if preset == "paper":  # the baseline integrates the continuous-time closed loop
            base, diff = solve_ivp_baseline(cfg_of(preset, f"sim.duration={dur}"), range(3))
            add(preset, "plain scalar loop, solve_ivp RK45", 1, 1, base, 3 * dur / base)
            one, both = (row_of(rows, preset, w)["ship_s_per_s"] for w in ("vectorised, one process", "whole machine"))
            rows[-1]["speedup_one_core"] = round(one / base, 1)
            rows[-1]["speedup_whole_machine"] = round(both / base, 1)
            rows[-1]["metrics_vs_shipmc_rel"] = diff
            print(f"        its metrics differ from shipmc's by at most {diff:.1e} (relative)", flush=True)
        acc = accuracy(cfg_of(preset, f"sim.duration={dur}", "mc.runs=32"), preset, 32)
        mem = peak_bytes_per_replicate(cfg_of(preset, "sim.duration=5"))
        rows.append(
            dict(
                preset=preset,
                what="accuracy vs dt/10, memory",
                batch=256,
                **{f"acc_{k}": v for k, v in acc.items()},
                bytes_per_replicate=round(mem),
            )
        )
        print(
            f"{preset:7s} accuracy vs dt/10: "
            + ", ".join(f"{k} {v:.2e}" for k, v in acc.items())
            + f"; peak memory {mem / 1024:.1f} kB per replicate",
            flush=True,
        )
    # what each part of the physical sea costs, batch 4096 on one core: the robust preset on the
    # calm calibrated sea, then the physical sea, then sensors, then the wave filter
    steps = (
        ("robust", ["waves.Hs=0"], "calm, sampled 10 Hz"),
        ("physical", ["sensors=ideal", "wave_filter=none"], "+ physical sea"),
        ("physical", ["wave_filter=none"], "+ marine sensors"),
        ("physical", [], "+ Kalman wave filter"),
        ("physical", ["ship.model=clarke"], "on Clarke's 3-DOF truth"),
        ("physical", ["ship=kvlcc2"], "KVLCC2 on the MMG truth"),
    )
    for preset, over, what in steps:
        cfg = cfg_of(preset, *over, f"sim.duration={dur}", "mc.runs=4096", "mc.batch=4096")
        _, wall, thr = timed(cfg, 4096, repeat=3)
        add(preset, what, 4096, 1, thr, wall)
    if not args.quick:  # issue #31's figure for the default preset, and the robust one beside it
        for preset in ("physical", "robust"):
            cfg = cfg_of(preset, "mc.runs=10000")  # the default mc.batch (4096): chunks of 2500, two rounds
            _, wall, thr = timed(cfg, 10000, workers=cores)
            add(preset, "10000 replicates x 600 s", cfg.mc.batch, cores, thr, wall)
    df = pd.DataFrame(rows)
    OUT.mkdir(parents=True, exist_ok=True)
    df.to_csv(OUT / ("bench_quick.csv" if args.quick else "bench.csv"), index=False)
    print(f"\nwritten {OUT / ('bench_quick.csv' if args.quick else 'bench.csv')}")
    return df


if __name__ == "__main__":
    main()
