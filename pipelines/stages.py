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
from contextlib import ExitStack
from pathlib import Path
from unittest import mock

import numpy as np
import pandas as pd

from pipelines import common
from shipmc.assembly import build, montecarlo
from shipmc.control import observer
from shipmc.environment import forcing
from shipmc.plants import vessel
from shipmc.simulation import loop, metrics, monitor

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


class _Timed:
    """A plug-in (guidance, controller) whose calls are timed; everything else passes through."""

    def __init__(self, obj, timed_call):
        self._obj, self._call = obj, timed_call

    def __call__(self, *a, **k):
        return self._call(*a, **k)

    def __getattr__(self, name):
        return getattr(self._obj, name)


def profile(cfg, indices) -> tuple[pd.DataFrame, float, pd.DataFrame]:
    """(stage table, wall [s], the batch's metrics) of one batch of ``cfg`` on ``indices``."""
    prof = Profiler()

    def instrumented(cfg_, idx, controller=None):
        lp = build.build_loop(cfg_, idx, controller)
        for stage, obj, names in (
            ("sea", lp.sea, ("update",)),
            ("sensors", lp.sensors, ("measure",)),
            ("wave filter", lp.wave_filter, ("update", "predict")),
            ("navigation", lp.navigation, ("update",)),
            ("projection", lp.track, ("project",)),
        ):
            for name in names if obj is not None else ():
                setattr(obj, name, prof.wrap(stage, getattr(obj, name)))
        lp.guidance = _Timed(lp.guidance, prof.wrap("guidance", lp.guidance.__call__))
        lp.controller = _Timed(lp.controller, prof.wrap("controller", lp.controller.__call__))
        return lp

    patches = [
        mock.patch.object(montecarlo, "build_loop", instrumented),
        mock.patch.object(vessel.Truth, "rates", prof.wrap("plant", vessel.Truth.rates)),
        mock.patch.object(vessel.Truth, "yaw_accel", prof.wrap("plant", vessel.Truth.yaw_accel)),
        mock.patch.object(loop.ClosedLoop, "geometry", prof.wrap("kinematics", loop.ClosedLoop.geometry)),
        mock.patch.object(forcing.Forcing, "value", prof.wrap("forcing", forcing.Forcing.value)),
        mock.patch.object(forcing.Forcing, "half_step", prof.wrap("forcing", forcing.Forcing.half_step)),
        mock.patch.object(metrics.Metrics, "update", prof.wrap("metrics", metrics.Metrics.update)),
        mock.patch.object(monitor.Monitor, "update", prof.wrap("monitor", monitor.Monitor.update)),
        mock.patch.object(observer.LESO, "correct", staticmethod(prof.wrap("observer", observer.LESO.correct))),
        mock.patch.object(observer.LESO, "predict", staticmethod(prof.wrap("observer", observer.LESO.predict))),
    ]
    with ExitStack() as stack:
        for p in patches:
            stack.enter_context(p)
        t0 = time.perf_counter()
        result = montecarlo.run_batch(cfg, indices)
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
