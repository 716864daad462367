"""Paper-style figures from any sweep folder: python -m pipelines.figures DIR.

For each headline metric, the metric against the swept parameter at column width (3.5 in): colour =
controller (the colours of the comparison recordings), line style = a second swept factor, a
categorical axis for a categorical factor (a controllers-only sweep: one point per controller),
the 95 % bootstrap CI on every point (a band on a numeric axis, error bars on a categorical one),
and one figure per value of any further factor (``<metric>__<key>-<value>.png``).  Also a
rudder-wear vs tracking-error trade-off scatter (one point per replicate).  PNG (300 dpi) and PDF
(TrueType fonts) into DIR/figures/.  Aggregates the folder first if needed.
"""

from __future__ import annotations

import argparse
import itertools
import re
import sys
from pathlib import Path

import numpy as np
import pandas as pd

from pipelines.common import COLUMN, LABELS, figure, save
from shipmc import aggregation, labels

STYLES = ("-", "--", ":", "-.")
MARKERS = ("o", "s", "^", "D")
STATS = ("metric", "n", "n_ok", "n_diverged", "n_undefined", "mean", "std", "ci_lo", "ci_hi", "p5", "p50", "p95")


def layout(swept, summary):
    """(x, hue, style, rest): the first numeric swept key other than the controller on the x axis
    (else the first categorical one, else the controller itself), the controller as colour, the
    next factor as line style, the remaining factors one figure per value."""
    others = [k for k in swept if k != "controller"]
    num = [k for k in others if pd.api.types.is_numeric_dtype(summary[k])]
    order = num + [k for k in others if k not in num]
    hue = "controller" if "controller" in swept else None
    if not order:
        return hue, None, None, []
    x = order[0]
    style = order[1] if len(order) > 1 else None
    return x, hue, style, order[2:]


def _label(key, value) -> str:
    """``ESO-BFTSM`` for a controller, ``Hs = 3 m`` for a key with a unit, ``track = circle`` else."""
    if key == "controller":
        return LABELS.get(value, value)
    name = labels.KEY_LABELS.get(key, key)
    unit = re.fullmatch(r"(.*) \[(.*)\]", name)
    return f"{unit[1]} = {value:g} {unit[2]}" if unit and isinstance(value, float | int) else f"{name} = {value}"


def _plot(ax, s, x, hue, style):
    numeric = x is not None and pd.api.types.is_numeric_dtype(s[x])
    ticks = None
    if x is not None and not numeric:
        known = list(LABELS)  # controllers in the label table's order, anything else after, sorted
        ticks = sorted(s[x].unique(), key=lambda v: (known.index(v) if v in known else len(known), str(v)))
    hues = list(dict.fromkeys(s[hue])) if hue else [None]
    styles = list(dict.fromkeys(s[style])) if style else [None]
    width = 0.6 / max(1, len(hues) * len(styles))  # dodge of the categorical points, so none hide
    for (i, h), (j, st) in itertools.product(enumerate(hues), enumerate(styles)):
        keep = np.ones(len(s), bool)
        for k, v in ((hue, h), (style, st)):
            if k:
                keep &= (s[k] == v).to_numpy()
        g = s[keep]
        if g.empty:
            continue
        colour = labels.colour(h, i) if hue else "C0"
        name = ", ".join(_label(k, v) for k, v in ((hue, h), (style, st)) if k)
        if numeric:
            g = g.sort_values(x)
            ax.plot(g[x], g["mean"], STYLES[j % 4], marker=MARKERS[j % 4], color=colour, label=name or None)
            ax.fill_between(g[x], g.ci_lo, g.ci_hi, color=colour, alpha=0.18, lw=0)
        else:
            pos = np.array([ticks.index(v) for v in g[x]]) if ticks else np.zeros(len(g))
            pos = pos + (i * len(styles) + j - (len(hues) * len(styles) - 1) / 2) * width
            # on a controller axis each point in its controller's colour
            colours = [labels.colour(v, 0) for v in g[x]] if x == "controller" else [colour] * len(g)
            for k, (p, m, lo, hi) in enumerate(zip(pos, g["mean"], g.ci_lo, g.ci_hi, strict=True)):
                ax.errorbar(
                    [p],
                    [m],
                    yerr=[[m - lo], [hi - m]],
                    fmt=MARKERS[j % 4],
                    color=colours[k],
                    capsize=2,
                    label=(name or None) if k == 0 else None,
                )
    if ticks is not None:
        ax.set_xticks(range(len(ticks)), [_label(x, t) if x == "controller" else t for t in ticks], rotation=30)
    ax.set_xlabel("" if x in (None, "controller") else labels.KEY_LABELS.get(x, x))


def figures(sweep_dir) -> list[Path]:
    d = Path(sweep_dir)
    if not (d / "summary.csv").exists() or not (d / "replicates.csv").exists():
        aggregation.aggregate(d)
    rep = pd.read_csv(d / "replicates.csv")
    summary = pd.read_csv(d / "summary.csv")
    swept = [c for c in summary.columns if c not in STATS]
    x, hue, style, rest = layout(swept, summary)
    if x is None and hue:  # a controllers-only sweep: the controllers on a categorical axis
        x, hue = "controller", None
    out = d / "figures"
    out.mkdir(exist_ok=True)
    written = []
    panels = [dict(zip(rest, v, strict=True)) for v in itertools.product(*(sorted(summary[k].unique()) for k in rest))]
    for metric, label in aggregation.TABLE_METRICS.items():
        for panel in panels:
            s = summary[summary.metric == metric]
            for k, v in panel.items():
                s = s[s[k] == v]
            if s.empty or s["mean"].isna().all():
                continue
            fig, ax = figure(COLUMN, 2.8)
            _plot(ax, s, x, hue, style)
            fixed = ", ".join(_label(k, v) for k, v in panel.items())
            ax.set(ylabel=label, title=f"mean and 95 % CI{'; ' + fixed if fixed else ''}")
            if ax.get_legend_handles_labels()[0]:
                ax.legend(loc="best")
            suffix = "".join(f"__{k}-{v}" for k, v in panel.items())
            written += save(fig, out / f"{metric}{suffix}.png")
    ok = rep[rep.status != "diverged"]
    fig, ax = figure(COLUMN, 2.8)
    for i, (name, g) in enumerate(ok.groupby("controller") if "controller" in swept else [(None, ok)]):
        ax.scatter(
            g.xte_rms_m,
            g.rudder_travel_deg,
            s=6,
            alpha=0.6,
            color=labels.colour(name, i) if name else "C0",
            label=LABELS.get(name, name) if name else None,
        )
    ax.set(xscale="log", xlabel="cross-track RMS [m]", ylabel="rudder travel [deg]", title="one point per replicate")
    if "controller" in swept:
        ax.legend(loc="best")
    return written + save(fig, out / "tradeoff.png")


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
