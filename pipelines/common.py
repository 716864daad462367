"""Helpers shared by the pipelines: composing configs, running controllers on common random
numbers, and the figure style."""

from __future__ import annotations

import os
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
# TrueType (Type 42) fonts in PDF and PS: IEEE PDF eXpress and most journals reject Type 3; text
# sized for a figure printed at its own width (8 pt labels, 7 pt ticks and legends)
matplotlib.rcParams.update(
    {
        "pdf.fonttype": 42,
        "ps.fonttype": 42,
        "font.size": 8,
        "axes.titlesize": 8,
        "axes.labelsize": 8,
        "xtick.labelsize": 7,
        "ytick.labelsize": 7,
        "legend.fontsize": 7,
        "lines.linewidth": 1.0,
        "lines.markersize": 3,
        "axes.grid": True,
        "grid.linewidth": 0.4,
        "grid.alpha": 0.5,
        "legend.framealpha": 0.85,
    }
)
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.ticker import FormatStrFormatter, LogLocator, NullFormatter  # noqa: E402

import shipmc  # noqa: E402
from shipmc.assembly.progress import eta  # noqa: E402
from shipmc.base import labels  # noqa: E402
from shipmc.running import api  # noqa: E402

CORES = os.cpu_count() or 1
LABELS = labels.LABELS  # one source for tables, figures and findings
COLOURS = labels.COLOURS  # colour = controller, in figures and comparison recordings
COLUMN, PAGE = 3.5, 7.16  # IEEE single-column and full-page figure widths [in]


def cfg_of(*overrides):
    """The composed and validated config (``shipmc.compose``: the CLI's checks), recording off."""
    return shipmc.compose(list(overrides))


def monte_carlo(cells: dict, workers: int = CORES) -> pd.DataFrame:
    """{label columns (dict) : overrides (list)} -> tidy replicates with the label columns."""
    frames, start = [], time.perf_counter()
    for i, (columns, over) in enumerate(cells.items(), 1):
        t0 = time.perf_counter()
        df = api.simulate(cfg_of(*over), workers=workers)
        cell = ", ".join(f"{k}={v}" for k, v in dict(columns).items())
        elapsed = time.perf_counter() - start
        print(
            f"  cell {i}/{len(cells)} ({cell}): {len(df)} replicates in {time.perf_counter() - t0:.1f} s; "
            f"ETA {eta(i / len(cells), elapsed)}",
            flush=True,
        )
        for k, v in reversed(dict(columns).items()):
            df.insert(0, k, v)
        frames.append(df)
    return pd.concat(frames, ignore_index=True)


def trajectory(*overrides, replicate: int = 0) -> dict:
    """Time series of one replicate (see shipmc.simulation.tracing.SIGNALS), 1-D arrays."""
    df = api.trace(cfg_of(*overrides), replicates=[replicate])
    return {k: df[k].to_numpy() for k in df.columns if k != "replicate"}


def figure(width: float = COLUMN, height: float | None = None, **kw):
    """A figure at a journal width (``COLUMN`` or ``PAGE``), 0.7 as high unless given."""
    return plt.subplots(figsize=(width, height or 0.7 * width), **kw)


def save(fig, path, tight: bool = True):
    """``path`` as PNG (300 dpi: sharp at print size) and the same figure as PDF beside it."""
    path = Path(path)
    if tight:
        fig.tight_layout()
    fig.savefig(path.with_suffix(".png"), dpi=300)
    fig.savefig(path.with_suffix(".pdf"), metadata={"CreationDate": None})  # the same figure, the same file
    plt.close(fig)
    return [path.with_suffix(".png"), path.with_suffix(".pdf")]


def plain_log_ticks(axis) -> None:
    """A log axis ticked at 1, 2, 5 x 10^k and labelled as plain numbers (2, 5, 10, not 2 x 10^0):
    the default minor labels overlapped on a short range."""
    axis.set_major_locator(LogLocator(subs=(1.0, 2.0, 5.0)))
    axis.set_major_formatter(FormatStrFormatter("%g"))
    axis.set_minor_formatter(NullFormatter())


def no_failures_said(ax, cells: pd.DataFrame, marks: str = "bars") -> None:
    """A failure-rate panel's title where no cell of ``cells`` (``n``, ``n_diverged``) had a failure:
    every interval drawn is then an upper bound (Wilson 95 %), not a failure, and the title says so."""
    if cells.n_diverged.any():
        return
    of = f"0/{int(cells.n.iloc[0])}" if cells.n.nunique() == 1 else "none"
    ax.set_title(f"{of} failed in every cell\n{marks}: Wilson 95 % upper bounds", fontsize=6.5)


def deg(a):
    return np.rad2deg(a)


def run_cells(fn, jobs) -> pd.DataFrame:
    """``fn(job)`` (a DataFrame of replicates) for every job on all cores, each cell reported as it
    finishes; the frames concatenated in job order."""
    from concurrent.futures import ProcessPoolExecutor

    frames, start = [], time.perf_counter()
    with ProcessPoolExecutor(max_workers=CORES) as pool:
        for i, df in enumerate(pool.map(fn, jobs), 1):
            frames.append(df)
            elapsed = time.perf_counter() - start
            print(f"  cell {i}/{len(jobs)} done ({elapsed:.0f} s, ETA {eta(i / len(jobs), elapsed)})", flush=True)
    return pd.concat(frames, ignore_index=True)
