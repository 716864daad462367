"""Manifests and locks: a job folder whose state can be trusted.

A job is finished when its ``manifest.json`` exists and agrees with its ``metrics.csv``.  The
manifest is written last, atomically, and holds:

=====================  =========================================================================
``config_sha256``      SHA-256 of the resolved config (``config.yaml``, without ``resume`` and the
                       settings that change no number, ``mc.workers`` and ``mc.batch``) and of
                       the content of the data files it names (route CSVs)
``overrides``          the job's command-line overrides (``waves.Hs=3``, ...): what the sweep's
                       aggregate labels it with (Hydra's ``.hydra/`` files are rewritten by a
                       later run into the same folder, so they are not read)
``choices``            the option of each config group the job ran (``ship: yulong``, Hydra's runtime
                       choices): what a job that did not override a group another job swept ran
``rows``               the number of replicates in metrics.csv
``metrics_sha256``     SHA-256 of metrics.csv
``recordings``         the recordings the job wrote (``replicate_NNN.rrd``): a folder that lost one
                       is not finished
``shipmc``             the package version that wrote it
=====================  =========================================================================

Resume and the aggregate read the manifest: a metrics.csv without one, truncated, or edited is a
damaged job, reported by name and rerun by ``resume=true``.  While a job runs it holds an exclusive
lock (``.lock``, ``flock``) on its folder, so a second writer into the same folder is refused; the
lock file goes when the job ends (:func:`lock`).
"""

from __future__ import annotations

import contextlib
import fcntl
import hashlib
import json
import os
import re
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

import yaml
from omegaconf import DictConfig, OmegaConf

from shipmc.base.errors import ConfigError
from shipmc.storage.files import CONFIG, LOCK, MANIFEST, METRICS, recordings, write_atomic

NAME = MANIFEST


def sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def _version() -> str:
    try:
        return version("shipmc")
    except PackageNotFoundError:
        return "unknown"


def write(job_dir: Path, config_text: str, overrides, rows: int, choices=None) -> dict:
    """The manifest of a job whose metrics.csv and config.yaml are written (atomically)."""
    job_dir = Path(job_dir)
    m = {
        "config_sha256": config_sha256(config_text),
        "overrides": list(overrides),
        "choices": {k: v for k, v in (choices or {}).items() if v is not None},
        "rows": int(rows),
        "metrics_sha256": sha256(job_dir / METRICS),
        "recordings": [p.name for p in recordings(job_dir)],
        "shipmc": _version(),
    }
    write_atomic(job_dir / NAME, lambda tmp: tmp.write_text(json.dumps(m, indent=1) + "\n"))
    return m


def read(job_dir: Path) -> dict | None:
    """The manifest of a finished, intact job, or None (never finished, damaged or edited): its
    metrics.csv has the hash and the number of rows the manifest says, and its config.yaml (with
    the data files it names, as they are now) the config hash."""
    job_dir = Path(job_dir)
    try:
        m = json.loads((job_dir / NAME).read_text())
        metrics = job_dir / METRICS
        if sha256(metrics) != m["metrics_sha256"] or _rows(metrics) != m["rows"]:
            return None
        if config_sha256((job_dir / CONFIG).read_text()) != m["config_sha256"]:
            return None
        if not all((job_dir / name).is_file() for name in m.get("recordings", [])):
            return None  # a recording the job wrote is gone: resume writes it again
        return m
    except (OSError, ValueError, KeyError, yaml.YAMLError, ConfigError):
        return None  # an unreadable manifest or config (edited, truncated) holds nothing


def _rows(csv: Path) -> int:
    """Data rows of a CSV written by shipmc (a header line, one line per row, no quoted newlines)."""
    with open(csv, "rb") as f:
        return sum(block.count(b"\n") for block in iter(lambda: f.read(1 << 20), b"")) - 1


def state(job_dir: Path) -> str:
    """``finished`` (an intact manifest), ``damaged`` (results without one, or not matching it)
    or ``missing`` (no results)."""
    job_dir = Path(job_dir)
    if read(job_dir) is not None:
        return "finished"
    return "damaged" if (job_dir / METRICS).exists() or (job_dir / NAME).exists() else "missing"


#: settings that change how fast a job runs, never its numbers (same seed, same numbers whatever
#: the batch or the number of workers): a resume that changes only these is the same job
PERFORMANCE_ONLY = (("mc", "workers"), ("mc", "batch"))


def config_sha256(config_text: str) -> str:
    """SHA-256 of the config without the :data:`PERFORMANCE_ONLY` settings, and of the content of
    every data file it names (a route CSV, a plug-in's table): an edited file is another config."""
    c = OmegaConf.create(config_text)
    if not isinstance(c, DictConfig):
        raise ConfigError("a config is a mapping of settings")
    for group, key in PERFORMANCE_ONLY:
        if key in c.get(group, {}):
            del c[group][key]
    text = OmegaConf.to_yaml(c)
    files = sorted({v for v in _strings(OmegaConf.to_container(c)) if os.path.isfile(v)})
    text += "".join(f"# data {f} {sha256(Path(f))}\n" for f in files)
    return hashlib.sha256(text.encode()).hexdigest()


def _strings(node):
    if isinstance(node, dict):
        node = list(node.values())
    if isinstance(node, list):
        for v in node:
            yield from _strings(v)
    elif isinstance(node, str):
        yield node


def config_text(cfg) -> str:
    """The resolved config as ``config.yaml`` holds it and the manifest hashes it (without
    ``resume``, which says how to run, not what)."""
    c = OmegaConf.to_container(cfg, resolve=True)
    c.pop("resume", None)
    return OmegaConf.to_yaml(c)


def refuse_other_config(job_dir: Path, text: str, resume: bool = True) -> dict | None:
    """The manifest of the finished job in ``job_dir`` (None if it has none), refusing one that
    holds the results of a config other than ``text``: neither a resume nor a new run writes into
    it (a new run of the same config rewrites the same numbers)."""
    m = read(job_dir)
    if m is not None and m["config_sha256"] != config_sha256(text):
        held = " ".join(m["overrides"]) or "the defaults"
        raise ConfigError(
            f"{'resume=true: ' if resume else ''}{job_dir} holds the finished results of a different config "
            f"({held}); allowed: the same config, or a new folder (hydra.run.dir / hydra.sweep.dir)"
        )
    return m


@contextlib.contextmanager
def lock(folder: Path, instead: str = "another hydra.run.dir / hydra.sweep.dir"):
    """An exclusive lock on ``folder`` for the duration (released if the process dies); a second
    holder is refused with one line naming the holder.

    The lock file ``.lock`` is removed when the holder is done, so a finished job folder holds no
    lock file.  Removing it is safe: the holder unlinks it while still holding the lock, and a
    process that locked the file just before it was unlinked sees that the path no longer names the
    file it locked and takes the lock again on the new one."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / LOCK
    while True:
        f = open(path, "a+")
        try:
            fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            f.seek(0)
            holder = _holder(f.read().strip(), path)
            f.close()
            raise ConfigError(
                f"{folder}: another shipmc is writing there ({holder}); allowed: one writer per folder "
                f"(wait for it, or choose {instead})"
            ) from None
        try:
            if os.stat(path).st_ino == os.fstat(f.fileno()).st_ino:
                break
        except FileNotFoundError:
            pass
        f.close()  # the previous holder removed the file between our open and our lock
    _HELD.append(f)
    try:
        f.seek(0)
        f.truncate()
        f.write(f"pid {os.getpid()}\n")
        f.flush()
        yield
    finally:
        _HELD.remove(f)
        with contextlib.suppress(OSError):  # a folder gone read-only keeps the file; the lock ends with f
            path.unlink(missing_ok=True)
        f.close()


def _holder(text: str, path: Path) -> str:
    """Who holds the lock ``path`` whose file says ``text`` ("pid N"): that process if it runs,
    else the processes that still have the file open (a lock dies with the last of them)."""
    m = re.fullmatch(r"pid (\d+)", text)
    pid = int(m.group(1)) if m else None
    if pid is not None and os.path.exists(f"/proc/{pid}"):
        return f"pid {pid}"
    st = os.stat(path)
    others = sorted({int(fd.parts[2]) for fd in Path("/proc").glob("[0-9]*/fd/*") if _same_file(fd, st)})
    gone = f"pid {pid} has exited" if pid is not None else "the holder has exited"
    return f"{gone}; still held by pid {', '.join(map(str, others))}" if others else gone


def _same_file(fd: Path, st: os.stat_result) -> bool:
    try:
        return os.path.samestat(os.stat(fd), st)
    except OSError:  # a process or file gone meanwhile, or not ours to read
        return False


#: the lock files this process holds open (``lock``)
_HELD: list = []


def release_inherited() -> None:
    """In a forked child: close the lock files inherited from the parent.  ``flock`` belongs to the
    open file, which a fork shares, so a child that kept it open would hold its parent's lock after
    the parent died; closed here, the lock goes with the parent (the parent's own copy still holds
    it while the parent lives)."""
    while _HELD:
        _HELD.pop().close()
