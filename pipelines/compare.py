"""The fair comparison: python -m pipelines.compare [--quick] [--runs N] [--out DIR] [--tuning NAME].

Every controller with the gains ``pipelines.tune`` gave it (``tuning=physical``: the same trials,
objective, training seeds and selection rule for all; docs/compare.md; ``--tuning w0_below_waves``
the tuning with every ESO's bandwidth below the waves, ``--tuning envelope`` the tuning over the
operating envelope, their fronts from results/tune/<NAME>/) on the default sea, on seeds the
tuning never saw (``mc.seed`` 0, the default job's; tuning used 1000 and 2000, the envelope's
1000-1007 and 2000-2007): in calm water, over the
paper's Table 1 wave heights (waves at 135 deg, the default), over four wave directions at
Hs = 3 m, on two other tracks at Hs = 3 m (a straight leg, and a passage plan's waypoint route of
legs joined by 800 m turns, ``track=route``), and in the robustness cells at Hs = 3 m (a 20 deg /
100 m start offset; +-20 % model uncertainty on K, T and alpha).  Common random numbers:
replicate i meets the same sea, sensor noise, start and perturbed ship under every controller.

Per cell: failure rate with its Wilson 95 % interval, and over the replicates that did not
diverge the mean and 95 % bootstrap CI of each metric; the cross-track error split into its
track-locked part (the ensemble mean over the cell's replicates at each instant: what the track,
the sea's mean drift along it and the start-up do to every replicate alike) and its random part
(``metrics.xte_split``, on a 1 s grid of the scored run).  Paired differences of every controller
pair per cell (Wilcoxon signed-rank, Benjamini-Hochberg FDR within each metric).  The fronts of
``results/tune/fronts.csv`` (held out) in one figure with the comparison's default-sea points.

Another ship's problem: its overrides (``experiment=kvlcc2_simman``) after the flags, the track
cells scaled to it with ``--geometry "route=track=route_kvlcc2"``; the model-uncertainty cell is run
only on the Norrbin truth that ``mc.perturb`` acts on.  ``--beside DIR`` sets another comparison's
verdicts and rankings beside this one's (``finding.beside``, ``beside.csv``): does the ranking survive?

Writes ``cells.csv``, ``paired.csv``, ``table.md``, ``fig_fronts.png``, ``fig_vs_hs.png`` and
``finding.md`` (generated: rewritten by every run) into ``--out`` (results/compare/; with ``--tuning
NAME`` results/compare/NAME/).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd

from pipelines import finding, tune
from pipelines.args import ArgumentParser, refuse
from pipelines.common import COLOURS, LABELS, PAGE, cfg_of, figure, no_failures_said, run_cells, save
from pipelines.tune import CONTROLLERS, PRESETS, ROOT
from shipmc.assembly import build, montecarlo
from shipmc.reporting import aggregation, tables
from shipmc.reporting.aggregation import cell_table
from shipmc.reporting.tables import ALPHA, WORSE
from shipmc.reporting.typeset import BEST
from shipmc.simulation.metrics import TRACKING_AND_WEAR
from shipmc.simulation.metrics import label as metric_label
from shipmc.storage import files

HS = (1.0, 2.0, 3.0, 4.0, 5.0, 6.0)
DIRECTIONS = (45.0, 90.0, 135.0, 180.0)  # deg, towards which the waves travel (0 following, 180 head)
DEFAULT_CHI = 135.0
#: the cross-track error's track-locked and random parts (metrics.xte_split) [m]
SPLIT = ("xte_locked_m", "xte_random_m")
METRICS = (*TRACKING_AND_WEAR, *SPLIT)
#: other tracks, at Hs 3 m and the default direction: name -> overrides
GEOMETRY = {"straight leg": ["track=straight"], "route": ["track=route"]}
#: the robustness cells, at Hs 3 m and the default direction: name -> overrides
ROBUSTNESS = {
    "start 20 deg / 100 m off": ["start=offset"],
    "model +-20 %": ["mc.perturb.K_pct=20", "mc.perturb.T_pct=20", "mc.perturb.alpha_pct=20"],
}


def cells(quick: bool = False, geometry=None, perturbable: bool = True) -> dict:
    """{cell name: (Hs, chi, overrides)}: calm water, the Hs sweep, the direction sweep, the other
    tracks (``geometry``: {name: overrides}, ``GEOMETRY`` by default) and the robustness cells, the
    model-uncertainty one only where the truth is the Norrbin plant that ``mc.perturb`` acts on
    (``perturbable``; ``quick``: two heights, the default direction and one robustness cell)."""
    rob = [k for k in ROBUSTNESS if perturbable or not any(o.startswith("mc.perturb") for o in ROBUSTNESS[k])]
    hs, dirs, rob = (HS[::5], (), rob[:1]) if quick else (HS, DIRECTIONS, rob)
    out = {} if quick else {"calm water": (0.0, DEFAULT_CHI, ["waves=calm"])}
    out.update({f"Hs {h:g} m, {DEFAULT_CHI:g} deg": (h, DEFAULT_CHI, [f"waves.Hs={h}"]) for h in hs})
    for chi in dirs:
        out.setdefault(f"Hs 3 m, {chi:g} deg", (3.0, chi, ["waves.Hs=3", f"waves.chi_deg={chi}"]))
    for name, over in (GEOMETRY if geometry is None else geometry).items() if not quick else ():
        out[f"Hs 3 m, {DEFAULT_CHI:g} deg, {name}"] = (3.0, DEFAULT_CHI, ["waves.Hs=3", *over])
    for name, over in ((k, ROBUSTNESS[k]) for k in rob):
        out[f"Hs 3 m, {DEFAULT_CHI:g} deg, {name}"] = (3.0, DEFAULT_CHI, ["waves.Hs=3", *over])
    return out


def geometry_of(items) -> dict[str, list[str]]:
    """``GEOMETRY`` with each ``NAME=OVERRIDES`` of ``--geometry`` (the overrides space-separated)
    replacing or adding the cell NAME: the other tracks scaled to another ship."""
    out = dict(GEOMETRY)
    for item in items:
        name, _, over = item.partition("=")
        if not name or "=" not in over:
            refuse(f"--geometry {item!r}: allowed NAME=OVERRIDES, e.g. 'route=track=route_kvlcc2'")
        out[name] = over.split()
    return out


def tuned(presets: Path = PRESETS) -> list[str]:
    """The controllers that have a tuned preset."""
    return [c for c in CONTROLLERS if (presets / f"{c}.yaml").exists()]


def added(dirs, base: Path, extra) -> dict[str, list[str]]:
    """{controller: the overrides that give it its tuned gains} of each ``--add`` tuning folder (a
    controller tuned outside the package, docs/extending.md), refused in one line unless that
    tuning recorded the same problem and effort as the baselines' (``base``: their tuning folder,
    its ``settings.json``; the overrides compared without ``hydra.searchpath``, which only finds
    the controller; ``extra``: the comparison's overrides, that search path among them)."""

    def settings(folder: Path) -> dict:
        f = folder / tune.SETTINGS_FILE
        if not f.is_file():
            refuse(f"{f}: no such file; allowed: a folder pipelines.tune wrote (--out)")
        out = json.loads(f.read_text())
        out["overrides"] = [o for o in out.get("overrides", []) if not o.startswith("hydra.searchpath")]
        return out

    out = {}
    want = settings(base) if dirs else {}
    for d in dirs:
        have = settings(d)
        diff = [k for k in sorted(set(want) | set(have)) if k != "controllers" and want.get(k) != have.get(k)]
        if diff:
            k = diff[0]
            refuse(
                f"--add {d}: tuned otherwise than the baselines ({k} {have.get(k)!r}, theirs {want.get(k)!r}); "
                f"allowed: a tuning with the same settings as {base}"
            )
        trials = pd.read_csv(d / "trials.csv")
        for _, r in pd.read_csv(d / "selected.csv").iterrows():
            t = trials[(trials.controller == r.controller) & (trials.trial == r.trial)].iloc[0]
            fixed = tune.problem(r.controller, extra)[3]  # extra: the search path that finds it
            gains = [f"controller.{k}={v!r}" for k, v in tune.gains_of(t).items()]
            out[r.controller] = [f"controller={r.controller}", "tuning=none", *fixed, *gains]
    return out


def run_cell(job):
    ctrl, name, over, runs, extra, tuning = job
    choose = tuning if isinstance(tuning, list) else [f"controller={ctrl}", f"tuning={tuning}"]
    cfg = cfg_of(*choose, f"mc.runs={runs}", *over, *extra)
    df = montecarlo.run(cfg)  # with the cross-track error's split over the cell's replicates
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
    no_failures_said(axes[2], t)
    handles, labels_ = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels_, loc="upper center", ncol=len(names), frameon=False)
    fig.suptitle(f"waves at {DEFAULT_CHI:g} deg; 95 % CI", y=0.0, va="bottom", fontsize=7)
    fig.tight_layout(rect=(0, 0.05, 1, 0.9))
    save(fig, path, tight=False)


def table_md(table: pd.DataFrame, paired: pd.DataFrame) -> str:
    long = table.melt(["cell", "controller"], ["xte_rms_m", "rudder_travel_deg"], var_name="metric", value_name="mean")
    mk = dict(zip(zip(long.metric, long.cell, long.controller), tables.significance(long, paired, ["cell"])))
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
            text = tables.mean_ci(r, m, fmt)
            return text if text == "n/a" else tables.marked(text, mk.get((m, r.cell, r.controller), ""))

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
    ap.add_argument(
        "--add",
        type=Path,
        action="append",
        default=[],
        help="a folder of pipelines.tune --out with your own controller tuned alike: compared beside the baselines",
    )
    ap.add_argument(
        "--geometry",
        action="append",
        default=[],
        help="NAME=OVERRIDES: the track cell NAME ('straight leg', 'route') with these overrides instead",
    )
    ap.add_argument(
        "--beside",
        type=Path,
        default=None,
        help="another comparison's folder (e.g. results/compare): the rankings side by side in the finding",
    )
    ap.add_argument(
        "--from-csv",
        action="store_true",
        help="the report of a finished comparison in --out again (table, figures, finding), nothing re-run",
    )
    ap.add_argument("overrides", nargs="*", help="shipmc overrides applied to every run")
    args = ap.parse_args(argv)
    if args.beside is not None and not (args.beside / files.PAIRED).is_file():
        refuse(f"--beside {args.beside}: no {files.PAIRED}; allowed: a folder pipelines.compare wrote")
    extra = list(args.overrides)
    if args.quick:
        # a preset's own run-in (experiment=kvlcc2_simman: 344 s) would not fit the short runs: the
        # default rule, a quarter of the run
        args.runs, extra = 6, ["sim.duration=30", "metrics.steady_after=15", "metrics.run_in=null", *extra]
    presets = PRESETS.parent / args.tuning
    sub = "" if args.tuning == "physical" else args.tuning  # another tuning's results beside, not over, the default's
    if args.out is None:
        if args.add:  # the committed comparison stays the baselines'
            refuse("--add: give --out DIR as well; allowed: a folder other than the committed results/compare/")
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
    mine = added(args.add, args.fronts.parent, extra)
    if same := [c for c in mine if c in ctrls]:  # one name, one set of gains in every table
        refuse(f"--add: {', '.join(same)} is a baseline here; allowed: controllers other than {', '.join(ctrls)}")
    choose = {c: args.tuning for c in ctrls} | mine
    ctrls = [*ctrls, *(c for c in mine if c not in ctrls)]
    if args.from_csv:  # its cells and pairs as the comparison wrote them: only the report is redone
        if need := [f for f in ("cells.csv", files.PAIRED) if not (args.out / f).is_file()]:
            refuse(f"--from-csv: {args.out} has no {', '.join(need)}; allowed: the folder of a finished comparison")
        table, paired = pd.read_csv(args.out / "cells.csv"), pd.read_csv(args.out / files.PAIRED)
    else:
        cs = cells(args.quick, geometry_of(args.geometry), build.norrbin_truth(cfg_of(*extra).ship))
        jobs = [(c, name, over, args.runs, extra, choose[c]) for name, (_, _, over) in cs.items() for c in ctrls]
        print(f"comparing {len(ctrls)} tuned controllers in {len(cs)} cells, {args.runs} replicates each", flush=True)
        rep = run_cells(run_cell, jobs)
        args.out.mkdir(parents=True, exist_ok=True)
        table = cell_table(rep, ["cell", "controller"], METRICS)
        table.to_csv(args.out / "cells.csv", index=False)
        paired = aggregation.paired_comparisons(rep, ["cell", "controller"])
        paired.to_csv(args.out / files.PAIRED, index=False)
    (args.out / "table.md").write_text(table_md(table, paired))
    fronts = pd.concat(
        [pd.read_csv(f) for f in [args.fronts, *(d / "fronts.csv" for d in args.add)]], ignore_index=True
    )
    default_cell = f"Hs 3 m, {DEFAULT_CHI:g} deg"
    title = "Tuned alike: held-out fronts; stars: the tuned points on the comparison's seeds (Hs 3 m, 135 deg)"
    if finding.over_envelope(args):  # the fronts are envelope means, the stars one condition: said
        title = (
            "Tuned alike: held-out fronts, means over the envelope; stars: the tuned points in one "
            "of its conditions (Hs 3 m, 135 deg, the comparison's seeds)"
        )
    tune.figure_fronts(fronts, table[table.cell == default_cell], args.out / "fig_fronts", title, tune.scored_s(extra))
    hs_figure(table, args.out / "fig_vs_hs")
    text, verdicts, best = finding.render(table, paired, fronts, ctrls, args, default_cell)
    if args.beside is not None:
        other = pd.read_csv(args.beside / "cells.csv"), pd.read_csv(args.beside / files.PAIRED)
        where = args.beside.resolve()
        lines, pairs = finding.beside(
            table, paired, *other, ctrls, str(where.relative_to(ROOT) if where.is_relative_to(ROOT) else where)
        )
        pairs.to_csv(args.out / "beside.csv", index=False)
        text += "\n" + "\n".join(lines) + "\n"
    verdicts.to_csv(args.out / "verdicts.csv", index=False)
    best.to_csv(args.out / "best.csv", index=False)
    (args.out / "finding.md").write_text(text)
    print(text)


if __name__ == "__main__":
    main()
