"""Paper-style figures from any sweep folder: python -m pipelines.figures DIR.

For each headline metric, the metric against the swept parameter, one line per controller with
its 95 % bootstrap confidence band; and a rudder-wear vs tracking-error trade-off scatter (one point
per replicate).  PNG and PDF into DIR/figures/.  Aggregates the folder first if needed.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
import pandas as pd

from pipelines.common import LABELS, plt, save
from shipmc import aggregation


def _x_axis(swept, summary):
    """The swept parameter to put on the x axis: a numeric one other than the controller."""
    cands = [k for k in swept if k != "controller"]
    num = [k for k in cands if pd.api.types.is_numeric_dtype(summary[k])]
    return (num or cands or [None])[0]


def figures(sweep_dir) -> list[Path]:
    d = Path(sweep_dir)
    if not (d / "summary.csv").exists() or not (d / "replicates.csv").exists():
        aggregation.aggregate(d)
    rep = pd.read_csv(d / "replicates.csv")
    summary = pd.read_csv(d / "summary.csv")
    swept = [
        c
        for c in summary.columns
        if c not in ("metric", "n", "n_diverged", "mean", "std", "ci_lo", "ci_hi", "p5", "p50", "p95")
    ]
    x = _x_axis(swept, summary)
    hue = "controller" if "controller" in swept else None
    out = d / "figures"
    out.mkdir(exist_ok=True)
    written = []
    for metric, label in aggregation.TABLE_METRICS.items():
        s = summary[summary.metric == metric]
        if s.empty or s["mean"].isna().all():
            continue
        fig, ax = plt.subplots(figsize=(6, 4))
        groups = s.groupby(hue) if hue else [(None, s)]
        for name, g in groups:
            if x is not None:
                g = g.sort_values(x)
                xs = g[x] if pd.api.types.is_numeric_dtype(g[x]) else np.arange(len(g))
            else:
                xs = np.zeros(len(g))
            line = ax.plot(xs, g["mean"], "o-", label=LABELS.get(name, name) if name else None)[0]
            ax.fill_between(xs, g.ci_lo, g.ci_hi, color=line.get_color(), alpha=0.2)
        if x is not None and not pd.api.types.is_numeric_dtype(s[x]):
            ticks = sorted(s[x].unique())
            ax.set_xticks(range(len(ticks)), ticks, rotation=30)
        ax.set(xlabel=x or "", ylabel=label, title=f"{label}: mean and 95 % CI")
        if hue:
            ax.legend(fontsize=8)
        fig.savefig(out / f"{metric}.png", dpi=130)
        save(fig, out / f"{metric}.pdf")
        written += [out / f"{metric}.png", out / f"{metric}.pdf"]
    ok = rep[rep.status != "diverged"]
    fig, ax = plt.subplots(figsize=(6, 4))
    for name, g in ok.groupby(hue) if hue else [(None, ok)]:
        ax.scatter(g.xte_rms_m, g.rudder_travel_deg, s=10, alpha=0.6, label=LABELS.get(name, name) if name else None)
    ax.set(
        xscale="log",
        xlabel="cross-track RMS [m]",
        ylabel="rudder travel [deg]",
        title="Rudder wear vs tracking error (one point per replicate)",
    )
    if hue:
        ax.legend(fontsize=8)
    fig.savefig(out / "tradeoff.png", dpi=130)
    save(fig, out / "tradeoff.pdf")
    return written + [out / "tradeoff.png", out / "tradeoff.pdf"]


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("sweep_dir")
    args = p.parse_args(argv)
    try:
        files = figures(args.sweep_dir)
    except FileNotFoundError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    print(f"{len(files)} files in {Path(args.sweep_dir) / 'figures'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
