"""The past jobs under a results folder, from their manifests: ``shipmc runs [DIR] [KEY=VALUE ...]
[--csv]``.

One row per job folder below DIR (default ``results``) that holds a manifest or a metrics file: the
folder, the time its manifest was written [UTC], its state
(``manifest.state``: finished, or damaged: results without an intact manifest), the sweep it belongs
to (the folder above the job's when that holds a sweep's ``replicates.csv``), its overrides, its
replicates and diverged replicates, and the mean of the headline metrics over the replicates that
did not diverge (from its ``summary.csv``).  ``KEY=VALUE`` keeps the jobs whose overrides hold
that override (``waves.Hs=3``, ``controller=pid``); ``--csv`` prints the rows as CSV.
"""

from __future__ import annotations

import datetime
import json
from pathlib import Path

import pandas as pd

from shipmc.storage import files, manifest

#: the metrics a listing shows (their means)
SHOWN = ("xte_rms_m", "rudder_travel_deg")


def job(folder: Path) -> dict:
    """One job folder's row."""
    folder = Path(folder)
    row = {"folder": str(folder), "state": manifest.state(folder), "sweep": "", "written_utc": ""}
    if (folder.parent / files.REPLICATES).exists():
        row["sweep"] = str(folder.parent)
    path = folder / files.MANIFEST
    m = {}
    if path.exists():
        try:
            m = json.loads(path.read_text())
        except ValueError:
            m = {}
        stamp = datetime.datetime.fromtimestamp(path.stat().st_mtime, datetime.UTC)
        row["written_utc"] = stamp.strftime("%Y-%m-%d %H:%M:%S")
    row["overrides"] = " ".join(m.get("overrides", []))
    row["replicates"] = m.get("rows")
    summary = folder / files.SUMMARY
    if summary.exists():
        s = pd.read_csv(summary).set_index("metric")
        row["diverged"] = int(s["n_diverged"].iloc[0]) if len(s) else None
        for k in SHOWN:
            row[k] = float(s.at[k, "mean"]) if k in s.index else None
    return row


def jobs(root: Path, where=()) -> pd.DataFrame:
    """Every job under ``root`` (sorted by the time its manifest was written) whose overrides hold
    every override of ``where``."""
    root = Path(root)
    folders = sorted({p.parent for name in (files.MANIFEST, files.METRICS) for p in root.rglob(name)})
    rows = [job(f) for f in folders]
    rows = [r for r in rows if all(w in r["overrides"].split() for w in where)]
    cols = ["written_utc", "state", "folder", "sweep", "overrides", "replicates", "diverged", *SHOWN]
    return pd.DataFrame(rows, columns=cols).sort_values(["written_utc", "folder"], ignore_index=True)
