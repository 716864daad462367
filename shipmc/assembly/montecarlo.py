"""Monte-Carlo: run a batch of replicates (built by ``shipmc.assembly.build``) and a whole job in chunks over
worker processes.

Each replicate's numbers depend only on (``mc.seed``, replicate): the same for any chunking,
batch size or number of workers (``shipmc.assembly.build``: common random numbers).  A worker stops its
batch on SIGTERM with its recording closed valid, and dies with its parent.
"""

from __future__ import annotations

import os
import signal
import time

import numpy as np
import pandas as pd
from omegaconf import DictConfig, OmegaConf

from shipmc.assembly.build import build_loop, metric_settings, settings, sways
from shipmc.base.errors import Interrupted, held_signals
from shipmc.simulation.integrator import simulate
from shipmc.simulation.metrics import Metrics, xte_split
from shipmc.simulation.monitor import Monitor
from shipmc.simulation.tracing import Tee
from shipmc.storage import manifest


def run_batch(
    cfg: DictConfig, indices, trace=None, progress=None, outputs=None, controller=None, timer=None, kept=None
) -> pd.DataFrame:
    """Simulate replicates ``indices`` together; one row of metrics per replicate, without the
    job's split of the cross-track error, which needs every batch (:func:`with_xte_split`: ``kept``,
    a list, receives the batch's kept errors for it, ``Metrics.kept_dy``).  ``trace`` (a
    ``Trace``) and ``outputs`` (a ``shipmc.reporting.outputs.JobOutputs``: the job's recording and kept
    comparison trace) are fed from the time loop; ``controller`` replaces the configured one
    (``build.build_loop``); ``timer`` sees every stage's calls (``integrator.instrument``)."""
    loop = build_loop(cfg, indices, controller)
    st = settings(cfg)
    ms = metric_settings(cfg)
    m = Metrics(loop.N, loop.ship, loop.track, ms, loop.observer is not None, sway=sways(loop))
    monitor = Monitor(loop.N, loop.track, ms.diverge_xte, ms.diverge_r)
    global _IN_BATCH
    _IN_BATCH = True
    batch = None
    try:
        with held_signals():  # a stop while the recording opens comes once it is open, to close it
            batch = outputs.open(cfg, loop, indices) if outputs is not None else None
        traces = [t for t in (trace, *(batch.traces if batch else ())) if t is not None]
        trace = Tee(*traces) if traces else None
        if trace is not None:
            trace.estimated = loop.observer is not None
        simulate(loop, st, m, monitor, trace=trace, progress=progress, timer=timer)
    except KeyboardInterrupt as e:
        # held: a second stop (the pool ending the other workers) must not cut the close short
        with held_signals():
            if batch:
                batch.interrupted(str(e) or "SIGINT")
            if _IN_WORKER:  # the parent is stopping the pool: nothing to send back
                if batch:
                    batch.before_exit()
                os._exit(128 + getattr(e, "signum", 2))
        raise
    finally:
        _IN_BATCH = False
    df = pd.DataFrame(m.result(monitor))
    df.insert(0, "replicate", np.asarray(indices))
    if kept is not None:
        kept.append(m.kept_dy())
    if batch:
        with held_signals():  # closed whole; a stop meanwhile comes after
            batch.finish(cfg, df)
    return df


def stack_in_time(parts) -> np.ndarray:
    """The chunks' (n_t, n_i) arrays side by side, (n_t, sum n_i): a chunk whose replicates all
    diverged or finished early stopped there and has fewer instants, NaN after them."""
    n_t = max(p.shape[0] for p in parts)
    return np.concatenate([np.pad(p, ((0, n_t - p.shape[0]), (0, 0)), constant_values=np.nan) for p in parts], axis=1)


def with_xte_split(frames, kept) -> pd.DataFrame:
    """The batches' metrics ``frames`` as one job, with the cross-track error's track-locked and
    random parts over all its replicates (``metrics.xte_split`` of the batches' ``kept`` errors,
    in the same order) after the steady window's columns: the same for any chunking."""
    df = pd.concat(frames, ignore_index=True)
    dy = stack_in_time(kept)
    locked, random = xte_split(dy, np.isfinite(dy), (df.status != "diverged").to_numpy())
    at = df.columns.get_loc("xte_max_steady_m") + 1
    df.insert(at, "xte_locked_m", locked)
    df.insert(at + 1, "xte_random_m", random)
    return df


def chunks(n: int, batch: int, workers: int):
    """Replicate indices in chunks of at most ``batch``, as many chunks as a multiple of the
    workers and of nearly equal size, so that no worker idles in the last round (10,000 on 2
    workers with batch 2048: six of 1667, not five of 2048 with one left over)."""
    w = max(workers, 1)
    count = min(n, w * -(-n // (w * batch)))
    size = -(-n // count)
    return [np.arange(i, min(i + size, n)) for i in range(0, n, size)]


def run(cfg: DictConfig, workers: int = 1, progress=None, outputs=None) -> pd.DataFrame:
    """All ``mc.runs`` replicates, in chunks of ``mc.batch``, over ``workers`` processes.

    Each replicate's numbers depend only on (seed, replicate), so the result is the same for any
    chunking or number of workers."""
    parts = chunks(cfg.mc.runs, cfg.mc.batch, workers)
    if workers <= 1 or len(parts) == 1:
        frames, kept = [], []
        for j, idx in enumerate(parts):

            def prog(frac, elapsed, j=j):
                if progress:
                    progress((j + frac) / len(parts), elapsed)

            frames.append(run_batch(cfg, idx, progress=prog, outputs=outputs, kept=kept))
        return with_xte_split(frames, kept)
    import multiprocessing as mp
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait

    plain = OmegaConf.create(to_container(cfg))  # resolved: workers need no Hydra context
    frames, kept = [None] * len(parts), [None] * len(parts)
    shares = mp.get_context("fork").Array("d", len(parts), lock=False)  # each chunk's fraction done
    pool = ProcessPoolExecutor(
        max_workers=min(workers, len(parts)),
        mp_context=mp.get_context("fork"),
        initializer=_worker_init,
        initargs=(shares, os.getpid()),
    )
    try:
        futures = {pool.submit(_run_chunk, plain, idx, outputs, j): j for j, idx in enumerate(parts)}
        pending, t0 = set(futures), time.perf_counter()
        while pending:
            done, pending = wait(pending, timeout=1.0, return_when=FIRST_COMPLETED)
            for f in done:
                frames[futures[f]], kept[futures[f]] = f.result()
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
    return with_xte_split(frames, kept)


_IN_BATCH = False  #: inside run_batch (a worker's SIGTERM handler then closes the recording first)
_IN_WORKER = False  #: this process is a worker of run()
_SHARES = None  #: in a worker: the fraction done of each chunk, shared with the parent


def in_worker() -> bool:
    """Whether this process is a worker of :func:`run`."""
    return _IN_WORKER


def _run_chunk(cfg, idx, outputs, j):
    def report(frac, _elapsed):
        _SHARES[j] = frac

    kept = []
    df = run_batch(cfg, idx, None, report, outputs, kept=kept)
    _SHARES[j] = 1.0
    return df, kept[0]


def _worker_stop(signum, _frame):
    if _IN_BATCH:
        raise Interrupted(signum)
    os._exit(128 + signum)


def _worker_init(shares=None, parent=None):
    """A worker leaves SIGINT to its parent, which stops it with SIGTERM; SIGTERM ends a batch as an
    interruption (its recording closed valid) and an idle worker at once; the worker gets SIGTERM
    when its parent (pid ``parent``) dies (Linux), also when it died before the worker was ready;
    the worker lets go of its parent's folder locks, so that a worker that outlives its parent
    never blocks the next run."""
    global _IN_WORKER, _SHARES
    _IN_WORKER, _SHARES = True, shares
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, _worker_stop)
    manifest.release_inherited()
    die_with_parent(parent=parent)


def die_with_parent(signum: int = 15, parent: int | None = None) -> None:
    """SIGTERM (by default) to this process when its parent dies (Linux; elsewhere nothing).  The
    kernel signals only a death after this call: a parent (pid ``parent``, the current parent if
    None) already gone, this process now a child of init or a subreaper, ends it at once."""
    parent = os.getppid() if parent is None else parent
    try:
        import ctypes

        ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signum)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        return
    if os.getppid() != parent:
        os._exit(128 + signum)


def to_container(cfg) -> dict:
    return OmegaConf.to_container(cfg, resolve=True)
