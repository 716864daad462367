"""The Hydra job: one configuration as a Monte-Carlo batch (``main``, which the command line of
``shipmc.running.cli`` starts; a multirun runs it once per job).

Writes into its run folder (``results/runs/<date>/<time>/`` by default): ``metrics.csv`` (one row
per replicate), ``summary.csv`` (per metric statistics) and ``config.yaml`` (the resolved config).
Input errors (:class:`~shipmc.base.errors.ConfigError`) are one line on stderr and exit code 2; any
other exception is a bug and shows its traceback.
"""

from __future__ import annotations

import errno
import logging
import multiprocessing
import os
import shutil
import signal
import socket
import sys
import threading
import time
import traceback
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path
from urllib.parse import urlparse

import hydra
import pandas as pd
from hydra.core.hydra_config import HydraConfig
from hydra.errors import InstantiationException
from omegaconf import DictConfig

from shipmc.assembly import build, config, montecarlo
from shipmc.assembly.progress import JobProgress, job_label
from shipmc.assembly.validation import advisories, validate
from shipmc.base import labels
from shipmc.base.errors import ConfigError, raise_interrupted
from shipmc.reporting import aggregation, quicklook
from shipmc.reporting.outputs import JobOutputs
from shipmc.simulation.metrics import SPLIT_EVERY_S
from shipmc.storage import files, manifest

log = logging.getLogger("shipmc")
config.register()
#: the write errors that are the disk's, not a bug: full, read-only, no permission (EACCES, EPERM), over quota
WRITE_ERRORS = {errno.ENOSPC, errno.EROFS, errno.EACCES, errno.EPERM, errno.EDQUOT}


def workers(cfg: DictConfig) -> int:
    """mc.workers, with 0 meaning all cores for a single run and 1 inside a multirun (whose
    launcher already runs one job per core)."""
    if cfg.mc.workers:
        return cfg.mc.workers
    return 1 if in_multirun() else (os.cpu_count() or 1)


def in_multirun() -> bool:
    """Whether this process runs a job of a Hydra multirun (a sweep); the mode is Hydra's RunMode,
    or its name where a launcher passed the config on as plain data."""
    return HydraConfig.initialized() and str(HydraConfig.get().mode).endswith("MULTIRUN")


_ADVISED: set[str] = set()


def preflight(cfg: DictConfig) -> None:
    """Everything that can refuse an input before anything runs or is written, without building a
    loop: the ranges and the plug-ins (``validate``), the track alone (a bad route file) for the
    initial course, the viewer.  What only a batch can show, the states its plug-ins return at
    t = 0, each batch's construction checks before its recording opens (``build.build_loop``)."""
    validate(cfg)
    psi0 = build.initial_heading(cfg)
    check_viewer(cfg)
    for advice in advisories(cfg, psi0):
        if advice not in _ADVISED:  # once per process: a pipeline's many jobs say it once
            _ADVISED.add(advice)
            log.warning(advice)


def check_viewer(cfg: DictConfig) -> None:
    """record=spawn needs a display and record=connect a listening viewer: refused before anything
    runs, so that a missing viewer never costs a simulation."""
    rc = cfg.get("record")
    if rc is None or not rc.replicates:
        return
    if (
        rc.sink == "spawn"
        and sys.platform.startswith("linux")
        and not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))
    ):
        raise ConfigError(
            "record.sink=spawn: no display to open a Rerun viewer on (DISPLAY is unset); "
            "allowed here: record=save (open the .rrd later with rerun FILE) or record=connect"
        )
    if rc.sink == "connect":
        u = urlparse(rc.url)
        try:
            socket.create_connection((u.hostname or "127.0.0.1", u.port or 9876), timeout=2).close()
        except OSError as e:
            raise ConfigError(
                f"record.url={rc.url!r}: no Rerun viewer listening there ({e.strerror or e}); "
                "start one with `rerun`, or use record=save"
            ) from None


def run_job(
    cfg: DictConfig, out: Path, label: str = "", overrides=(), controller: str = "", choices=None
) -> pd.DataFrame:
    """Validate, simulate, write metrics.csv, config.yaml, manifest.json and summary.csv into
    ``out``, holding the folder's lock (a second writer is refused).

    With ``resume=true`` a folder whose manifest says it holds this job's results (same config,
    metrics.csv intact) is kept as it is and the job is skipped: re-running a killed sweep into its
    folder runs only the jobs that had not finished, and a damaged one (results without an intact
    manifest) is rerun. ``label`` prefixes the progress lines (a sweep's job number); ``overrides``
    (the job's command-line overrides) and ``choices`` (its config groups' options, Hydra's
    runtime choices) go into the manifest, which the sweep's aggregate reads;
    ``controller`` names the controller in the summary line as its config option does (its class
    name if not given: two options may share a class, e.g. eso_bftsm and eso_bftsm_robust)."""
    preflight(cfg)
    text = manifest.config_text(cfg)
    with manifest.lock(out):
        if cfg.get("resume"):
            df = _resumed(cfg, out, text)
            if df is not None:
                return df
        else:  # finished results of another config (a repeated timestamped folder) are never replaced
            manifest.refuse_other_config(out, text, resume=False)
        check_space(cfg, out)
        check_memory(cfg, workers(cfg))
        t0 = time.perf_counter()
        progress = JobProgress(label, bar=not label)  # a sweep's jobs (labelled) share the terminal
        try:
            df = montecarlo.run(cfg, workers=workers(cfg), progress=progress, outputs=JobOutputs(out))
        finally:
            progress.close()
        files.write_text(out / files.CONFIG, text)
        # the replicates first, then the manifest that says they are complete: a kill during the
        # summary costs only the summary (resume writes it)
        files.write_csv(df, out / files.METRICS)
        manifest.write(out, text, overrides, len(df), choices)
        summary = aggregation.summarise(df)
        files.write_csv(summary, out / files.SUMMARY)
        elapsed = time.perf_counter() - t0  # the simulation and its results, not the figure
        name = controller or cfg.controller._target_.rsplit(".", 1)[-1]
        title = f"{labels.label(name, cfg.controller._target_)} on {labels.ship(cfg.ship.name)}"
        look = _quick_look(cfg, out, df, title)
    show = summary[summary.metric.isin(aggregation.HEADLINE)].set_index("metric")
    n_ok, n_div = int(show.n_ok.iloc[0]), int(show.n_diverged.iloc[0])
    print(
        f"\n{title}, Hs = {cfg.waves.Hs} m: "
        f"{len(df)} replicates, {n_ok} ok, {n_div} diverged, {cfg.sim.duration:g} s simulated "
        f"in {elapsed:.1f} s"
    )
    never = show.index[show.n == 0]  # a threshold no replicate reached: a line, not a row of NaN
    print(show.drop(never)[["mean", "std", "p5", "p50", "p95", "n"]].to_string(float_format=lambda v: f"{v:.4g}"))
    if len(never):
        print(f"never reached in any of the {n_ok} replicates that did not diverge: {', '.join(never)}")
    if 2 * n_div > len(df):
        reasons = df.loc[df.status == "diverged", "diverged_reason"].value_counts()
        print(
            f"WARNING: {n_div} of {len(df)} replicates diverged ({', '.join(f'{k} {v}' for k, v in reasons.items())}): "
            f"the means above are over the {n_ok} that did not"
        )
    rrds = files.recordings(out)
    if rrds:
        print(f"recordings: rerun {rrds[0]}" + (f" (and {len(rrds) - 1} more)" if len(rrds) > 1 else ""))
    if look:
        print(f"quick look: {look}")
    print(f"results: {out}")
    return df


def _quick_look(cfg: DictConfig, out: Path, df: pd.DataFrame, title: str) -> Path | None:
    """The job's quick-look figure (``shipmc.reporting.quicklook``), after its results are written: a figure
    that cannot be drawn costs one warning line, never the results."""
    try:
        return quicklook.draw(cfg, out, df, f"{title}, Hs = {cfg.waves.Hs:g} m")
    except Exception as e:  # noqa: BLE001 (the metrics are already safe on disk)
        log.warning("quick look: not drawn (%s: %s); the results are complete", type(e).__name__, e)
        return None


def _resumed(cfg: DictConfig, out: Path, text: str) -> pd.DataFrame | None:
    """The kept results of a finished job with this config, or None when the job must run."""
    st = manifest.state(out)
    if st == "damaged":
        log.warning("resume: %s has results without an intact manifest (killed, truncated or edited): rerun", out)
        return None
    if st == "missing":
        return None
    manifest.refuse_other_config(out, text)
    log.info("resume: %s is complete, skipped", out)
    df = files.read_metrics(out)
    if not (out / files.SUMMARY).exists():  # killed between the manifest and the summary
        files.write_csv(aggregation.summarise(df), out / files.SUMMARY)
    return df


#: bytes written per replicate (a metrics.csv row) and per recorded sample instant (an .rrd), measured
#: on the default job with margin: 280 B and 560 B; the quick look's parts (4.6 MB on the default job,
#: ``quicklook.DRAWN``) while it is drawn
BYTES_PER_REPLICATE, BYTES_PER_SAMPLE, BYTES_FIXED, BYTES_QUICKLOOK = 400, 800, 200_000, 6_000_000


def output_bytes(cfg: DictConfig) -> int:
    """An upper estimate of what a job writes: metrics and summaries, and its recordings."""
    rc = cfg.get("record")
    n_rec = len(rc.replicates) if rc is not None and rc.sink == "save" else 0
    n_rec += 1 if rc is not None and rc.get("compare") else 0
    samples = cfg.sim.duration / cfg.sim.dt / max(1, rc.every if rc is not None else 1)
    look = BYTES_QUICKLOOK if rc is not None and rc.get("quicklook") else 0
    return int(BYTES_FIXED + look + cfg.mc.runs * BYTES_PER_REPLICATE + n_rec * samples * BYTES_PER_SAMPLE)


def check_space(cfg: DictConfig, out: Path) -> None:
    """Refuse a job whose outputs would not fit in its folder's free space, before simulating."""
    need, free = output_bytes(cfg), shutil.disk_usage(out).free
    if free < need:
        raise ConfigError(
            f"{out}: {free / 1e6:.1f} MB free, the job writes about {need / 1e6:.1f} MB "
            "(metrics and recordings); allowed: a folder with room (hydra.run.dir=...), or record=none "
            "or record.every=N to record less"
        )


#: a worker's memory: the interpreter and libraries, plus per replicate of its batch a fixed part
#: and a part per wave component: the measured peak RSS of the default job is about 195 MB + 18 kB
#: + 260 B per component per replicate (tests/test_reliability.py checks the bound); margin here
MEM_FIXED, MEM_PER_REPLICATE, MEM_PER_COMPONENT = 250e6, 25e3, 330.0


def memory_bytes(cfg: DictConfig, n_workers: int) -> float:
    """An upper estimate of a job's peak memory: each of its workers simulates a chunk of at most
    ``mc.batch`` replicates at once (``montecarlo.chunks``)."""
    parts = montecarlo.chunks(cfg.mc.runs, cfg.mc.batch, n_workers)
    batch = max(len(p) for p in parts)
    per_worker = MEM_FIXED + batch * (MEM_PER_REPLICATE + MEM_PER_COMPONENT * cfg.waves.n_components)
    # the kept cross-track errors of every replicate, in the job's process until the split: the
    # batches' arrays, their concatenation and its padded copy (montecarlo.with_xte_split)
    kept = 3 * 8.0 * cfg.mc.runs * (cfg.sim.duration / SPLIT_EVERY_S + 1)
    return min(n_workers, len(parts)) * per_worker + kept


def available_memory() -> float:
    """Bytes the kernel says can be allocated without swapping (``MemAvailable``; inf elsewhere)."""
    try:
        with open("/proc/meminfo") as f:
            return next(int(ln.split()[1]) * 1024 for ln in f if ln.startswith("MemAvailable:"))
    except (OSError, StopIteration, ValueError):
        return float("inf")


def check_memory(cfg: DictConfig, n_workers: int) -> None:
    """Refuse a job whose workers would not fit in memory (the out-of-memory killer would end it
    midway), before simulating."""
    need, free = memory_bytes(cfg, n_workers), available_memory()
    if need > free:
        raise ConfigError(
            f"mc.batch={cfg.mc.batch}: the job needs about {need / 1e9:.2f} GB ({n_workers} worker(s), "
            f"waves.n_components={cfg.waves.n_components}), {free / 1e9:.2f} GB are available; allowed: a smaller "
            "mc.batch (the numbers do not change), fewer mc.workers or waves.n_components"
        )


def input_error(e: BaseException) -> ConfigError | None:
    """The ConfigError behind ``e`` (Hydra wraps errors raised while instantiating), or None."""
    while e is not None:
        if isinstance(e, ConfigError):
            return e
        if not isinstance(e, InstantiationException):
            return None
        e = e.__cause__
    return None


def _what_is_left(out: Path) -> str:
    """What a job stopped early leaves in its folder: no results, or the results a finished run of
    the same config wrote before (every result file is replaced atomically, so they stay whole)."""
    if manifest.read(out) is not None:
        return f"{out} keeps the results of its earlier finished run; finished jobs are kept"
    return f"{out} has no results (resume=true reruns it); finished jobs are kept"


def say(line: str) -> None:
    """One line to stderr in one write: a sweep's jobs end together, and print's two writes (the
    text, then the newline) let their lines run into one another."""
    sys.stderr.write(line + "\n")
    sys.stderr.flush()


def log_file_stops_when_full() -> None:
    """A log file (Hydra's ``app.log``) that can no longer be written, a disk filling mid-job,
    says so in one line and is dropped, where logging printed a traceback for every record after
    it; the terminal keeps the log, and the results' own writes fail in their one line."""
    root = logging.getLogger()
    for h in [h for h in root.handlers if isinstance(h, logging.FileHandler)]:

        def once(record, h=h):
            root.removeHandler(h)
            if not montecarlo.in_worker():  # the job says it once, not once more per worker process
                say(f"warning: {h.baseFilename}: cannot write the log ({sys.exc_info()[1]}); the terminal keeps it")

        h.handleError = once


@hydra.main(config_path=f"pkg://{config.CONF_MODULE}", config_name="config", version_base="1.3")
def main(cfg: DictConfig) -> None:
    out = Path(HydraConfig.get().runtime.output_dir)
    log_file_stops_when_full()
    # SIGTERM (a scheduler's stop) as an exception: workers and recordings are closed on the way out
    if threading.current_thread() is threading.main_thread():  # a launcher may run jobs in threads
        signal.signal(signal.SIGTERM, raise_interrupted)
    if (parent := multiprocessing.parent_process()) is not None:
        # a launcher's worker process (joblib's loky): it stops when the sweep's parent is killed
        # (SIGKILL leaves the parent no chance to stop it) instead of running its job to the end
        montecarlo.die_with_parent(parent=parent.pid)
    try:
        hc = HydraConfig.get()
        # parallel sweep jobs interleave their lines: each says which job it is
        multirun = in_multirun()
        if cfg.record.get("compare") and not multirun:
            log.warning("record.compare=true compares the jobs of a sweep (+sweep=NAME or -m): nothing to compare here")
        label = job_label(hc.job.num, hc.overrides.task) if multirun else ""
        choices = {k: v for k, v in hc.runtime.choices.items() if not k.startswith("hydra")}
        run_job(cfg, out, label, list(hc.overrides.task), controller=choices.get("controller") or "", choices=choices)
    except KeyboardInterrupt as e:
        signum = getattr(e, "signum", signal.SIGINT)
        say(f"interrupted ({signal.Signals(signum).name}): {_what_is_left(out)}")
        sys.exit(128 + signum)
    except OSError as e:
        if e.errno not in WRITE_ERRORS:
            raise
        # a full or read-only disk: the environment, not a bug; one line, and what was written stays
        say(f"error: cannot write the results to {out}: {e.strerror} ({e.filename or out})")
        sys.exit(1)
    except BrokenProcessPool:
        # a worker killed from outside (the kernel's out-of-memory killer, a SIGKILL): not a bug of
        # the job's, and its traceback says nothing; the other workers were stopped (montecarlo.run)
        say(
            f"error: a worker process died without a word (killed: out of memory, or a signal); {_what_is_left(out)}"
            " (fewer mc.workers or a smaller mc.batch need less memory)"
        )
        sys.exit(1)
    except Exception as e:
        err = input_error(e)
        if err is None:
            # a bug, in shipmc or in a plug-in: the whole traceback (a worker's included) is what
            # helps, and Hydra would print only its last line
            traceback.print_exc()
            sys.exit(1)
        say(f"error: {err}")
        sys.exit(2)
