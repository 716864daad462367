"""Monte-Carlo: run a batch of replicates (built by ``shipmc.build``) and a whole job in chunks over
worker processes.

Each replicate's numbers depend only on (``mc.seed``, replicate): the same for any chunking,
batch size or number of workers (``shipmc.build``: common random numbers).  A worker stops its
batch on SIGTERM with its recording closed valid, and dies with its parent.
"""

from __future__ import annotations

import os
import time
from pathlib import Path

import numpy as np
import pandas as pd
from omegaconf import DictConfig, OmegaConf

from . import recording
from .build import build_loop, metric_settings, settings, sways
from .errors import Interrupted
from .files import write_atomic
from .integrator import simulate
from .metrics import Metrics
from .monitor import Monitor
from .trace import Tee, Trace


def run_batch(cfg: DictConfig, indices, trace=None, progress=None, out=None, controller=None) -> pd.DataFrame:
    """Simulate replicates ``indices`` together; one row of metrics per replicate.  With a job
    folder ``out`` the replicates of ``record.replicates`` are streamed to Rerun; ``controller``
    replaces the configured one (``build.build_loop``)."""
    loop = build_loop(cfg, indices, controller)
    st = settings(cfg)
    ms = metric_settings(cfg)
    m = Metrics(loop.N, loop.ship, loop.track, ms, loop.observer is not None, sway=sways(loop))
    monitor = Monitor(loop.N, loop.track, ms.diverge_xte, ms.diverge_r)
    rec = recording.for_batch(cfg, loop, indices, out) if trace is None else None
    kept = comparison_trace(cfg, indices, out) if trace is None else None
    traces = [t for t in (trace, rec.trace if rec else None, kept) if t is not None]
    trace = Tee(*traces) if traces else None
    if trace is not None:
        trace.estimated = loop.observer is not None
    global _IN_BATCH
    _IN_BATCH = True
    try:
        simulate(loop, st, m, monitor, trace=trace, progress=progress)
    except KeyboardInterrupt as e:
        if rec:
            rec.interrupted(str(e) or "SIGINT")
        if _IN_WORKER:  # the parent is stopping the pool: nothing to send back
            os._exit(128 + getattr(e, "signum", 2))
        raise
    finally:
        _IN_BATCH = False
    df = pd.DataFrame(m.result(monitor))
    df.insert(0, "replicate", np.asarray(indices))
    if rec:
        rec.finish([df.iloc[p].to_dict() for p in rec.trace.idx])
    if kept:
        save_comparison_trace(kept, out, cfg.record.replicates[0])
    return df


def comparison_trace(cfg, indices, out):
    """With ``record.compare`` in a job folder, a kept trace of the job's first recorded replicate,
    if this batch holds it: the sweep's comparison recording is made from these (no rerun)."""
    rc = cfg.get("record")
    if rc is None or not rc.get("compare") or out is None or not rc.replicates:
        return None
    indices = list(np.asarray(indices))
    rep = rc.replicates[0]
    return Trace([indices.index(rep)], every=rc.every) if rep in indices else None


def save_comparison_trace(trace, out, replicate: int) -> None:
    """The kept trace as ``compare_NNN.npz`` in the job folder, atomically."""
    write_atomic(Path(out) / f"compare_{replicate:03d}.npz", lambda tmp: np.savez(tmp, **trace.arrays()))


def chunks(n: int, batch: int, workers: int):
    """Replicate indices in chunks of at most ``batch``, as many chunks as a multiple of the
    workers and of nearly equal size, so that no worker idles in the last round (10,000 on 2
    workers with batch 2048: six of 1667, not five of 2048 with one left over)."""
    w = max(workers, 1)
    count = min(n, w * -(-n // (w * batch)))
    size = -(-n // count)
    return [np.arange(i, min(i + size, n)) for i in range(0, n, size)]


def run(cfg: DictConfig, workers: int = 1, progress=None, out=None) -> pd.DataFrame:
    """All ``mc.runs`` replicates, in chunks of ``mc.batch``, over ``workers`` processes.

    Each replicate's numbers depend only on (seed, replicate), so the result is the same for any
    chunking or number of workers."""
    parts = chunks(cfg.mc.runs, cfg.mc.batch, workers)
    if workers <= 1 or len(parts) == 1:
        frames = []
        for j, idx in enumerate(parts):

            def prog(frac, elapsed, j=j):
                if progress:
                    progress((j + frac) / len(parts), elapsed)

            frames.append(run_batch(cfg, idx, progress=prog, out=out))
        return pd.concat(frames, ignore_index=True)
    import multiprocessing as mp
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait

    plain = OmegaConf.create(to_container(cfg))  # resolved: workers need no Hydra context
    frames = [None] * len(parts)
    shares = mp.get_context("fork").Array("d", len(parts), lock=False)  # each chunk's fraction done
    pool = ProcessPoolExecutor(
        max_workers=min(workers, len(parts)),
        mp_context=mp.get_context("fork"),
        initializer=_worker_init,
        initargs=(shares,),
    )
    try:
        futures = {pool.submit(_run_chunk, plain, idx, out, j): j for j, idx in enumerate(parts)}
        pending, t0 = set(futures), time.perf_counter()
        while pending:
            done, pending = wait(pending, timeout=1.0, return_when=FIRST_COMPLETED)
            for f in done:
                frames[futures[f]] = f.result()
            if progress:  # the workers' progress, as it happens, not only when a chunk ends
                progress(sum(shares) / len(parts), time.perf_counter() - t0)
    except BaseException:
        # fail fast: the first error or an interruption stops every worker now, not after its chunk
        procs = list(pool._processes.values())
        for proc in procs:
            proc.terminate()  # a worker closes its recording and stops (_worker_stop)
        pool.shutdown(wait=False, cancel_futures=True)
        for proc in procs:
            proc.join(10)  # closing a recording takes well under a second, longer on a loaded machine
            if proc.is_alive():  # stuck: the exit must not wait for it
                proc.kill()
        raise
    pool.shutdown()
    return pd.concat(frames, ignore_index=True)


_IN_BATCH = False  #: inside run_batch (a worker's SIGTERM handler then closes the recording first)
_IN_WORKER = False  #: this process is a worker of run()
_SHARES = None  #: in a worker: the fraction done of each chunk, shared with the parent


def _run_chunk(cfg, idx, out, j):
    def report(frac, _elapsed):
        _SHARES[j] = frac

    df = run_batch(cfg, idx, None, report, out)
    _SHARES[j] = 1.0
    return df


def _worker_stop(signum, _frame):
    if _IN_BATCH:
        raise Interrupted(signum)
    os._exit(128 + signum)


def _worker_init(shares=None):
    """A worker leaves SIGINT to its parent, which stops it with SIGTERM; SIGTERM ends a batch as an
    interruption (its recording closed valid) and an idle worker at once; the worker gets SIGTERM
    when its parent dies (Linux)."""
    import signal

    global _IN_WORKER, _SHARES
    _IN_WORKER, _SHARES = True, shares
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, _worker_stop)
    die_with_parent()


def die_with_parent(signum: int = 15) -> None:
    """SIGTERM (by default) to this process when its parent dies (Linux; elsewhere nothing)."""
    try:
        import ctypes

        ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signum)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass


def to_container(cfg) -> dict:
    return OmegaConf.to_container(cfg, resolve=True)
