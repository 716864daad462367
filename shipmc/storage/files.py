"""The result folders: their layout, and their files written so that a reader never sees half of one.

This module owns the names; every other module asks it for a path.  A job folder
(``python -m shipmc``, or one job of a sweep)::

    metrics.csv          one row per replicate: the metrics, ``status``, ``diverged_reason``
    summary.csv          per metric, the statistics over the replicates (``aggregation.summarise``)
    config.yaml          the resolved config (``manifest.config_text``)
    manifest.json        what makes the folder finished and trustworthy (``shipmc.storage.manifest``)
    .lock                held while a job writes into the folder (``manifest.lock``)
    replicate_NNN.rrd    the Rerun recording of replicate NNN (``shipmc.reporting.recording``)
    compare_NNN.npz      with ``record.compare``: the kept trace of replicate NNN (``shipmc.reporting.outputs``)
    quicklook.png        the job's quick look (``shipmc.reporting.quicklook``; its parts in .quicklook/ meanwhile)
    figures/             ``pipelines.plot``'s figures of the run

and Hydra's ``app.log`` and ``.hydra/``.  A sweep folder holds its jobs' folders and::

    replicates.csv       every replicate of every finished job, the swept values as columns
    summary.csv          per cell and metric (``aggregation.cell_summary``)
    paired.csv           paired differences on common random numbers
    controllers.csv      the controllers' names, colours and order
    missing.csv          the jobs that ended without results (the launchers)
    tables/, figures/    the paper tables and the figures

Writes go to a temporary name and are renamed: a failed write (a full disk) leaves neither a
partial file nor the temporary file behind.
"""

from __future__ import annotations

import os
from pathlib import Path

import pandas as pd
import yaml
from omegaconf import DictConfig, OmegaConf

from shipmc.base.errors import ConfigError

METRICS = "metrics.csv"
SUMMARY = "summary.csv"
CONFIG = "config.yaml"
MANIFEST = "manifest.json"
LOCK = ".lock"
REPLICATES = "replicates.csv"
PAIRED = "paired.csv"
CONTROLLERS = "controllers.csv"
MISSING = "missing.csv"
TABLES = "tables"
FIGURES = "figures"
QUICKLOOK = "quicklook.png"


def recording(folder: Path, replicate: int) -> Path:
    """The recording of ``replicate`` in a job folder."""
    return Path(folder) / f"replicate_{replicate:03d}.rrd"


def kept_trace(folder: Path, replicate: int) -> Path:
    """The kept comparison trace of ``replicate`` in a job folder (``record.compare``)."""
    return Path(folder) / f"compare_{replicate:03d}.npz"


def quicklook_part(folder: Path, first: int) -> Path:
    """A batch's part of the quick look (its replicates from ``first`` on), while the job runs."""
    return Path(folder) / ".quicklook" / f"part_{first:06d}.npz"


def quicklook_parts(folder: Path) -> list[Path]:
    return sorted(quicklook_part(folder, 0).parent.glob("part_*.npz"))


def recordings(folder: Path) -> list[Path]:
    """The recordings in a folder (a job's replicates, a sweep's comparisons)."""
    return sorted(Path(folder).glob("*.rrd"))


def comparison_recording(sweep_dir: Path, name: str) -> Path:
    """The recording of a sweep's cell ``name`` with its controllers on one replicate."""
    return Path(sweep_dir) / f"{name}.rrd"


def jobs_with_kept_trace(sweep_dir: Path, replicate: int) -> list[Path]:
    """The job folders of a sweep that kept a trace of ``replicate`` and have their metrics."""
    found = Path(sweep_dir).glob(kept_trace("*", replicate).as_posix())
    return sorted(p.parent for p in found if (p.parent / METRICS).exists())


def job_folders(sweep_dir: Path) -> list[Path]:
    """The job folders of a sweep that hold a metrics file (finished or damaged)."""
    return sorted(m.parent for m in Path(sweep_dir).glob(f"*/{METRICS}"))


def finished_jobs(sweep_dir: Path) -> list[Path]:
    """The job folders of a sweep that wrote their manifest (``shipmc.storage.manifest`` says whether it holds)."""
    return sorted(m.parent for m in Path(sweep_dir).glob(f"*/{MANIFEST}"))


def read_metrics(job: Path) -> pd.DataFrame:
    return pd.read_csv(Path(job) / METRICS)


def _config(path: Path, load):
    """``load(path)``, a job's config, or one ConfigError naming the file: missing, not YAML, not a
    mapping (a results folder is input: it is checked where it enters, as the command line is)."""
    try:
        out = load(path)
    except FileNotFoundError:
        raise ConfigError(f"{path} does not exist: not a job folder") from None
    except (yaml.YAMLError, UnicodeDecodeError, ValueError) as e:
        first = (str(e).strip().splitlines() or [type(e).__name__])[0]
        raise ConfigError(f"{path}: not a readable config ({first}); allowed: the config.yaml a job wrote") from None
    if not isinstance(out, dict | DictConfig):
        raise ConfigError(
            f"{path}: not a config (no mapping of settings at its top); allowed: the config.yaml a job wrote"
        )
    return out


def read_config(job: Path) -> DictConfig:
    """A job folder's config.yaml (:func:`_config`'s checks)."""
    return _config(Path(job) / CONFIG, OmegaConf.load)


def config_dict(path: Path) -> dict:
    """A config file as plain data (an empty file: {}; :func:`_config`'s checks)."""
    return _config(Path(path), lambda p: yaml.safe_load(p.read_text()) or {})


def write_atomic(path: Path, write) -> None:
    """``write(tmp)`` then rename onto ``path``: a reader never sees half a file, and a failed write
    (a full disk) leaves neither a partial file nor a temp file behind."""
    path = Path(path)
    tmp = path.with_name(path.name + ".tmp" + path.suffix)
    try:
        write(tmp)
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def write_csv(df: pd.DataFrame, path: Path) -> None:
    write_atomic(path, lambda tmp: df.to_csv(tmp, index=False))


def write_text(path: Path, text: str) -> None:
    write_atomic(path, lambda tmp: tmp.write_text(text))
