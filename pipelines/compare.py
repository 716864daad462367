"""The fair comparison: python -m pipelines.compare [--quick] [--runs N] [--out DIR] [--tuning NAME].

Every controller with the gains ``pipelines.tune`` gave it (``tuning=physical``: the same trials,
objective, training seeds and selection rule for all; docs/compare.md; ``--tuning w0_below_waves``
the tuning with every ESO's bandwidth below the waves, its fronts from results/tune/<NAME>/) on the default sea, on
seeds the tuning never saw (``mc.seed`` 0, the default job's; tuning used 1000 and 2000): over the
paper's Table 1 wave heights (waves at 135 deg, the default), over four wave directions at
Hs = 3 m, on two other tracks at Hs = 3 m (a straight leg, and a passage plan's waypoint route of
legs joined by 800 m turns, ``track=route``), and in the robustness cells at Hs = 3 m (a 20 deg /
100 m start offset; +-20 % model uncertainty on K, T and alpha).  Common random numbers:
replicate i meets the same sea, sensor noise, start and perturbed ship under every controller.

Per cell: failure rate with its Wilson 95 % interval, and over the replicates that did not
diverge the mean and 95 % bootstrap CI of each metric; the cross-track error split into its
track-locked part (the ensemble mean over the cell's replicates at each instant: what the track,
the sea's mean drift along it and the start-up do to every replicate alike) and its random part
(``aggregation.xte_split``, on a 1 s grid of the whole run).  Paired differences of every controller
pair per cell (Wilcoxon signed-rank, Benjamini-Hochberg FDR within each metric).  The fronts of
``results/tune/fronts.csv`` (held out) in one figure with the comparison's default-sea points.

Writes ``cells.csv``, ``paired.csv``, ``table.md``, ``fig_fronts.png``, ``fig_vs_hs.png`` and
``finding.md`` (generated: rewritten by every run) into ``--out`` (results/compare/; with ``--tuning
NAME`` results/compare/NAME/).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from pipelines import tune
from pipelines.args import ArgumentParser, refuse
from pipelines.common import COLOURS, LABELS, PAGE, cfg_of, figure, run_cells, save
from pipelines.tune import CONTROLLERS, PRESETS, ROOT
from shipmc import aggregation, api, files, hydro
from shipmc.aggregation import cell_table
from shipmc.metrics import TRACKING_AND_WEAR, run_in
from shipmc.metrics import label as metric_label

HS = (1.0, 2.0, 3.0, 4.0, 5.0, 6.0)
DIRECTIONS = (45.0, 90.0, 135.0, 180.0)  # deg, towards which the waves travel (0 following, 180 head)
DEFAULT_CHI = 135.0
#: the cross-track error's track-locked and random parts (aggregation.xte_split) [m]
SPLIT = ("xte_locked_m", "xte_random_m")
METRICS = (*TRACKING_AND_WEAR, *SPLIT)
#: other tracks, at Hs 3 m and the default direction: name -> overrides
GEOMETRY = {"straight leg": ["track=straight"], "route": ["track=route"]}
#: the robustness cells, at Hs 3 m and the default direction: name -> overrides
ROBUSTNESS = {
    "start 20 deg / 100 m off": ["start=offset"],
    "model +-20 %": ["mc.perturb.K_pct=20", "mc.perturb.T_pct=20", "mc.perturb.alpha_pct=20"],
}
#: a difference counts where its FDR-adjusted p-value is below this
ALPHA = 0.05


def cells(quick: bool = False) -> dict:
    """{cell name: (Hs, chi, overrides)}: the Hs sweep, the direction sweep and the robustness cells
    (``quick``: two heights, the default direction and one robustness cell)."""
    hs, dirs, rob = (HS[::5], (), list(ROBUSTNESS)[:1]) if quick else (HS, DIRECTIONS, list(ROBUSTNESS))
    out = {f"Hs {h:g} m, {DEFAULT_CHI:g} deg": (h, DEFAULT_CHI, [f"waves.Hs={h}"]) for h in hs}
    for chi in dirs:
        out.setdefault(f"Hs 3 m, {chi:g} deg", (3.0, chi, ["waves.Hs=3", f"waves.chi_deg={chi}"]))
    for name, over in GEOMETRY.items() if not quick else ():
        out[f"Hs 3 m, {DEFAULT_CHI:g} deg, {name}"] = (3.0, DEFAULT_CHI, ["waves.Hs=3", *over])
    for name, over in ((k, ROBUSTNESS[k]) for k in rob):
        out[f"Hs 3 m, {DEFAULT_CHI:g} deg, {name}"] = (3.0, DEFAULT_CHI, ["waves.Hs=3", *over])
    return out


def tuned(presets: Path = PRESETS) -> list[str]:
    """The controllers that have a tuned preset."""
    return [c for c in CONTROLLERS if (presets / f"{c}.yaml").exists()]


def run_cell(job):
    ctrl, name, over, runs, extra, tuning = job
    cfg = cfg_of(f"controller={ctrl}", f"tuning={tuning}", f"mc.runs={runs}", *over, *extra)
    df, a = api.ensemble(cfg)
    on = a["t"] >= run_in(cfg.metrics.run_in, cfg.sim.duration)  # the window the metrics score
    df["xte_locked_m"], df["xte_random_m"] = aggregation.xte_split(
        a["dy"][on], a["live"][on], (df.status != "diverged").to_numpy()
    )
    df.insert(0, "cell", name)
    df.insert(0, "controller", ctrl)
    return df


def hs_figure(table: pd.DataFrame, path: Path) -> None:
    """Cross-track RMS, rudder travel and failure rate against Hs at the default direction, 95 %
    CIs (Wilson for failures); the controllers set slightly apart in Hs so that equal values show."""
    t = table[table.cell.str.endswith(f"{DEFAULT_CHI:g} deg")].copy()
    t["Hs"] = t.cell.str.extract(r"Hs ([\d.]+) m", expand=False).astype(float)
    fig, axes = figure(PAGE, 0.36 * PAGE, ncols=3)
    names = list(dict.fromkeys(t.controller))
    for ax, m in zip(axes, ("xte_rms_m", "rudder_travel_deg", "failure_rate"), strict=True):
        for i, (name, g) in enumerate(t.groupby("controller", sort=False)):
            g = g.sort_values("Hs")
            lo, hi = (g.failure_ci_lo, g.failure_ci_hi) if m == "failure_rate" else (g[f"{m}_ci_lo"], g[f"{m}_ci_hi"])
            x = g.Hs + 0.06 * (i - (len(names) - 1) / 2)
            ax.errorbar(
                x,
                g[m],
                yerr=np.clip([g[m] - lo, hi - g[m]], 0, None),  # a CI's end can round past a mean on it
                marker="o",
                ms=2.5,
                capsize=1.5,
                color=COLOURS.get(name),
                label=LABELS.get(name, name),
            )
        ax.set(xlabel="Hs [m]", ylabel={"failure_rate": "failure rate [-]"}.get(m, metric_label(m)))
    handles, labels_ = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels_, loc="upper center", ncol=len(names), frameon=False)
    fig.suptitle(f"waves at {DEFAULT_CHI:g} deg; 95 % CI", y=0.0, va="bottom", fontsize=7)
    fig.tight_layout(rect=(0, 0.05, 1, 0.9))
    save(fig, path, tight=False)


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


def in_short(table, paired, fronts, ctrls, names) -> str:
    """The plain answer: per other controller and aspect, yes (better in most cells, worse in
    none), no (worse in more cells than better) or it depends; then where ESO-BFTSM fails."""
    lab = lambda c: LABELS.get(c, c)  # noqa: E731
    out = []
    for metric, what in (("xte_rms_m", "tracks better"), ("rudder_travel_deg", "wears less")):
        words = []
        for other in (c for c in ctrls if c != "eso_bftsm"):
            v = [verdict(paired, "eso_bftsm", other, metric, c) for c in names]
            b, w = v.count("better"), v.count("worse")
            word = "yes" if b > len(names) / 2 and w == 0 else "no" if w > b else "it depends on the cell"
            words.append(f"than {lab(other)}: {word} ({b} better, {w} worse of {len(names)})")
        out.append(f"ESO-BFTSM {what} " + "; ".join(words))
    eq = []
    for other in (c for c in ctrls if c != "eso_bftsm"):
        e = at_equal_wear(fronts, "eso_bftsm", other)
        if e is not None:
            eq.append(f"{lab(other)} {e['ratio']:.2f}")
    if eq:
        out.append("at equal wear on the default sea its cross-track RMS is, as a median ratio, " + ", ".join(eq))
    failed = table[(table.controller == "eso_bftsm") & (table.n_diverged > 0)]
    others = table[(table.controller != "eso_bftsm") & (table.n_diverged > 0)]
    if len(failed):
        where = ", ".join(f"{int(r.n_diverged)}/{int(r.n)} in {r.cell}" for _, r in failed.iterrows())
        out.append(f"and it diverges where {'no other does' if others.empty else 'others do too'}: {where}")
    return "; ".join(out) + "."


def floor_note() -> str:
    """How to read the 45-deg cell: with the box's closed forms its wave response is the encounter
    floor's; the hull data need none."""
    cfg = api.compose([])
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


def finding(table, paired, fronts, ctrls, args) -> str:
    lab = lambda c: LABELS.get(c, c)  # noqa: E731
    names = list(dict.fromkeys(table.cell))
    cmd, tuning_md = "python -m pipelines.compare", "results/tune/tuning.md"
    if args.tuning != "physical":
        out = args.out.resolve()
        out = out.relative_to(ROOT) if out.is_relative_to(ROOT) else out
        cmd, tuning_md = f"{cmd} --tuning {args.tuning} --out {out}", f"results/tune/{args.tuning}/tuning.md"
    lines = [
        f"# The fair comparison (generated by `{cmd}`)",
        "",
        f"Every controller tuned alike by `python -m pipelines.tune` ({tuning_md}: the same "
        f"NSGA-II budget, objective, training seeds and selection rule), then run here on {args.runs} replicates "
        "of mc.seed=0 per cell, seeds the tuning never saw; common random numbers. A difference is stated "
        f"where its Benjamini-Hochberg adjusted Wilcoxon p-value is below {ALPHA} (paired.csv); failures "
        "(diverged replicates) are counted, never averaged.",
        "",
        search_note(searches_spread(args), table),
        "",
        floor_note(),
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
    lines += ["", split_note(table)]
    lines.append("")
    if "eso_bftsm" not in ctrls:
        lines.append(
            "ESO-BFTSM has no tuned preset in this tuning (none written, or no feasible trial): "
            "the paper's claim cannot be retested here."
        )
        return "\n".join(lines) + "\n"
    lines.append("## Does the paper's ESO-BFTSM beat the others when all are tuned alike?")
    lines.append("")
    lines.append("In short: " + in_short(table, paired, fronts, ctrls, names))
    lines.append("")
    for other in [c for c in ctrls if c != "eso_bftsm"]:
        parts = []
        for metric, what in (
            ("xte_rms_m", "tracking (cross-track RMS)"),
            ("rudder_travel_deg", "wear (rudder travel)"),
        ):
            v = {c: verdict(paired, "eso_bftsm", other, metric, c) for c in names}
            counts = {w: [c for c in names if v[c] == w] for w in ("better", "worse", "no difference", "n/a")}
            s = (
                f"{what}: better in {len(counts['better'])}, worse in {len(counts['worse'])}, no difference in "
                f"{len(counts['no difference'])} of {len(names)} cells"
            )
            if counts["better"] and counts["worse"]:
                s += f" (worse in: {'; '.join(counts['worse'])})"
            if counts["n/a"]:
                s += f"; {len(counts['n/a'])} without enough surviving pairs"
            parts.append(s)
        eq = at_equal_wear(fronts, "eso_bftsm", other)
        if eq is None:
            parts.append("at equal wear: the held-out fronts do not overlap in rudder travel")
        else:
            parts.append(
                f"at equal wear (held-out fronts, {eq['n']} ESO-BFTSM points between {eq['travel'][0]:.0f} and "
                f"{eq['travel'][1]:.0f} deg): better at {eq['better']}, worse at {eq['worse']} beyond both CIs, "
                f"median cross-track ratio {eq['ratio']:.2f}"
            )
        lines.append(f"- **against {lab(other)}**: " + "; ".join(parts) + ".")
    lines += ["", "## The best tracker per cell", ""]
    lines.append(
        "Least mean cross-track RMS among the controllers with no failure in the cell; 'ahead' where it "
        f"beats every other such controller at FDR < {ALPHA}, else the ones it does not beat. "
        "Least rudder travel likewise."
    )
    lines.append("")
    for c in names:
        t = table[(table.cell == c) & (table.n_diverged == 0)]
        if t.empty:
            lines.append(f"- {c}: every controller failed at least once")
            continue
        parts = []
        for metric, what in (("xte_rms_m", "tracks best"), ("rudder_travel_deg", "wears least")):
            best = t.loc[t[metric].idxmin(), "controller"]
            tied = [o for o in t.controller if o != best and verdict(paired, best, o, metric, c) != "better"]
            parts.append(
                f"{lab(best)} {what} ({t[metric].min():.3g})"
                + (f", not significantly ahead of {', '.join(map(lab, tied))}" if tied else ", ahead")
            )
        failed = table[(table.cell == c) & (table.n_diverged > 0)]
        tail = "; failed: " + ", ".join(f"{lab(r.controller)} {r.n_diverged}/{r.n}" for _, r in failed.iterrows())
        lines.append(f"- {c}: " + "; ".join(parts) + (tail if len(failed) else ""))
    lines += ["", "Every cell with CIs: table.md; every pair: paired.csv."]
    return "\n".join(lines) + "\n"


def searches_spread(args) -> pd.DataFrame | None:
    """The search spread of the default tuning (``pipelines.searches``), if measured."""
    path = ROOT / "results" / "tune" / "searches" / "spread.csv"
    return pd.read_csv(path) if args.tuning == "physical" and path.is_file() else None


def search_note(spread: pd.DataFrame | None, table: pd.DataFrame) -> str:
    """How far the tuned points move from one search to the next (``pipelines.searches``), and which
    differences on the default sea are smaller than that: a property of one search."""
    if spread is None:
        return (
            "The tuned points come from one search of 128 trials per controller; how far a second search "
            "would move them is not measured here (`python -m pipelines.searches` measures it): read "
            "differences of a few tenths of a metre between tuned points with that in mind."
        )
    lab = lambda c: LABELS.get(c, c)  # noqa: E731
    rng = spread[spread.row == "spread"].set_index("controller")
    n = int(rng.search_seed.iloc[0])
    parts = [f"{lab(c)} {r.xte_rms_m:.2f} m / {r.rudder_travel_deg:.0f} deg" for c, r in rng.iterrows()]
    default = table[table.cell == f"Hs 3 m, {DEFAULT_CHI:g} deg"].set_index("controller").xte_rms_m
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
        "results/tune/searches/spread.csv), the tuned points' cross-track RMS and rudder travel range over "
        + "; ".join(parts)
        + ". On the default sea these differences between tuned controllers are smaller than the larger "
        "of the two controllers' ranges, so a property of one search rather than of the controllers: "
        + (", ".join(within) if within else "none")
        + "."
    )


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


#: the table's marks: the least mean of a metric in its cell, and a controller worse than it there
BEST, WORSE = "**", "*"


def marks(table: pd.DataFrame, paired: pd.DataFrame, metric: str) -> dict:
    """{(cell, controller): mark} for ``metric``: BEST on the cell's least mean (over controllers
    with values), WORSE on each other controller whose paired difference from it has an adjusted
    p-value below ALPHA (paired.csv's Benjamini-Hochberg); none where they cannot be told apart."""
    out = {}
    for cell, g in table.groupby("cell", sort=False):
        g = g[np.isfinite(g[metric])]
        if g.empty:
            continue
        best = g.loc[g[metric].idxmin(), "controller"]
        out[(cell, best)] = BEST
        if paired.empty:  # one controller: no pairs
            continue
        p = paired[(paired.cell == cell) & (paired.metric == metric)]
        for c in g.controller:
            row = p[((p.A == best) & (p.B == c)) | ((p.A == c) & (p.B == best))]
            if c != best and len(row) and row.p_fdr_bh.iloc[0] < ALPHA:
                out[(cell, c)] = WORSE
    return out


def table_md(table: pd.DataFrame, paired: pd.DataFrame) -> str:
    mk = {m: marks(table, paired, m) for m in ("xte_rms_m", "rudder_travel_deg")}
    lines = [
        f"Mean [95 % CI] over the replicates that did not diverge. {BEST}bold{BEST}: the least cross-track "
        f"RMS or rudder travel in the cell; {WORSE}: more than it, paired, at Benjamini-Hochberg FDR < {ALPHA} "
        "(paired.csv); unmarked: not told apart from it. Within one search's tuned points: how far a second "
        "search moves them is in finding.md.",
        "",
        "| cell | controller | failed | cross-track RMS [m] | track-locked [m] | random [m] | rudder travel [deg] "
        "| reversals | time at rate limit |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for _, r in table.iterrows():

        def ci(m, fmt):
            if not np.isfinite(r[m]):
                return "n/a"
            text = f"{r[m]:{fmt}} [{r[m + '_ci_lo']:{fmt}}, {r[m + '_ci_hi']:{fmt}}]"
            mark = mk.get(m, {}).get((r.cell, r.controller), "")
            return f"{BEST}{text}{BEST}" if mark == BEST else f"{text}{mark}"

        lines.append(
            f"| {r.cell} | {LABELS.get(r.controller, r.controller)} | {int(r.n_diverged)}/{int(r.n)} | "
            f"{ci('xte_rms_m', '.2f')} | {r.xte_locked_m:.2f} | {ci('xte_random_m', '.2f')} | "
            f"{ci('rudder_travel_deg', '.0f')} | {ci('rudder_reversals', '.0f')} | "
            f"{ci('frac_rate_limit', '.3f')} |"
        )
    return "\n".join(lines) + "\n"


def main(argv=None) -> None:
    ap = ArgumentParser(prog="python -m pipelines.compare", description=__doc__.split("\n")[0])
    ap.add_argument("--runs", type=int, default=64, help="replicates per cell")
    ap.add_argument("--out", type=Path, default=None, help="default: results/compare/, for --tuning NAME its NAME/")
    ap.add_argument("--fronts", type=Path, default=None, help="default: the tuning's results/tune/.../fronts.csv")
    ap.add_argument(
        "--tuning", default="physical", help="whose gains: a conf/tuning option with presets in conf/tuned/"
    )
    ap.add_argument("--quick", action="store_true", help="3 cells, 6 replicates of 30 s: a check of the pipeline")
    ap.add_argument("overrides", nargs="*", help="shipmc overrides applied to every run")
    args = ap.parse_args(argv)
    extra = list(args.overrides)
    if args.quick:
        args.runs, extra = 6, ["sim.duration=30", "metrics.steady_after=15", *extra]
    presets = PRESETS.parent / args.tuning
    sub = "" if args.tuning == "physical" else args.tuning  # another tuning's results beside, not over, the default's
    if args.out is None:
        args.out = ROOT / "results" / "compare" / sub
    if args.fronts is None:
        args.fronts = ROOT / "results" / "tune" / sub / "fronts.csv"
    ctrls = tuned(presets)
    if not ctrls:
        refuse(f"no tuned presets in {presets}: run python -m pipelines.tune first")
    if not args.fronts.is_file():  # before any simulation: the finding and the figure read it
        refuse(f"--fronts {args.fronts}: no such file; allowed: a tuning's fronts.csv (pipelines.tune writes it)")
    missing = [c for c in CONTROLLERS if c not in ctrls]
    if missing:  # said here and in the finding, never left out silently
        print(f"note: no tuned preset for {', '.join(missing)} in {presets}: left out of the comparison", flush=True)
    cs = cells(args.quick)
    jobs = [(c, name, over, args.runs, extra, args.tuning) for name, (_, _, over) in cs.items() for c in ctrls]
    print(f"comparing {len(ctrls)} tuned controllers in {len(cs)} cells, {args.runs} replicates each", flush=True)
    rep = run_cells(run_cell, jobs)
    args.out.mkdir(parents=True, exist_ok=True)
    table = cell_table(rep, ["cell", "controller"], METRICS)
    table.to_csv(args.out / "cells.csv", index=False)
    paired = aggregation.paired_comparisons(rep, ["cell", "controller"])
    paired.to_csv(args.out / files.PAIRED, index=False)
    (args.out / "table.md").write_text(table_md(table, paired))
    fronts = pd.read_csv(args.fronts)
    default_cell = f"Hs 3 m, {DEFAULT_CHI:g} deg"
    title = "Tuned alike: held-out fronts; stars: the tuned points on the comparison's seeds (Hs 3 m, 135 deg)"
    tune.figure_fronts(fronts, table[table.cell == default_cell], args.out / "fig_fronts", title)
    hs_figure(table, args.out / "fig_vs_hs")
    text = finding(table, paired, fronts, ctrls, args)
    (args.out / "finding.md").write_text(text)
    print(text)


if __name__ == "__main__":
    main()
