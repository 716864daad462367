"""The Hydra application: ``shipmc`` (or ``python -m shipmc``) runs one configuration as a
Monte-Carlo batch; ``+sweep=NAME`` runs a preset multirun.

Writes into its run folder (``results/runs/<date>/<time>/`` by default): ``metrics.csv`` (one row
per replicate), ``summary.csv`` (per metric statistics) and ``config.yaml`` (the resolved config).
Input errors (:class:`~shipmc.errors.ConfigError`) are one line on stderr and exit code 2; any
other exception is a bug and shows its traceback.
"""

from __future__ import annotations

import errno
import logging
import multiprocessing
import os
import re
import shutil
import signal
import socket
import sys
import threading
import time
import traceback
from importlib import resources
from pathlib import Path
from urllib.parse import urlparse

import hydra
import pandas as pd
from hydra.core.hydra_config import HydraConfig
from hydra.errors import InstantiationException
from omegaconf import DictConfig, OmegaConf

from . import aggregation, build, callbacks, config, files, manifest, montecarlo
from .errors import ConfigError, Interrupted
from .loop import ClosedLoop
from .progress import JobProgress, job_label
from .validation import keys_of, no_such_key, refuse_renamed, validate

log = logging.getLogger("shipmc")
config.register()
#: the write errors that are the disk's, not a bug: full, read-only, no permission, over quota
WRITE_ERRORS = {errno.ENOSPC, errno.EROFS, errno.EACCES, errno.EDQUOT}


def workers(cfg: DictConfig) -> int:
    """mc.workers, with 0 meaning all cores for a single run and 1 inside a multirun (whose
    launcher already runs one job per core)."""
    if cfg.mc.workers:
        return cfg.mc.workers
    multirun = HydraConfig.initialized() and str(HydraConfig.get().mode).endswith("MULTIRUN")
    return 1 if multirun else (os.cpu_count() or 1)


def _config_text(cfg: DictConfig) -> str:
    c = OmegaConf.to_container(cfg, resolve=True)
    c.pop("resume", None)
    return OmegaConf.to_yaml(c)


def preflight(cfg: DictConfig) -> None:
    """Everything that can refuse an input, before anything runs or is written: the ranges, then
    one replicate's construction and initial state (a bad route file, a plug-in that breaks its
    contract)."""
    validate(cfg)
    ClosedLoop(build.build_loop(cfg, [0])).initial_state()
    check_viewer(cfg)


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


def run_job(cfg: DictConfig, out: Path, label: str = "", overrides=()) -> pd.DataFrame:
    """Validate, simulate, write metrics.csv, config.yaml, manifest.json and summary.csv into
    ``out``, holding the folder's lock (a second writer is refused).

    With ``resume=true`` a folder whose manifest says it holds this job's results (same config,
    metrics.csv intact) is kept as it is and the job is skipped: re-running a killed sweep into its
    folder runs only the jobs that had not finished, and a damaged one (results without an intact
    manifest) is rerun. ``label`` prefixes the progress lines (a sweep's job number); ``overrides``
    (the job's command-line overrides) go into the manifest, which the sweep's aggregate reads."""
    preflight(cfg)
    text = _config_text(cfg)
    with manifest.lock(out):
        if cfg.get("resume"):
            df = _resumed(cfg, out, text)
            if df is not None:
                return df
        check_space(cfg, out)
        t0 = time.perf_counter()
        progress = JobProgress(label, bar=not label)  # a sweep's jobs (labelled) share the terminal
        try:
            df = montecarlo.run(cfg, workers=workers(cfg), progress=progress, out=out)
        finally:
            progress.close()
        files.write_atomic(out / "config.yaml", lambda tmp: tmp.write_text(text))
        # the replicates first, then the manifest that says they are complete: a kill during the
        # summary costs only the summary (resume writes it)
        files.write_csv(df, out / "metrics.csv")
        manifest.write(out, text, overrides, len(df))
        summary = aggregation.summarise(df)
        files.write_csv(summary, out / "summary.csv")
    elapsed = time.perf_counter() - t0
    show = summary[summary.metric.isin(aggregation.HEADLINE)].set_index("metric")
    n_ok, n_div = int(show.n_ok.iloc[0]), int(show.n_diverged.iloc[0])
    print(
        f"\n{cfg.controller._target_.rsplit('.', 1)[-1]} on {cfg.ship.name}, Hs = {cfg.waves.Hs} m: "
        f"{len(df)} replicates, {n_ok} ok, {n_div} diverged, {cfg.sim.duration:g} s simulated "
        f"in {elapsed:.1f} s"
    )
    print(show[["mean", "std", "p5", "p50", "p95", "n"]].to_string(float_format=lambda v: f"{v:.4g}"))
    rrds = sorted(out.glob("*.rrd"))
    if rrds:
        print(f"recordings: rerun {rrds[0]}" + (f" (and {len(rrds) - 1} more)" if len(rrds) > 1 else ""))
    print(f"results: {out}")
    return df


def _resumed(cfg: DictConfig, out: Path, text: str) -> pd.DataFrame | None:
    """The kept results of a finished job with this config, or None when the job must run."""
    st = manifest.state(out)
    if st == "damaged":
        log.warning("resume: %s has results without an intact manifest (killed, truncated or edited): rerun", out)
        return None
    if st == "missing":
        return None
    if manifest.read(out)["config_sha256"] != manifest.config_sha256(text):
        raise ConfigError(
            f"resume=true: {out} holds results of a different config; allowed: the same config, or a new folder"
        )
    log.info("resume: %s is complete, skipped", out)
    df = pd.read_csv(out / "metrics.csv")
    if not (out / "summary.csv").exists():  # killed between the manifest and the summary
        files.write_csv(aggregation.summarise(df), out / "summary.csv")
    return df


#: bytes written per replicate (a metrics.csv row) and per recorded sample instant (an .rrd), measured
#: on the default job with margin: 280 B and 560 B
BYTES_PER_REPLICATE, BYTES_PER_SAMPLE, BYTES_FIXED = 400, 800, 200_000


def output_bytes(cfg: DictConfig) -> int:
    """An upper estimate of what a job writes: metrics and summaries, and its recordings."""
    rc = cfg.get("record")
    n_rec = len(rc.replicates) if rc is not None and rc.sink == "save" else 0
    n_rec += 1 if rc is not None and rc.get("compare") else 0
    samples = cfg.sim.duration / cfg.sim.dt / max(1, rc.every if rc is not None else 1)
    return int(BYTES_FIXED + cfg.mc.runs * BYTES_PER_REPLICATE + n_rec * samples * BYTES_PER_SAMPLE)


def check_space(cfg: DictConfig, out: Path) -> None:
    """Refuse a job whose outputs would not fit in its folder's free space, before simulating."""
    need, free = output_bytes(cfg), shutil.disk_usage(out).free
    if free < need:
        raise ConfigError(
            f"{out}: {free / 1e6:.1f} MB free, the job writes about {need / 1e6:.1f} MB "
            "(metrics and recordings); allowed: a folder with room (hydra.run.dir=...), or record=none "
            "or record.every=N to record less"
        )


def _raise_interrupted(signum, _frame):
    raise Interrupted(signum)


def input_error(e: BaseException) -> ConfigError | None:
    """The ConfigError behind ``e`` (Hydra wraps errors raised while instantiating), or None."""
    while e is not None:
        if isinstance(e, ConfigError):
            return e
        if not isinstance(e, InstantiationException):
            return None
        e = e.__cause__
    return None


@hydra.main(config_path=f"pkg://{config.CONF_MODULE}", config_name="config", version_base="1.3")
def main(cfg: DictConfig) -> None:
    out = Path(HydraConfig.get().runtime.output_dir)
    # SIGTERM (a scheduler's stop) as an exception: workers and recordings are closed on the way out
    if threading.current_thread() is threading.main_thread():  # a launcher may run jobs in threads
        signal.signal(signal.SIGTERM, _raise_interrupted)
    if multiprocessing.parent_process() is not None:
        # a launcher's worker process (joblib's loky): it stops when the sweep's parent is killed
        # (SIGKILL leaves the parent no chance to stop it) instead of running its job to the end
        montecarlo.die_with_parent()
    try:
        hc = HydraConfig.get()
        # parallel sweep jobs interleave their lines: each says which job it is
        multirun = str(hc.mode) in ("MULTIRUN", "RunMode.MULTIRUN")
        if cfg.record.get("compare") and not multirun:
            log.warning("record.compare=true compares the jobs of a sweep (+sweep=NAME or -m): nothing to compare here")
        run_job(cfg, out, job_label(hc.job.num, hc.overrides.task) if multirun else "", list(hc.overrides.task))
    except KeyboardInterrupt as e:
        signum = getattr(e, "signum", signal.SIGINT)
        print(
            f"interrupted ({signal.Signals(signum).name}): {out} has no results (resume=true reruns it); "
            "finished jobs are kept",
            file=sys.stderr,
        )
        sys.exit(128 + signum)
    except OSError as e:
        if e.errno not in WRITE_ERRORS:
            raise
        # a full or read-only disk: the environment, not a bug; one line, and what was written stays
        print(f"error: cannot write the results to {out}: {e.strerror} ({e.filename or out})", file=sys.stderr)
        sys.exit(1)
    except Exception as e:
        err = input_error(e)
        if err is None:
            # a bug, in shipmc or in a plug-in: the whole traceback (a worker's included) is what
            # helps, and Hydra would print only its last line
            traceback.print_exc()
            sys.exit(1)
        print(f"error: {err}", file=sys.stderr)
        sys.exit(2)


def help_text() -> str:
    """``shipmc --help``: the groups and their options, the presets, the outputs."""
    conf = resources.files(config.CONF_MODULE)
    groups = []
    for d in sorted(p for p in conf.iterdir() if p.is_dir() and p.name not in ("hydra", "__pycache__")):
        opts = sorted(f.name[:-5] for f in d.iterdir() if f.name.endswith(".yaml"))
        groups.append(f"  {d.name:15s} {', '.join(opts)}")
        for sub in sorted(p for p in d.iterdir() if p.is_dir() and p.name != "__pycache__"):
            opts = sorted(f.name[:-5] for f in sub.iterdir() if f.name.endswith(".yaml"))
            groups.append(f"  {d.name + '/' + sub.name:15s} {', '.join(opts)}")
    return "\n".join(
        [
            "shipmc: batch Monte-Carlo simulation of ship trajectory-tracking control",
            "",
            "usage: shipmc [GROUP=OPTION ...] [KEY=VALUE ...]       one configuration, mc.runs replicates",
            "       shipmc +sweep=NAME [KEY=A,B ...]                a preset multirun (no -m needed)",
            "       shipmc -m KEY=A,B ...                           any multirun",
            "       shipmc --cfg job                                print the composed config",
            "       shipmc --hydra-help | --shell-completion install=bash",
            "",
            "config groups and their options (python -m shipmc is the same command):",
            *groups,
            "",
            "examples:",
            "  shipmc mc.runs=1000 waves.Hs=5",
            "  shipmc experiment=robust_10hz start=offset ship.rate_max_deg_s=3",
            "  shipmc debug=default                                  a tiny run, for trying things",
            "  shipmc +sweep=waves controller=pid",
            "",
            "units in keys: SI is implicit (m, s, m/s, rad/s); other units are named (_deg, _deg_s, _pct).",
            "",
            "outputs: results/runs/<date>/<time>/ (one job) or results/sweeps/<sweep>/<time>/<job>/ with",
            "  metrics.csv (one row per replicate), summary.csv, config.yaml, replicate_000.rrd (rerun FILE);",
            "  a sweep also writes replicates.csv, summary.csv, tables/ and paired.csv into its folder.",
            "Python API: import shipmc; shipmc.simulate([...]), shipmc.trace([...]), shipmc.sweep({...}).",
        ]
    )


def precheck(args) -> None:
    """Before Hydra starts (and makes a run folder): compose the config the command line asks for
    and validate it, once per value of each swept key (the other keys at their first value); Hydra's
    own composition errors (an unknown option or key, a malformed override) become
    :class:`ConfigError` too, so every input error is one line and exit 2 and leaves nothing on disk.
    Skipped when Hydra flags other than -m are given (--cfg, --info, ...): Hydra handles those."""
    from hydra.core.override_parser.overrides_parser import OverridesParser
    from hydra.errors import HydraException
    from omegaconf.errors import OmegaConfBaseException

    if any(a.startswith("-") and a not in ("-m", "--multirun") for a in args):
        return
    if "hydra/launcher=slurm" in (a.lstrip("+~") for a in args) and not callbacks.slurm_installed():
        raise ConfigError(callbacks.SLURM_EXTRA_MISSING)
    try:
        parsed = OverridesParser.create().parse_overrides([a for a in args if not a.startswith("-")])
        keys, choices = [], []
        for o in parsed:
            key = o.input_line.split("=", 1)[0]
            if key.lstrip("+~").startswith("hydra") and key != "hydra.searchpath":
                continue  # launcher and output settings: Hydra's, checked by Hydra (the search path
                # decides which options exist, so it is kept)
            values = list(o.sweep_string_iterator()) if o.is_sweep_override() else [None]
            keys.append((key, o.input_line))
            choices.append(values)
        base = [line if v[0] is None else f"{k}={v[0]}" for (k, line), v in zip(keys, choices)]
        variants = [base] + [
            base[:i] + [f"{k}={v}"] + base[i + 1 :] for i, ((k, _), vs) in enumerate(zip(keys, choices)) for v in vs[1:]
        ]
        for over in variants:
            validate(_compose(over))
    except (HydraException, OmegaConfBaseException) as e:
        raise ConfigError(_one_line(e, [a for a in args if not a.startswith("-")])) from None
    given = dict(a.split("=", 1) for a in args if a.startswith(("hydra.run.dir=", "hydra.sweep.dir=")))
    multirun = "-m" in args or "--multirun" in args or any(a.startswith("+sweep=") for a in args)
    out = given.get("hydra.sweep.dir" if multirun else "hydra.run.dir")
    check_writable(Path(out or "results"))
    if out and any(a.lower() == "resume=true" for a in args):
        check_resume(Path(out), [a for a in args if not a.startswith("-")], multirun)


def check_resume(out: Path, args, multirun: bool) -> None:
    """A resume into a folder whose finished jobs hold another config is refused here, before
    Hydra starts and rewrites their ``.hydra/`` files: each finished job's config, composed as the
    new command would compose it (Hydra's own job list for a sweep), against its manifest."""
    if multirun:
        folders = [(out / str(i), over) for i, over in enumerate(sweep_jobs(args))]
    else:
        folders = [(out, [a for a in args if not a.startswith("hydra.")])]
    for folder, over in folders:
        m = manifest.read(folder)
        if m is None:
            continue  # not finished, or damaged: the job runs
        if m["config_sha256"] != manifest.config_sha256(_config_text(_compose(over))):
            raise ConfigError(
                f"resume=true: {folder} holds results of a different config; allowed: the same config, or a new folder"
            )


def check_writable(folder: Path) -> None:
    """Refuse an output folder that cannot be written (a read-only disk, no permission) before
    Hydra makes it: its nearest existing ancestor must be writable."""
    p = folder if folder.is_absolute() else Path.cwd() / folder
    while not p.exists() and p != p.parent:
        p = p.parent
    if not os.access(p, os.W_OK | os.X_OK):
        raise ConfigError(
            f"{folder}: cannot write there ({p} is read-only or not writable); allowed: a writable folder"
        )


def sweep_jobs(args) -> list[list[str]]:
    """The overrides of each job of the multirun ``args`` asks for, in Hydra's order (job i runs
    in folder i): a preset's ``hydra.sweeper.params`` and the command line, as Hydra's basic
    sweeper combines them."""
    from hydra._internal.core_plugins.basic_sweeper import BasicSweeper
    from hydra.core.override_parser.overrides_parser import OverridesParser

    base = [a for a in args if not a.startswith(("-", "hydra.run.dir=", "hydra.sweep.dir="))]
    parsed = OverridesParser.create().parse_overrides(base)
    fixed = [o.input_line for o in parsed if not o.is_sweep_override()]  # a preset's params need them
    params = _compose(fixed, with_hydra=True).hydra.sweeper.get("params") or {}
    lines = [f"{k}={v}" for k, v in params.items()] + base
    return BasicSweeper.split_arguments(OverridesParser.create().parse_overrides(lines), None)[0]


def _compose(overrides, with_hydra: bool = False):
    from hydra import compose, initialize_config_module

    with initialize_config_module(config_module=config.CONF_MODULE, version_base="1.3"):
        return compose(config_name="config", overrides=list(overrides), return_hydra_config=with_hydra)


#: OmegaConf's names of the types a value could not be converted to, as an error says them
EXPECTED = {"Integer": "an integer", "Float": "a number", "Boolean": "true or false", "String": "a string"}


def _one_line(e: Exception, overrides=()) -> str:
    """Hydra's composition error as one line: its message and the options it lists; for a value
    of the wrong type, the type expected; for a key that does not exist, the nearest keys that do
    (instead of Hydra's hint to add it with +, unchecked)."""
    cause = str(e.__cause__ or "")
    key = re.search(r"full_key: (\S+)", cause)
    given = {o.split("=", 1)[0].lstrip("+~"): o.split("=", 1)[1] for o in overrides if "=" in o}
    conv = re.match(r"Value '(.*)' of type '\w+' could not be converted to (\w+)", cause)
    if key and (conv or "is not a ListConfig" in cause):
        k = key.group(1)
        value = given.get(k, conv.group(1) if conv else "")
        return f"{k}={value}: expected {EXPECTED.get(conv.group(2), conv.group(2)) if conv else 'a list, e.g. [0,5]'}"
    text = str(e).split("Config search path")[0]
    lines = [ln.strip() for ln in text.splitlines() if ln.strip()]
    bad = re.search(r"Could not override '([^']+)'", text)
    if bad and "To append to your config" in text:
        rest = [o for o in overrides if o.split("=", 1)[0].lstrip("+~") != bad.group(1)]
        try:
            keys = keys_of(_compose(rest))
        except Exception:  # the other overrides fail too: suggest from the defaults
            keys = keys_of(_compose([]))
        return no_such_key(bad.group(1), keys)
    if any(ln.startswith("Available options") for ln in lines):
        i = next(i for i, ln in enumerate(lines) if ln.startswith("Available options"))
        lines = lines[:i] + [f"{lines[i].rstrip(':').lower()}: {', '.join(lines[i + 1 :])}"]
    return "; ".join(ln for ln in lines if not ln.startswith(("full_key", "object_type", "reference_type")))


def cli() -> None:
    """The ``shipmc`` console script (and ``python -m shipmc``)."""
    args = sys.argv[1:]
    if "--help" in args or "-h" in args:
        print(help_text())
        return
    try:
        refuse_renamed(a for a in args if not a.startswith("-"))
        precheck(args)
    except ConfigError as e:
        print(f"error: {e}", file=sys.stderr)
        sys.exit(2)
    main()
