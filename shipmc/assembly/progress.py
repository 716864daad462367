"""Progress of a job, a sweep and a pipeline, with the time left.

On a terminal a job shows a tqdm bar (fraction simulated, elapsed, ETA); elsewhere (a log file, a
Slurm log, parallel sweep jobs sharing one terminal through joblib) one line per 10 % with the
elapsed time and the ETA, so a log holds ten lines, not a stream of carriage returns.  A sweep's
parent logs each finished job with the count and the sweep's ETA (:class:`SweepWatcher`).  The ETA
is linear in the fraction done: elapsed (1 - f) / f.
"""

from __future__ import annotations

import logging
import math
import os
import sys
import threading
import time
from pathlib import Path

from shipmc.storage import files

log = logging.getLogger("shipmc")


def eta(frac: float, elapsed: float) -> str:
    """The time left as ``12 s``, ``3.5 min`` or ``1.2 h`` (``?`` before any progress)."""
    if frac <= 0:
        return "?"
    left = elapsed * (1 - frac) / frac
    return f"{left:.0f} s" if left < 120 else f"{left / 60:.1f} min" if left < 7200 else f"{left / 3600:.1f} h"


class JobProgress:
    """``progress(frac, elapsed)`` callback of a job: a bar on a terminal (unless ``bar=False``:
    parallel sweep jobs share one terminal), else 10 % log lines."""

    def __init__(self, label: str = "", stream=None, bar: bool = True):
        stream = stream or sys.stderr
        self.label, self.t0, self.last = label, time.perf_counter(), -1
        self.bar = None
        if bar and stream.isatty():
            from tqdm import tqdm

            self.bar = tqdm(
                total=100,
                desc=label.rstrip(": ") or "simulating",
                file=stream,
                bar_format="{desc} {percentage:3.0f}%|{bar}| {elapsed} elapsed, ETA {remaining}",
                leave=False,
            )

    def __call__(self, frac: float, _elapsed: float = 0.0) -> None:
        elapsed = time.perf_counter() - self.t0
        if self.bar is not None:
            self.bar.update(100 * frac - self.bar.n)
            return
        pct = int(frac * 10) * 10
        if pct > self.last:
            self.last = pct
            log.info("%s%3d%% simulated (%.1f s, ETA %s)", self.label, pct, elapsed, eta(frac, elapsed))

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def n_jobs(params: dict, task_overrides) -> int:
    """The number of jobs of a Hydra multirun: the product of the number of values of each swept
    key, from the sweeper's ``params`` (a preset) and the command line, which narrows them."""
    from hydra.core.override_parser.overrides_parser import OverridesParser

    lines = {k: f"{k}={v}" for k, v in (params or {}).items()}
    for line in task_overrides:
        lines[line.split("=", 1)[0].lstrip("+~")] = line
    counts = [
        len(list(o.sweep_string_iterator())) if o.is_sweep_override() else 1
        for o in OverridesParser.create().parse_overrides(list(lines.values()))
    ]
    return math.prod(counts)


class SweepWatcher(threading.Thread):
    """Logs ``sweep: k/N jobs finished (elapsed, ETA)`` as the jobs' manifests (written when a job finishes) appear in
    the sweep folder (polled every ``every`` seconds) until :meth:`stop`."""

    def __init__(self, sweep_dir, total: int, every: float = 2.0):
        super().__init__(daemon=True)
        self.dir, self.total, self.every = Path(sweep_dir), total, every
        self.done = threading.Event()
        self.t0 = time.perf_counter()
        self.seen = len(files.finished_jobs(self.dir))  # a resumed sweep's finished jobs

    def run(self) -> None:
        start = self.seen
        while not self.done.wait(self.every):
            k = len(files.finished_jobs(self.dir))
            if k > self.seen:
                self.seen = k
                elapsed = time.perf_counter() - self.t0
                frac = (k - start) / max(1, self.total - start)
                log.info("sweep: %d/%d jobs finished (%.0f s, ETA %s)", k, self.total, elapsed, eta(frac, elapsed))

    def stop(self) -> None:
        self.done.set()
        self.join(self.every + 1)


#: the swept keys, for the jobs' progress labels (set by the sweep's parent, inherited by its workers)
SWEPT_ENV = "SHIPMC_SWEPT"


def job_label(num: int, task_overrides) -> str:
    """``job 3 (waves.Hs=4, controller=pid): `` with the job's values of the swept keys."""
    swept = [k for k in os.environ.get(SWEPT_ENV, "").split(",") if k]
    values = [o.lstrip("+~") for o in task_overrides if o.split("=", 1)[0].lstrip("+~") in swept]
    return f"job {num}" + (f" ({', '.join(values)})" if values else "") + ": "
