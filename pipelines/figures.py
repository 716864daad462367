"""Paper-style figures from any sweep folder: python -m pipelines.figures DIR.

For each headline metric, the metric against the swept parameter at column width (3.5 in): colour =
controller (its label and colour from the sweep's controllers.csv: the comparison recordings'),
line style = a second swept factor, a categorical axis for a categorical factor (a
controllers-only sweep: one point per controller, in the one order of ``shipmc.base.labels``), the 95 %
bootstrap CI on every point (a band on a numeric axis, error bars on a categorical one), and one
figure per value of any further factor (``<metric>__<key>-<value>.png``).  A cell where replicates
diverged carries a cross and ``k/n failed``, one where replicates never reached a value (a
settling time) ``k/n never reached`` (at the bottom of the axis if no replicate has a value), and a
cell whose mean stands on fewer than half its replicates is a hollow point out of the line; the
y axis is logarithmic where the values span more than a decade; a metric with the same value in
every cell gets no figure, a printed line instead.  Also a rudder-wear vs tracking-error trade-off
scatter (one point per replicate).  PNG (300 dpi) and PDF (TrueType fonts) into DIR/figures/.
Aggregates the folder first if needed.
"""

from __future__ import annotations

import itertools
import numbers
import re
import sys
from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib import colormaps

from pipelines.args import ArgumentParser
from pipelines.common import COLUMN, LABELS, figure, plain_log_ticks, save
from shipmc.base import labels
from shipmc.reporting import aggregation
from shipmc.storage import files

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


def _label(key, value, names=None) -> str:
    """``ESO-BFTSM`` for a controller, ``Hs = 3 m`` for a key with a unit, ``track = circle`` else."""
    if key == "controller":
        return (names or {}).get(value, (LABELS.get(value, value), ""))[0]
    name = labels.KEY_LABELS.get(key, key)
    unit = re.fullmatch(r"(.*) \[(.*)\]", name)
    numeric = isinstance(value, numbers.Real) and not isinstance(value, bool)  # numpy's scalars too
    return f"{unit[1]} = {value:g} {unit[2]}" if unit and numeric else f"{name} = {value}"


def _colour(key, i, names=None) -> str:
    return (names or {}).get(key, ("", labels.colour(key, i)))[1] or labels.colour(key, i)


#: values spanning more than this ratio go on a log axis
DECADE = 10.0


def _log_axis(s) -> bool:
    v = s[["mean", "ci_lo", "ci_hi"]].to_numpy(float)
    v = v[np.isfinite(v)]
    return v.size > 1 and (v > 0).all() and v.max() / v.min() > DECADE


def _failures(ax, pos, g, colour):
    """The tables' notes at each cell, in the point's colour: a cross and ``k/n failed`` where
    replicates diverged, ``k/n never reached`` where replicates have no value (a settling that never
    came), both at the axis' bottom if no replicate has a value (no mean to put them at)."""
    total = g.n + g.n_diverged + g.n_undefined
    for p, m, k, u, n in zip(pos, g["mean"], g.n_diverged, g.n_undefined, total, strict=True):
        notes = [f"{int(k)}/{int(n)} failed"] * (k > 0) + [f"{int(u)}/{int(n)} never reached"] * (u > 0)
        if not notes:
            continue
        y, tr = (m, ax.transData) if np.isfinite(m) else (0.04, ax.get_xaxis_transform())
        if k > 0:
            ax.plot([p], [y], "x", color=colour, ms=6, mew=1.2, transform=tr)
        # no value: upright from the axis' bottom, so that neighbouring cells' notes do not overlap;
        # a note in the right half reads leftwards, so that it stays inside the axes
        up, right = not np.isfinite(m), len(pos) > 1 and p > (np.min(pos) + np.max(pos)) / 2
        note = ax.annotate(
            ", ".join(notes) + (", no value" if up and k + u < n else ""),
            (p, y),
            xycoords=tr,
            xytext=(2, 3) if up else ((-4, 3) if right else (4, 3)),
            textcoords="offset points",
            fontsize=6,
            color=colour,
            rotation=90 if up else 0,
            va="bottom",
            ha="right" if right and not up else "left",
        )
        note.set_in_layout(False)  # the notes never squeeze the axes' labels out of the figure


def _apart(ax) -> None:
    """The level notes of ``ax`` (:func:`_failures`) moved down, each in turn, until it overlaps
    none before it: two cells' notes at one height in the same half read into each other."""
    from matplotlib.text import Annotation

    fig = ax.figure
    renderer = fig.canvas.get_renderer()
    placed = []
    for note in [t for t in ax.texts if isinstance(t, Annotation) and t.get_rotation() == 0]:
        for _ in range(len(placed)):
            box = note.get_window_extent(renderer)
            hit = next((p for p in placed if box.overlaps(p)), None)
            if hit is None:
                break
            dx, dy = note.xyann  # [points]: below the note it hit, a point apart
            note.xyann = (dx, dy - (box.y1 - hit.y0) * 72.0 / fig.dpi - 1.0)
        placed.append(note.get_window_extent(renderer))


def _mostly_lost(g) -> np.ndarray:
    """Cells whose mean stands on fewer than half of their replicates (the others diverged or never
    reached a value): drawn as a hollow point, out of the line, since the survivors' mean is not
    the cell's trend."""
    return (g.n < 0.5 * (g.n + g.n_diverged + g.n_undefined)).to_numpy()


def _plot(ax, s, x, hue, style, names=None):
    numeric = x is not None and pd.api.types.is_numeric_dtype(s[x])
    ticks = None
    if x is not None and not numeric:
        ticks = labels.order(s[x]) if x == "controller" else sorted(s[x].unique(), key=str)
    hues = labels.order(s[hue]) if hue else [None]
    styles = list(dict.fromkeys(s[style])) if style else [None]
    width = 0.6 / max(1, len(hues) * len(styles))  # dodge of the categorical points, so none hide
    if _log_axis(s):
        ax.set_yscale("log")
        plain_log_ticks(ax.yaxis)
    for (i, h), (j, st) in itertools.product(enumerate(hues), enumerate(styles)):
        keep = np.ones(len(s), bool)
        for k, v in ((hue, h), (style, st)):
            if k:
                keep &= (s[k] == v).to_numpy()
        g = s[keep]
        if g.empty:
            continue
        colour = _colour(h, i, names) if hue else "C0"
        name = ", ".join(_label(k, v, names) for k, v in ((hue, h), (style, st)) if k)
        if numeric:
            g = g.sort_values(x)
            lost = _mostly_lost(g)
            line = g["mean"].where(~lost)  # a gap where a cell lost most replicates
            ax.plot(g[x], line, STYLES[j % 4], marker=MARKERS[j % 4], color=colour, label=name or None)
            ax.plot(g[x][lost], g["mean"][lost], MARKERS[j % 4], mfc="none", color=colour)
            ax.fill_between(g[x], g.ci_lo.where(~lost), g.ci_hi.where(~lost), color=colour, alpha=0.18, lw=0)
            _failures(ax, g[x].to_numpy(), g, colour)
            continue
        pos = np.array([ticks.index(v) for v in g[x]]) if ticks else np.zeros(len(g))
        pos = pos + (i * len(styles) + j - (len(hues) * len(styles) - 1) / 2) * width
        # on a controller axis each point in its controller's colour
        colours = [_colour(v, ticks.index(v), names) for v in g[x]] if x == "controller" else [colour] * len(g)
        for k, (p, m, lo, hi) in enumerate(zip(pos, g["mean"], g.ci_lo, g.ci_hi, strict=True)):
            if not np.isfinite(m):
                continue
            ax.errorbar(
                [p],
                [m],
                yerr=[[m - lo], [hi - m]],
                fmt=MARKERS[j % 4],
                color=colours[k],
                capsize=2,
                label=(name or None) if k == 0 else None,
            )
        for k in range(len(g)):
            _failures(ax, pos[k : k + 1], g.iloc[k : k + 1], colours[k])
    if ticks is not None:
        names_of = [_label(x, t, names) if x == "controller" else t for t in ticks]
        ax.set_xticks(range(len(ticks)), names_of, rotation=30, ha="right")
    ax.set_xlabel("" if x in (None, "controller") else labels.KEY_LABELS.get(x, x))


def figures(sweep_dir) -> list[Path]:
    d = Path(sweep_dir)
    if not (d / files.SUMMARY).exists() or not (d / files.REPLICATES).exists():
        aggregation.aggregate(d)
    rep = pd.read_csv(d / files.REPLICATES)
    summary = pd.read_csv(d / files.SUMMARY)
    f = d / files.CONTROLLERS
    names = {r.controller: (r.label, r.colour) for r in pd.read_csv(f).itertuples()} if f.exists() else {}
    swept = [c for c in summary.columns if c not in STATS]
    x, hue, style, rest = layout(swept, summary)
    if x is None and hue:  # a controllers-only sweep: the controllers on a categorical axis
        x, hue = "controller", None
    out = d / files.FIGURES
    out.mkdir(exist_ok=True)
    written = []
    panels = [dict(zip(rest, v, strict=True)) for v in itertools.product(*(sorted(summary[k].unique()) for k in rest))]
    for metric, label in aggregation.TABLE_METRICS.items():
        m = summary[summary.metric == metric]
        values = m["mean"].dropna()
        if values.empty:
            if len(m):
                print(f"{metric}: no value in any cell (never reached, or every replicate failed), no figure")
            continue
        if _mostly_lost(m[m["mean"].notna()]).all():  # every value stands on a few replicates
            print(f"{metric}: most replicates failed or never reached it in every cell with a value, no figure")
            continue
        # one value everywhere and nothing to mark: a line, not a figure
        if values.nunique() == 1 and not ((m.n_diverged > 0) | (m.n_undefined > 0) | m["mean"].isna()).any():
            print(f"{metric}: {values.iloc[0]:g} in every cell, no figure")
            continue
        for panel in panels:
            s = m
            for k, v in panel.items():
                s = s[s[k] == v]
            if s.empty:
                continue
            fig, ax = figure(COLUMN, 2.8)
            _plot(ax, s, x, hue, style, names)
            ax.set_ylabel(label)
            if panel:  # the values this figure holds fixed; what it shows is in its axes
                ax.set_title(", ".join(_label(k, v, names) for k, v in panel.items()))
            if ax.get_legend_handles_labels()[0] and x != "controller":
                ax.legend(loc="best")
            suffix = "".join(f"__{k}-{v}" for k, v in panel.items())
            fig.tight_layout()
            _apart(ax)  # where the layout has put the notes
            written += save(fig, out / f"{metric}{suffix}.png", tight=False)
    return written + tradeoff(rep[rep.status != "diverged"], swept, x, names, out)


def tradeoff(ok: pd.DataFrame, swept, x, names, out: Path) -> list[Path]:
    """Rudder travel against cross-track RMS, one point per replicate that did not diverge: coloured
    by controller where the controllers are swept, else by the x axis's swept value (a sequential
    colour per value, each in the legend)."""
    fig, ax = figure(COLUMN, 2.8)
    if "controller" in swept:
        key, values = "controller", labels.order(ok.controller)
        colours = [_colour(v, i, names) for i, v in enumerate(values)]
    elif x is not None:
        key, values = x, sorted(ok[x].unique())
        colours = [colormaps["viridis"](i / max(len(values) - 1, 1)) for i in range(len(values))]
    else:
        key, values, colours = None, [None], ["C0"]
    for v, c in zip(values, colours, strict=True):
        g = ok if key is None else ok[ok[key] == v]
        label = _label(key, v, names) if key else None
        ax.scatter(g.xte_rms_m, g.rudder_travel_deg, s=6, alpha=0.7, color=c, label=label)
    ax.set(xscale="log", xlabel="cross-track RMS [m] (one point per replicate)", ylabel="rudder travel [deg]")
    plain_log_ticks(ax.xaxis)
    if key is not None:
        ax.legend(loc="best", fontsize="x-small", markerscale=2)
    return save(fig, out / "tradeoff.png")


def main(argv=None):
    p = ArgumentParser(description=__doc__.splitlines()[0])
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
