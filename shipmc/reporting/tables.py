"""Paper tables: the formatted tables of a sweep (``paper_tables``: a comparison, one per
headline metric, one per controller in the paper's Table 1 layout), the significance marks of
their rows (:func:`significance`) and the caption in words (:func:`caption`,
:func:`setting_in_words`); ``shipmc.reporting.typeset`` typesets them.
"""

from __future__ import annotations

import re

import numpy as np
import pandas as pd

from shipmc.base import labels
from shipmc.base.labels import KEY_LABELS
from shipmc.reporting.typeset import BEST, split_note
from shipmc.simulation.metrics import label, run_in, steady_after

DASH = "—"  #: a metric the controller does not have (no sliding variable, no ESO)
#: a difference is marked where its Benjamini-Hochberg adjusted p-value (paired.csv) is below this
ALPHA = 0.05
#: the marks of :func:`significance`: the least mean in its row (bold, :data:`BEST`), and a mean
#: more than it
WORSE = "*"


#: the track-locked part of the cross-track error is an ensemble mean, one number per cell and the
#: same in every replicate: no paired test (aggregation.PAIRED_METRICS), no marks, no CI
UNPAIRED = ("xte_locked_m",)

#: headline metrics of the paper tables, with the label and unit of their columns
TABLE_METRICS = {
    m: label(m)
    for m in (
        "xte_rms_m",
        "xte_locked_m",
        "xte_random_m",
        "xte_rms_steady_m",
        "settling_time_s",
        "s_conv_time_s",
        "rudder_max_deg",
        "rudder_travel_deg",
        "rudder_reversals",
    )
}


def setting_in_words(cfg, swept=(), controller_label: str = "") -> str:
    """What a table's numbers were computed on, in words, from a job's resolved config (a dict):
    ship and speed, sea, wind, current, track, controller, autopilot, replicates, duration, the
    scored and the steady windows; a part a swept key changes is left to the table."""

    def g(path, default=None):
        node = cfg
        for k in path.split("."):
            if not isinstance(node, dict) or k not in node:
                return default
            node = node[k]
        return node

    def free(*keys):
        return not any(k in swept or any(s.startswith(k + ".") for s in swept) for k in keys)

    def cls(path):
        return str(g(f"{path}._target_", "") or "").rsplit(".", 1)[-1]

    parts = []
    name = g("ship.name", "")
    ship = labels.ship(name) if name else ""
    if free("ship") and ship:
        plant = g("ship.model")
        plant = cls("ship.model") if isinstance(plant, dict) else labels.plant(plant)
        speed = g("ship.speed") or g("ship.U")
        parts.append(f"{ship} ({plant} plant)" + (f" at {speed:g} m/s" if free("ship.speed") and speed else ""))
    if free("waves"):
        Hs, chi = g("waves.Hs", 0.0), g("waves.chi_deg")
        if not Hs:
            parts.append("calm water")
        else:
            sea = re.sub(r"(?<=[a-z])(?=[A-Z])", "-", cls("waves.spectrum") or "wave") + " sea"
            sea += f", Hs {Hs:g} m" if free("waves.Hs") else ""
            sea += f" from {chi:g} deg" if chi is not None and free("waves.chi_deg") else ""
            parts.append(sea)
    for grp, what in (("wind", "wind"), ("current", "current")):
        sp = g(f"{grp}.speed", 0.0)
        if free(grp) and sp:
            d = g(f"{grp}.gamma_deg") if grp == "wind" else g(f"{grp}.direction_deg")
            parts.append(f"{what} {sp:g} m/s from {d:g} deg")
    if free("track") and cls("track"):
        parts.append(f"{cls('track')} track")
    if free("controller") and controller_label:
        parts.append(controller_label)
    if g("sim.mode") == "sampled" and free("sim.Ts", "sim.mode"):
        parts.append(f"{1 / g('sim.Ts'):g} Hz autopilot")
    runs, T = g("mc.runs"), g("sim.duration")
    if free("mc.runs") and runs:
        parts.append(f"{runs} replicates" + (f" of {T:g} s" if free("sim.duration") else ""))
    if T and free("sim.duration", "metrics.run_in"):
        parts.append(f"scored from t = {run_in(g('metrics.run_in'), T):g} s")
    if T and free("sim.duration", "metrics.steady_after"):
        parts.append(f"steady window t ≥ {steady_after(g('metrics.steady_after'), T):g} s")
    return "; ".join(parts)


def mean_ci(row, m: str, fmt: str) -> str:
    """Metric ``m`` of a row of ``aggregation.cell_table`` (its ``m``, ``m_ci_lo``, ``m_ci_hi``) as
    mean [lo, hi] in the format ``fmt`` (``cell`` rounds to the CI instead); n/a where it has none."""
    if not np.isfinite(row[m]):
        return "n/a"
    return f"{row[m]:{fmt}} [{row[m + '_ci_lo']:{fmt}}, {row[m + '_ci_hi']:{fmt}}]"


def cell(mean, lo, hi, n_div=0, n=0, n_undef=0) -> str:
    """A table cell, mean [lo, hi], rounded to the CI's precision (two significant digits of its
    width), with the failures (diverged) and the replicates without a value (e.g. never settled)
    when there are any: a skewed CI stays asymmetric and no digit claims more than the CI supports.
    A value most of the surviving replicates never reached (a sliding surface that converged in 1
    of 64 runs, near the run's end) is no cell's value: ``n/a`` with the count."""
    total = n + n_div + n_undef
    notes = [f"{n_div}/{total} failed"] * bool(n_div) + [f"{n_undef}/{total} never reached"] * bool(n_undef)
    failed = f" ({'; '.join(notes)})" if notes else ""
    if not np.isfinite(mean) or n_undef > n:
        return "n/a" + failed
    width = hi - lo if np.isfinite(lo) and np.isfinite(hi) else np.nan
    if np.isfinite(width) and width > 0:
        d = max(0, 1 - int(np.floor(np.log10(width))))
        return f"{mean:.{d}f} [{lo:.{d}f}, {hi:.{d}f}]" + failed
    return f"{mean:.4g}" + failed


def significance(long: pd.DataFrame, paired: pd.DataFrame, keys, label: str = "controller") -> pd.Series:
    """The marks of ``long``'s rows (one per cell, ``label`` value and metric: the ``keys`` columns,
    ``label``, ``metric`` and ``mean``): :data:`BEST` on the least mean of each metric in each cell,
    :data:`WORSE` on each other whose paired difference from it (``paired``,
    ``aggregation.paired_comparisons``: the same replicates, common random numbers) is positive at a
    Benjamini-Hochberg adjusted p-value below :data:`ALPHA`; "" where the two cannot be told apart,
    and in a cell with fewer than two means (NaN: no value) to compare."""
    keys = list(keys)
    out = pd.Series("", index=long.index)
    cols = [*keys, "metric"]
    test = {}
    for r in paired[[*cols, "A", "B", "mean_diff", "p_fdr_bh"]].itertuples(index=False) if len(paired) else ():
        test[(*r[: len(cols)], r.A, r.B)] = (r.mean_diff, r.p_fdr_bh)
    for key, g in long[np.isfinite(long["mean"])].groupby(cols, sort=False):
        if len(g) < 2:
            continue
        key = key if isinstance(key, tuple) else (key,)
        best = g["mean"].idxmin()
        out[best] = BEST
        b = g.at[best, label]
        for i, c in g[label].drop(best).items():
            d, p = test.get((*key, c, b), (np.nan, np.nan))
            if np.isnan(p):
                d, p = test.get((*key, b, c), (np.nan, np.nan))
                d = -d
            if p < ALPHA and d > 0:
                out[i] = WORSE
    return out


def marked(cell_text: str, mark: str) -> str:
    """A cell with its mark: bold (its note outside) for BEST, WORSE after the value."""
    value, note = split_note(cell_text)
    note = f" ({note})" if note else ""
    return f"{BEST}{value}{BEST}{note}" if mark == BEST else f"{value}{mark}{note}"


def paper_tables(summary: pd.DataFrame, swept, label: str = "controller", targets=None, paired=None) -> dict:
    """The paper tables, {name: (numeric, formatted)}.  A comparison (the controller the only
    swept key) is one table, ``comparison``: rows the headline metrics, columns the controllers.
    Otherwise one table per headline metric: rows the other swept values, columns the
    controllers (or the single run), and one per controller with the metrics as its columns
    (:func:`per_controller`).  ``numeric`` has one row per cell (the swept values, metric,
    mean, ci_lo, ci_hi, median, n, n_diverged, n_undefined); ``formatted`` holds the cells, mean
    [95 % CI] with the failure count, :data:`DASH` where a controller has no such metric,
    the controllers in the one order under their labels (``targets``: {key: _target_}, for a
    plug-in's own label); with ``paired`` (``aggregation.paired_comparisons``) the cells of the
    tables whose columns are the controllers carry the marks of :func:`significance`."""
    cols = label if label in swept else None
    rows = [k for k in swept if k != label]
    s = summary[summary.metric.isin(list(TABLE_METRICS))].copy()
    if s.empty:
        return {}
    s["cell"] = [cell(*a) for a in zip(s["mean"], s.ci_lo, s.ci_hi, s.n_diverged, s.n, s.n_undefined)]
    s["marked"] = s["cell"]
    if cols and paired is not None and len(paired):
        # an n/a cell is no one's best; an unpaired metric is not tested
        valued = s.assign(mean=s["mean"].where((s.n_undefined <= s.n) & ~s.metric.isin(UNPAIRED)))
        s["marked"] = [marked(c, k) for c, k in zip(s.cell, significance(valued, paired, rows, cols))]
    stats = ["mean", "ci_lo", "ci_hi", "p50", "n", "n_diverged", "n_undefined"]
    numeric = s[[*swept, "metric", *stats]].rename(columns={"p50": "median"}).reset_index(drop=True)
    order = labels.order(s[cols]) if cols else []

    def named(t):
        t = t.reindex(columns=order).fillna(DASH)
        t.columns = [labels.label(c, (targets or {}).get(c)) for c in t.columns]
        return t

    if cols and not rows:
        t = s.pivot(index="metric", columns=cols, values="marked")
        t = named(t.reindex([m for m in TABLE_METRICS if m in t.index]))
        t.index = pd.Index([TABLE_METRICS[m] for m in t.index], name="metric")
        return {"comparison": (numeric, t)}
    out = {}
    for metric in TABLE_METRICS:
        g = s[s.metric == metric]
        if g.empty:
            continue
        if cols:
            t = named(g.pivot_table(index=rows, columns=cols, values="marked", aggfunc="first", sort=False))
        elif rows:
            t = g.set_index(rows)[["cell"]].rename(columns={"cell": TABLE_METRICS[metric]})
        else:
            t = g[["cell"]].rename(columns={"cell": TABLE_METRICS[metric]})
        t.columns.name = None
        t.index.names = [KEY_LABELS.get(k, k) for k in t.index.names]
        out[metric] = (numeric[numeric.metric == metric].drop(columns="metric").reset_index(drop=True), t)
    out.update(per_controller(s, numeric, rows, cols, order))
    return out


#: the name of a paper-style table: one controller's headline metrics over the swept values
PER_CONTROLLER = "paper"


def per_controller(s: pd.DataFrame, numeric: pd.DataFrame, rows, cols, order) -> dict:
    """The paper's Table 1 layout, one table per controller (``paper_<key>``; ``paper`` for a
    sweep of one controller): rows the other swept values (wave heights, say), columns the
    headline metrics; {} where nothing but the controller is swept."""
    if not rows:
        return {}
    out = {}
    for c in order or [None]:
        g, num = (s, numeric) if c is None else (s[s[cols] == c], numeric[numeric[cols] == c])
        t = g.pivot_table(index=rows, columns="metric", values="cell", aggfunc="first", sort=False)
        t = t.reindex(columns=[m for m in TABLE_METRICS if m in t.columns]).fillna(DASH)
        t.columns = [TABLE_METRICS[m] for m in t.columns]
        t.columns.name = None
        t.index.names = [KEY_LABELS.get(k, k) for k in t.index.names]
        out[PER_CONTROLLER if c is None else f"{PER_CONTROLLER}_{c}"] = (num.reset_index(drop=True), t)
    return out


def controller_names(keys, targets=None) -> pd.DataFrame:
    """key, label and colour of each controller in ``keys``, in the one order (``labels``)."""
    targets = targets or {}
    palette = labels.colours(keys, targets)
    return pd.DataFrame(
        {
            "controller": list(palette),
            "label": [labels.label(k, targets.get(k)) for k in palette],
            "colour": list(palette.values()),
        }
    )


def caption(name: str, rep: pd.DataFrame, confidence: float, marked: bool = False) -> tuple[str, str]:
    """Table ``name``'s caption in words and its notes, for the replicates ``rep``
    (``aggregation.collect``'s, with its attrs): the caption, two sentences, what it shows and the
    setting; the notes, under the table, how failures count, what a 0 or a dash means and the marks
    (``marked``: the table has those of :func:`significance`)."""
    swept = rep.attrs["swept"]
    what = "Controllers compared" if name == "comparison" else TABLE_METRICS.get(name)
    if name.startswith(PER_CONTROLLER):  # one controller's headline metrics (the paper's Table 1)
        key = name.removeprefix(PER_CONTROLLER).lstrip("_")
        who = labels.label(key, rep.attrs.get("targets", {}).get(key)) + ": the" if key else "The"
        what = f"{who} headline metrics"
    notes = "k/n failed: replicates that diverged, left out"
    notes += f"; {DASH}: the controller has no such quantity" if "controller" in swept else ""
    if name in ("xte_locked_m", "xte_random_m", "comparison") or name.startswith(PER_CONTROLLER):
        notes += (
            "; track-locked: RMS of the replicates' mean error at each instant, what the track and the sea's "
            "mean drift do to all alike (one number per cell, no CI, unmarked; its square is high by about "
            "random²/n); random: RMS of each one's error about that mean; locked² + random² is about the "
            "mean square cross-track error"
        )
    bands = {"settling_time_s": ("|dy|", "xte_band", "m"), "s_conv_time_s": ("|s|", "s_band", "rad")}
    for metric in bands if name.startswith(PER_CONTROLLER) else [name]:
        if metric not in bands:
            continue
        # a start-up response: 0 is a value (the start was inside the band), not a gap
        what_, key_, unit = bands[metric]
        size = (rep.attrs["config"].get("metrics") or {}).get(key_)
        band = f" of {size:g} {unit}" if size is not None else ""
        notes += f"; {TABLE_METRICS[metric].split(' [')[0]} 0: {what_} never left its band{band}"
    if marked and not name.startswith(PER_CONTROLLER) and name not in UNPAIRED:
        notes += (
            "; bold: the least in its row; an asterisk: more than it on the same replicates (Wilcoxon, "
            f"Benjamini-Hochberg FDR < {ALPHA}, paired.csv); unmarked: not told apart from it"
        )
    target = (rep.attrs["config"].get("controller") or {}).get("_target_")
    # the controller every job ran: its key's label, or its class's (the key is the class name then)
    key = (
        rep.attrs.get("constant", {}).get("controller")
        or rep.attrs.get("choices", {}).get("controller")
        or str(target or "").rsplit(".", 1)[-1]
    )
    setting = setting_in_words(rep.attrs["config"], swept, labels.label(key, target))
    what = f"{what}: mean [{confidence:.0%} CI] over the replicates that did not diverge."
    return f"{what} {setting[:1].upper()}{setting[1:]}.", f"Notes: {notes}."
