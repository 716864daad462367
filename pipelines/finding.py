"""The comparison's finding (``pipelines.compare``'s ``finding.md``): first as data, then in words.

The data: :func:`verdicts`, ESO-BFTSM against each other controller per metric and cell (better,
worse, no difference at Benjamini-Hochberg FDR < ``ALPHA`` on the paired replicates, n/a), with the
mean difference and whether it exceeds the search-to-search spread of ``pipelines.searches``
(written as ``verdicts.csv``); :func:`best_per_cell`, the least-mean controller of each cell and
metric among those with no failure and the ones it is not significantly ahead of (``best.csv``);
:func:`at_equal_wear`, the held-out fronts compared at the same rudder travel.  :func:`render`
writes them as the finding's sentences, so that a reader (or a script) can check every sentence
against a row.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.stats import kendalltau

from pipelines.common import LABELS
from pipelines.tune import ROOT, SETTINGS_FILE
from shipmc.environment import hydro
from shipmc.reporting.tables import ALPHA
from shipmc.running import api

#: the metrics the finding answers the paper's claim on: {metric: what it measures}
ASPECTS = {"xte_rms_m": "tracking (cross-track RMS)", "rudder_travel_deg": "wear (rudder travel)"}
UNITS = {"xte_rms_m": "m", "rudder_travel_deg": "deg"}
PAPER = "eso_bftsm"  #: the paper's controller, whose claim the finding retests


def lab(c: str) -> str:
    return LABELS.get(c, c)


def verdict(paired: pd.DataFrame, a: str, b: str, metric: str, cell: str) -> str:
    """'better', 'worse' or 'no difference' of a against b in one cell (lower is better)."""
    p = paired[(paired.cell == cell) & (paired.metric == metric)]
    row = p[(p.A == a) & (p.B == b)]
    sign = 1.0
    if row.empty:
        row, sign = p[(p.A == b) & (p.B == a)], -1.0
    if row.empty or not np.isfinite(row.p_fdr_bh.iloc[0]):
        return "n/a"
    if row.p_fdr_bh.iloc[0] >= ALPHA:
        return "no difference"
    return "better" if sign * row.mean_diff.iloc[0] < 0 else "worse"


def at_equal_wear(fronts: pd.DataFrame, a: str, b: str):
    """Cross-track RMS of a and b at the same rudder travel, from the held-out fronts: at each of a's
    front points inside b's travel range, b's front interpolated (log xte, linear in travel); the
    share of those points where a tracks better by more than both CIs' half-widths, where worse."""
    fa = fronts[(fronts.controller == a) & (fronts.n_diverged == 0)].sort_values("rudder_travel_deg")
    fb = fronts[(fronts.controller == b) & (fronts.n_diverged == 0)].sort_values("rudder_travel_deg")
    if len(fa) == 0 or len(fb) < 2:
        return None
    lo, hi = fb.rudder_travel_deg.min(), fb.rudder_travel_deg.max()
    inside = fa[(fa.rudder_travel_deg >= lo) & (fa.rudder_travel_deg <= hi)]
    if inside.empty:
        return None
    xb = np.exp(np.interp(inside.rudder_travel_deg, fb.rudder_travel_deg, np.log(fb.xte_rms_m)))
    hb = np.interp(inside.rudder_travel_deg, fb.rudder_travel_deg, (fb.xte_rms_m_ci_hi - fb.xte_rms_m_ci_lo) / 2)
    ha = (inside.xte_rms_m_ci_hi - inside.xte_rms_m_ci_lo) / 2
    d = inside.xte_rms_m.to_numpy() - xb
    margin = (ha + hb).to_numpy()
    return dict(
        n=len(inside),
        travel=(float(inside.rudder_travel_deg.min()), float(inside.rudder_travel_deg.max())),
        better=int((d < -margin).sum()),
        worse=int((d > margin).sum()),
        ratio=float(np.median(inside.xte_rms_m.to_numpy() / xb)),
    )


def spread_limits(spread: pd.DataFrame | None) -> pd.DataFrame | None:
    """{controller: search-to-search range of each metric} (``spread.csv``'s spread rows)."""
    return None if spread is None else spread[spread.row == "spread"].set_index("controller")


def verdicts(table, paired, ctrls, spread=None) -> pd.DataFrame:
    """One row per other controller, metric of ``ASPECTS`` and cell: ESO-BFTSM's verdict against it
    (:func:`verdict`), the difference of the cell means (ESO-BFTSM minus the other) and, where the
    search spread is measured, the larger of the two controllers' ranges over the searches and
    whether the difference exceeds it.  The spread is measured on the tuning problem; off it a
    difference below it is still a property of one search, one above it not yet proven otherwise."""
    names = list(dict.fromkeys(table.cell))
    rng = spread_limits(spread)
    means = table.set_index(["cell", "controller"])
    rows = []
    for other in (c for c in ctrls if c != PAPER):
        for metric in ASPECTS:
            limit = np.nan
            if rng is not None and PAPER in rng.index and other in rng.index:
                limit = float(max(rng.loc[PAPER, metric], rng.loc[other, metric]))
            for cell in names:
                diff = float(means.loc[(cell, PAPER), metric] - means.loc[(cell, other), metric])
                rows.append(
                    dict(
                        A=PAPER,
                        B=other,
                        metric=metric,
                        cell=cell,
                        verdict=verdict(paired, PAPER, other, metric, cell),
                        mean_diff=diff,
                        search_spread=limit,
                        beyond_spread=bool(abs(diff) > limit) if np.isfinite(limit) else pd.NA,
                    )
                )
    return pd.DataFrame(rows)


def best_per_cell(table, paired) -> pd.DataFrame:
    """Per cell and metric of ``ASPECTS``: the controller with the least mean among those with no
    failure in the cell, its mean, the controllers it is not significantly ahead of (';'-joined) and
    the ones that failed there (``key k/n``, ';'-joined); ``best`` empty where every one failed."""
    rows = []
    for c in dict.fromkeys(table.cell):
        t = table[(table.cell == c) & (table.n_diverged == 0)]
        failed = table[(table.cell == c) & (table.n_diverged > 0)]
        gone = ";".join(f"{r.controller} {r.n_diverged}/{r.n}" for _, r in failed.iterrows())
        for metric in ASPECTS:
            if t.empty:
                rows.append(dict(cell=c, metric=metric, best="", value=np.nan, not_ahead_of="", failed=gone))
                continue
            best = t.loc[t[metric].idxmin(), "controller"]
            tied = [o for o in t.controller if o != best and verdict(paired, best, o, metric, c) != "better"]
            rows.append(
                dict(
                    cell=c,
                    metric=metric,
                    best=best,
                    value=float(t[metric].min()),
                    not_ahead_of=";".join(tied),
                    failed=gone,
                )
            )
    return pd.DataFrame(rows)


def in_short(v: pd.DataFrame, fronts, table, names, problem: str = "on the default sea") -> str:
    """The plain answer from the verdicts: per other controller and aspect, yes (better in most
    cells, worse in none), no (worse in more cells than better) or it depends; the share of the
    stated differences beyond the search spread; then where ESO-BFTSM fails.  ``problem``: where
    the held-out fronts were measured (the tuning's problem)."""
    out = []
    for metric, what in (("xte_rms_m", "tracks better"), ("rudder_travel_deg", "wears less")):
        words = []
        for other, g in v[v.metric == metric].groupby("B", sort=False):
            b, w = int((g.verdict == "better").sum()), int((g.verdict == "worse").sum())
            word = "yes" if b > len(names) / 2 and w == 0 else "no" if w > b else "it depends on the cell"
            words.append(f"than {lab(other)}: {word} ({b} better, {w} worse of {len(names)})")
        out.append(f"ESO-BFTSM {what} " + "; ".join(words))
    eq = []
    for other in dict.fromkeys(v.B):
        e = at_equal_wear(fronts, PAPER, other)
        if e is not None:
            eq.append(f"{lab(other)} {e['ratio']:.2f}")
    if eq:
        out.append(f"at equal wear {problem} its cross-track RMS is, as a median ratio, " + ", ".join(eq))
    stated = v[v.verdict.isin(["better", "worse"])]
    if len(stated) and stated.beyond_spread.notna().all():
        k = int(stated.beyond_spread.astype(bool).sum())
        out.append(f"of the {len(stated)} differences stated, {k} exceed the search-to-search spread")
    failed = table[(table.controller == PAPER) & (table.n_diverged > 0)]
    others = table[(table.controller != PAPER) & (table.n_diverged > 0)]
    if len(failed):
        where = ", ".join(f"{int(r.n_diverged)}/{int(r.n)} in {r.cell}" for _, r in failed.iterrows())
        out.append(f"and it diverges where {'no other does' if others.empty else 'others do too'}: {where}")
    return "; ".join(out) + "."


def against(v: pd.DataFrame, fronts, other: str, names) -> str:
    """ESO-BFTSM against ``other``: its verdicts counted per aspect, then at equal wear."""
    parts = []
    for metric, what in ASPECTS.items():
        g = v[(v.B == other) & (v.metric == metric)]
        counts = {w: list(g.cell[g.verdict == w]) for w in ("better", "worse", "no difference", "n/a")}
        s = (
            f"{what}: better in {len(counts['better'])}, worse in {len(counts['worse'])}, no difference in "
            f"{len(counts['no difference'])} of {len(names)} cells"
        )
        if counts["better"] and counts["worse"]:
            s += f" (worse in: {'; '.join(counts['worse'])})"
        stated = g[g.verdict.isin(["better", "worse"])]
        if len(stated) and stated.beyond_spread.notna().all():
            within = list(stated.cell[~stated.beyond_spread.astype(bool)])
            limit = float(stated.search_spread.iloc[0])
            s += f"; {len(within)} of the {len(stated)} stated within the search spread ({limit:.3g} {UNITS[metric]})"
            s += f": {'; '.join(within)}" if within and len(within) < len(stated) else ""
        if counts["n/a"]:
            s += f"; {len(counts['n/a'])} without enough surviving pairs"
        parts.append(s)
    eq = at_equal_wear(fronts, PAPER, other)
    if eq is None:
        parts.append("at equal wear: the held-out fronts do not overlap in rudder travel")
    else:
        parts.append(
            f"at equal wear (held-out fronts, {eq['n']} ESO-BFTSM points between {eq['travel'][0]:.0f} and "
            f"{eq['travel'][1]:.0f} deg): better at {eq['better']}, worse at {eq['worse']} beyond both CIs, "
            f"median cross-track ratio {eq['ratio']:.2f}"
        )
    return f"- **against {lab(other)}**: " + "; ".join(parts) + "."


def best_lines(best: pd.DataFrame) -> list[str]:
    """The best tracker and the least wear per cell, from :func:`best_per_cell`."""
    lines = []
    for c, g in best.groupby("cell", sort=False):
        if (g.best == "").all():
            lines.append(f"- {c}: every controller failed at least once")
            continue
        parts = []
        for _, r in g.iterrows():
            what = "tracks best" if r.metric == "xte_rms_m" else "wears least"
            tied = [t for t in r.not_ahead_of.split(";") if t]
            parts.append(
                f"{lab(r.best)} {what} ({r.value:.3g})"
                + (f", not significantly ahead of {', '.join(map(lab, tied))}" if tied else ", ahead")
            )
        failed = [f.rsplit(" ", 1) for f in g.failed.iloc[0].split(";") if f]
        tail = "; failed: " + ", ".join(f"{lab(k)} {n}" for k, n in failed)
        lines.append(f"- {c}: " + "; ".join(parts) + (tail if failed else ""))
    return lines


def over_envelope(args) -> bool:
    """Whether the comparison's tuning was over the envelope (its settings.json says so)."""
    settings = args.fronts.parent / SETTINGS_FILE
    return settings.is_file() and bool(json.loads(settings.read_text()).get("envelope", False))


def render(table, paired, fronts, ctrls, args, default_cell: str) -> tuple[str, pd.DataFrame, pd.DataFrame]:
    """(finding.md's text, the verdicts, the best per cell) of a comparison."""
    names = list(dict.fromkeys(table.cell))
    cmd, tuning_md = "python -m pipelines.compare", "results/tune/tuning.md"
    if args.tuning != "physical":
        out = args.out.resolve()
        out = out.relative_to(ROOT) if out.is_relative_to(ROOT) else out
        cmd, tuning_md = f"{cmd} --tuning {args.tuning} --out {out}", f"results/tune/{args.tuning}/tuning.md"
    cmd += "".join(f" --geometry '{g}'" for g in args.geometry)
    if args.beside is not None:
        cmd += f" --beside {args.beside}"
    cmd += "".join(f" {o}" for o in args.overrides)
    spread = searches_spread(args)
    lines = [
        f"# The fair comparison (generated by `{cmd}`)",
        "",
        f"Every controller tuned alike by `python -m pipelines.tune` ({tuning_md}: the same "
        f"NSGA-II budget, objective, training seeds and selection rule), then run here on {args.runs} replicates "
        "of mc.seed=0 per cell, seeds the tuning never saw; common random numbers. A difference is stated "
        f"where its Benjamini-Hochberg adjusted Wilcoxon p-value is below {ALPHA} (paired.csv); failures "
        "(diverged replicates) are counted, never averaged. Every verdict below is a row of verdicts.csv, "
        "every best tracker one of best.csv.",
        "",
        search_note(spread, table, spread_path(args.tuning).relative_to(ROOT), default_cell),
        "",
        floor_note(args.overrides),
        "",
    ]
    fails = table.groupby("controller", sort=False).apply(lambda g: (int(g.n_diverged.sum()), int(g.n.sum())))
    lines.append(
        "Failures over all cells: "
        + ", ".join(f"{lab(c)} {k}/{n}" for c, (k, n) in fails.items())
        + "; cells with any failure: "
        + ", ".join(f"{lab(c)} {int((table[table.controller == c].n_diverged > 0).sum())}/{len(names)}" for c in ctrls)
        + "."
    )
    lines += ["", split_note(table), ""]
    best = best_per_cell(table, paired)
    if PAPER not in ctrls:
        lines.append(
            "ESO-BFTSM has no tuned preset in this tuning (none written, or no feasible trial): "
            "the paper's claim cannot be retested here."
        )
        return "\n".join(lines) + "\n", pd.DataFrame(), best
    v = verdicts(table, paired, ctrls, spread)
    lines += ["## Does the paper's ESO-BFTSM beat the others when all are tuned alike?", ""]
    problem = "over the envelope (its held-out fronts)" if over_envelope(args) else "on the default sea"
    lines += ["In short: " + in_short(v, fronts, table, names, problem), ""]
    lines += [against(v, fronts, other, names) for other in dict.fromkeys(v.B)]
    lines += ["", "## The best tracker per cell", ""]
    lines.append(
        "Least mean cross-track RMS among the controllers with no failure in the cell; 'ahead' where it "
        f"beats every other such controller at FDR < {ALPHA}, else the ones it does not beat. "
        "Least rudder travel likewise."
    )
    lines += ["", *best_lines(best), "", "Every cell with CIs: table.md; every pair: paired.csv."]
    return "\n".join(lines) + "\n", v, best


def floor_note(overrides=()) -> str:
    """How to read the 45-deg cell: with the box's closed forms its wave response is the encounter
    floor's; the hull data need none (on the problem of the comparison's ``overrides``)."""
    cfg = api.compose(list(overrides))
    if hydro.resolve(cfg.waves.sea.hydro, cfg.ship.hydro) == "box":
        return (
            "Read the direction sweep with #26 in mind: at 45 deg (following and stern-quartering seas) the sea's "
            "encounter-frequency floor still sets the wave response (docs/model.md), so those cells say little "
            "about the controllers."
        )
    return (
        "The sea's wave response comes from the hull's data (waves.sea.hydro, docs/model.md), which need no "
        "encounter-frequency floor: the 45-deg cell (following and stern-quartering seas) is as physical as the others."
    )


def spread_path(tuning: str) -> Path:
    """Where ``pipelines.searches`` puts the search spread of a tuning (results/tune/[NAME/]searches/)."""
    return ROOT / "results" / "tune" / ("" if tuning == "physical" else tuning) / "searches" / "spread.csv"


def searches_spread(args) -> pd.DataFrame | None:
    """The search spread of the comparison's tuning (``pipelines.searches``), if measured."""
    path = spread_path(args.tuning)
    return pd.read_csv(path) if path.is_file() else None


def search_note(spread: pd.DataFrame | None, table: pd.DataFrame, where: Path, default_cell: str) -> str:
    """How far the tuned points move from one search to the next (``pipelines.searches``), and which
    differences on the default sea are smaller than that: a property of one search."""
    if spread is None:
        return (
            "The tuned points come from one search of 128 trials per controller; how far a second search "
            "would move them is not measured here (`python -m pipelines.searches` measures it): read "
            "differences of a few tenths of a metre between tuned points with that in mind."
        )
    rng = spread[spread.row == "spread"].set_index("controller")
    n = int(rng.search_seed.iloc[0])
    parts = [f"{lab(c)} {r.xte_rms_m:.2f} m / {r.rudder_travel_deg:.0f} deg" for c, r in rng.iterrows()]
    default = table[table.cell == default_cell].set_index("controller").xte_rms_m
    ctrls = [c for c in default.index if c in rng.index]
    within = [
        f"{lab(a)}-{lab(b)} ({abs(default[a] - default[b]):.2f} m)"
        for i, a in enumerate(ctrls)
        for b in ctrls[i + 1 :]
        if abs(default[a] - default[b]) < max(rng.xte_rms_m[a], rng.xte_rms_m[b])
    ]
    return (
        f"Search to search (`python -m pipelines.searches`: {n} NSGA-II searches per controller, only the "
        "sampler's seed changed, each tuned point held out on the same 128 replicates; "
        f"{where}), the tuned points' cross-track RMS and rudder travel range over "
        + "; ".join(parts)
        + ". On the default sea these differences between tuned controllers are smaller than the larger "
        "of the two controllers' ranges, so a property of one search rather than of the controllers: "
        + (", ".join(within) if within else "none")
        + "."
    )


def pair_verdicts(paired: pd.DataFrame, ctrls, cells) -> pd.DataFrame:
    """Every controller pair (in ``ctrls``' order) per cell of ``cells`` and metric of ``ASPECTS``:
    the first's :func:`verdict` against the second."""
    rows = [
        dict(cell=c, metric=m, A=a, B=b, verdict=verdict(paired, a, b, m, c))
        for c in cells
        for m in ASPECTS
        for i, a in enumerate(ctrls)
        for b in ctrls[i + 1 :]
    ]
    return pd.DataFrame(rows, columns=["cell", "metric", "A", "B", "verdict"])


def ranking(table: pd.DataFrame, cell: str, metric: str) -> list[str]:
    """The controllers with no failure in ``cell``, least mean ``metric`` first."""
    t = table[(table.cell == cell) & (table.n_diverged == 0)]
    return list(t.sort_values(metric).controller)


def beside(table, paired, other_table, other_paired, ctrls, other: str) -> tuple[list[str], pd.DataFrame]:
    """(finding lines, beside.csv) of this comparison set beside ``other`` (another comparison's
    cells.csv and paired.csv, e.g. YULONG on its Norrbin plant): over the cells both ran and the
    controllers both tuned, every pair's verdict here and there (:func:`pair_verdicts`), how many
    stated differences keep or reverse their direction, the best per cell and Kendall's tau of the
    mean rankings."""
    cells = [c for c in dict.fromkeys(table.cell) if c in set(other_table.cell)]
    both = [c for c in ctrls if c in set(other_table.controller)]
    here, there = pair_verdicts(paired, both, cells), pair_verdicts(other_paired, both, cells)
    v = here.merge(there, on=["cell", "metric", "A", "B"], suffixes=("_here", "_there"))
    stated = ["better", "worse"]
    s_here, s_there = v.verdict_here.isin(stated), v.verdict_there.isin(stated)
    kept = int((s_here & s_there & (v.verdict_here == v.verdict_there)).sum())
    reversed_ = int((s_here & s_there & (v.verdict_here != v.verdict_there)).sum())
    per_metric, same = [], {}
    for metric, what in ASPECTS.items():
        taus, rows = [], []
        same[metric] = 0
        for c in cells:
            a = [x for x in ranking(table, c, metric) if x in both]
            b = [x for x in ranking(other_table, c, metric) if x in both]
            same[metric] += bool(a and b and a[0] == b[0])
            common = [x for x in a if x in b]
            if len(common) > 2:
                taus.append(kendalltau([a.index(x) for x in common], [b.index(x) for x in common]).statistic)
            rows.append(f"  - {c}: here {' < '.join(map(lab, a))}; there {' < '.join(map(lab, b))}")
        tau = f"median {np.median(taus):.2f} [{min(taus):.2f}, {max(taus):.2f}]" if taus else "n/a"
        per_metric += [
            f"- {what}: the same controller least in {same[metric]} of {len(cells)} cells; Kendall's tau of the "
            f"two rankings {tau}; least first:",
            *rows,
        ]
    # the plain answer: kept where nothing stated reverses and the best tracker mostly stays
    if reversed_ == 0 and same["xte_rms_m"] >= 0.75 * len(cells):
        word = "survives"
    elif reversed_ > kept:
        word = "does not survive"
    else:
        word = "survives in part"
    lines = [
        f"## Beside {other}: does the ranking survive?",
        "",
        f"In short: it {word}. Over the {len(cells)} cells both comparisons ran (by name) and the {len(both)} "
        f"controllers both tuned ({len(v)} pair verdicts, beside.csv): of the differences stated in both, {kept} "
        f"keep their direction and {reversed_} reverse; {int((s_here & ~s_there).sum())} are stated here only, "
        f"{int((~s_here & s_there).sum())} there only; the best tracker is the same in {same['xte_rms_m']} of "
        f"{len(cells)} cells.",
        "",
        *per_metric,
    ]
    return lines, v


def split_note(table: pd.DataFrame) -> str:
    """How much of each cell's cross-track error every replicate shares (the track-locked part):
    the range over the controllers of its share of the mean square, per cell."""
    share = table.xte_locked_m**2 / (table.xte_locked_m**2 + table.xte_random_m**2)
    per = table.assign(share=share).groupby("cell", sort=False).share.agg(["min", "max"])
    cells = "; ".join(f"{c} {100 * r['min']:.0f}-{100 * r['max']:.0f} %" for c, r in per.iterrows())
    return (
        "The track-locked part of the cross-track error (the ensemble mean over a cell's replicates at each "
        "instant: what the track, the sea's mean drift along it and the start-up do to every replicate alike; "
        f"table.md), as a share of the mean square over the controllers: {cells}."
    )
