"""Profile of a job by stage: python -m pipelines.bench --profile [--quick] writes
results/bench/profile.csv (profile_quick.csv with --quick) and prints it.

One batch of the default job (the physical sea: sea, marine sensors, Kalman wave filter, position
filter, tanh guidance, the tuned ESO-BFTSM at 10 Hz, the Norrbin truth; 4096 replicates of 120 s
on one core) and of the robust preset (the paper's calibrated sea, 10 Hz), with a timer around
each stage's calls: the time of a call less that of the timed calls inside it (self time), so no
second is counted twice.  Stages:

=================  ===============================================================================
sea                ``PhysicalSea.update``: wave-frequency motion, drift, wave elevation at the ship
sensors            ``Sensors.measure``: compass, rate gyro, GNSS noise and holds
wave filter        the wave filter's ``update`` and ``predict``
navigation         ``PositionFilter.update``: the position filter's fix and velocity
projection         the track's ``project``: the nearest point, the frame, dy (autopilot and truth)
guidance           the guidance law's call: psi_d, its rate, its states
observer           the discrete ESO's correct and predict
controller         the controller's call: delta_E, its states
plant              the truth's ``rates`` (RK4 stages) and ``yaw_accel`` (at samples)
kinematics         the autopilot's and the truth's signals: ground velocity, dy, its rates
forcing            the calibrated sea's and the wind's yaw disturbance (``Forcing``)
metrics, monitor   ``Metrics.update`` and ``Monitor.update`` at every sample
the rest           the integrator's own arithmetic (RK4 sums, the hold, deadbands), freezing, Python
=================  ===============================================================================

The timers cost a few microseconds a call against milliseconds a step at batch 4096; the shares
are what the next optimisation would have to beat.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import pandas as pd

from pipelines import common
from shipmc.assembly import montecarlo

OUT = Path("results/bench")


class Profiler:
    """Self times [s] and call counts per stage."""

    def __init__(self):
        self.seconds, self.calls, self._stack = {}, {}, []

    def wrap(self, stage, fn):
        def timed(*a, **k):
            self._stack.append(0.0)  # time spent in timed calls inside this one
            t0 = time.perf_counter()
            try:
                return fn(*a, **k)
            finally:
                elapsed = time.perf_counter() - t0
                inner = self._stack.pop()
                self.seconds[stage] = self.seconds.get(stage, 0.0) + elapsed - inner
                self.calls[stage] = self.calls.get(stage, 0) + 1
                if self._stack:
                    self._stack[-1] += elapsed

        return timed


def profile(cfg, indices) -> tuple[pd.DataFrame, float, pd.DataFrame]:
    """(stage table, wall [s], the batch's metrics) of one batch of ``cfg`` on ``indices``, timed
    through the integrator's hook (``montecarlo.run_batch(timer=)``, ``integrator.instrument``)."""
    prof = Profiler()
    t0 = time.perf_counter()
    result = montecarlo.run_batch(cfg, indices, timer=prof.wrap)
    wall = time.perf_counter() - t0
    rest = wall - sum(prof.seconds.values())
    rows = [(s, v, prof.calls[s]) for s, v in prof.seconds.items()] + [("the rest", rest, 0)]
    steps = round(cfg.sim.duration / cfg.sim.dt)
    df = pd.DataFrame(rows, columns=["stage", "seconds", "calls"])
    df["share_pct"] = 100 * df.seconds / wall
    df["ns_per_replicate_step"] = 1e9 * df.seconds / (len(indices) * steps)
    return df.sort_values("seconds", ascending=False, ignore_index=True), wall, result


def main(quick: bool = False) -> pd.DataFrame:
    n, dur = (256, 20.0) if quick else (4096, 120.0)
    frames = []
    for preset, over in (("physical", []), ("robust", ["scenario=paper", "experiment=robust_10hz"])):
        cfg = common.cfg_of(*over, f"sim.duration={dur}", f"mc.runs={n}", "mc.batch=4096", "record=none")
        profile(cfg, np.arange(min(n, 16)))  # warm-up: imports, caches, the first allocations
        df, wall, _ = profile(cfg, np.arange(n))
        print(f"\n{preset}: {n} replicates x {dur:g} s on one core in {wall:.1f} s ({n * dur / wall:,.0f} ship-s/s)")
        print(df.to_string(index=False, float_format=lambda v: f"{v:.3g}"))
        frames.append(df.assign(preset=preset, replicates=n, duration_s=dur, wall_s=wall))
    out = pd.concat(frames, ignore_index=True)
    OUT.mkdir(parents=True, exist_ok=True)
    path = OUT / ("profile_quick.csv" if quick else "profile.csv")
    out.to_csv(path, index=False, float_format="%.6g")
    print(f"\nwritten {path}")
    return out
