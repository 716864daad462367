"""Benchmark: python -m pipelines.bench [--quick] writes results/bench/bench.csv and prints it.

Throughput in simulated ship-seconds per wall-clock second, for three presets: ``paper``
(``scenario=paper``: ESO-BFTSM, paper gains, continuous-time control, w0 = 100 rad/s, ETD-RK4 at
dt = 0.1 s), ``robust`` (the robust preset as a 10 Hz sampled autopilot on the paper's calibrated
sea) and ``physical`` (``scenario=physical``, the default: the physical sea, marine sensors, the
Kalman wave filter and the robust ESO-BFTSM at 10 Hz).  Rows:

- batch sizes 1, 16, 256, 4096 in one process (4096: the fastest of three runs), and the whole
  machine (all cores, mc.workers);
- the baseline a user would otherwise write: the same closed loop, one replicate at a time,
  through scipy.integrate.solve_ivp (RK45, rtol 1e-6) on a few replicates;
- accuracy: relative difference of cross-track RMS, rudder travel and max rudder against a run
  with a 10x smaller step;
- memory: peak traced allocation per replicate (numpy reports its buffers to tracemalloc);
- the cost of each part of the physical sea (sea, sensors, wave filter) and of the 3-DOF truth
  plants (Clarke, MMG), batch 4096, one core;
- the 10,000-replicate study of the robust preset over the full duration in one job.
"""

from __future__ import annotations

import argparse
import os
import time
import tracemalloc
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.integrate import solve_ivp

from pipelines import common
from shipmc import montecarlo
from shipmc.loop import ClosedLoop

PRESETS = {
    "paper": ["scenario=paper"],
    "robust": ["scenario=paper", "experiment=robust_10hz"],
    "physical": ["scenario=physical"],
}
HEADLINE = ("xte_rms_m", "rudder_travel_deg", "rudder_max_deg")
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


def solve_ivp_baseline(cfg, indices):
    """One replicate at a time through solve_ivp (RK45, rtol 1e-6) on the same closed loop:
    the plain z-form ESO, the forcing summed at each requested time."""
    wall, sim = 0.0, 0.0
    for i in indices:
        loop = montecarlo.build_loop(cfg, [i])
        cl = ClosedLoop(loop)
        X0 = cl.initial_state()
        f, T = loop.forcing, cfg.sim.duration
        ramp = cfg.waves.ramp
        out = np.empty((cl.nx, 1))

        def rhs(t, x):
            g = 0.5 * (1 - np.cos(np.pi * t / ramp)) if t < ramp else 1.0
            w = g * (f.mean + np.sum(f.c * np.cos(f.real.omega_e * t + f.real.phi), axis=1))
            cl.rhs(x.reshape(-1, 1), w, out)
            return out[:, 0].copy()

        t = time.perf_counter()
        solve_ivp(rhs, (0.0, T), X0[:, 0], method="RK45", rtol=1e-6, atol=1e-9)
        wall += time.perf_counter() - t
        sim += T
    return sim / wall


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
    return {m: float(np.max(np.abs(run[m] - ref[m]) / np.abs(ref[m]))) for m in HEADLINE}


def main(argv=None):
    p = argparse.ArgumentParser(description="shipmc benchmark")
    p.add_argument("--quick", action="store_true", help="short runs (for tests)")
    args = p.parse_args(argv)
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
            _, wall, thr = timed(cfg, n, repeat=3 if n == 4096 else 1)
            add(preset, "vectorised, one process", n, 1, thr, wall)
        n = 4096 * cores
        cfg = cfg_of(preset, f"sim.duration={dur}", f"mc.runs={n}", "mc.batch=4096")
        _, wall, thr = timed(cfg, n, workers=cores)
        add(preset, "whole machine", 4096, cores, thr, wall)
        if preset == "paper":  # the baseline integrates the continuous-time closed loop
            base = solve_ivp_baseline(cfg_of(preset, f"sim.duration={dur / 4}"), range(2))
            add(preset, "solve_ivp RK45, one at a time", 1, 1, base, dur / 2 / base)
            rows[-1]["speedup_whole_machine"] = round(rows[-2]["ship_s_per_s"] / base, 1)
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
    if not args.quick:
        cfg = cfg_of("robust", "mc.runs=10000", "mc.batch=2048")
        _, wall, thr = timed(cfg, 10000, workers=cores)
        add("robust", "10000 replicates x 600 s", 2048, cores, thr, wall)
    df = pd.DataFrame(rows)
    OUT.mkdir(parents=True, exist_ok=True)
    df.to_csv(OUT / ("bench_quick.csv" if args.quick else "bench.csv"), index=False)
    print(f"\nwritten {OUT / ('bench_quick.csv' if args.quick else 'bench.csv')}")
    return df


if __name__ == "__main__":
    main()
