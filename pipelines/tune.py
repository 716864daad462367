"""Tune every controller alike: python -m pipelines.tune [--quick] [--out DIR] [--presets DIR].

The same problem and the same effort for every controller (docs/compare.md):

- **Problem**: the default job's sea, ship and autopilot (``python -m shipmc``'s defaults, each
  controller's own gains replaced), ``--runs`` replicates of ``--train-seed`` (common random
  numbers: every candidate of every controller meets the same seas, sensor noise and starts).
  With ``--envelope`` the problem is the operating envelope instead (``ENVELOPE``: calm water,
  Hs 1-5 m, head, bow-quartering, beam and following seas, the sinusoid and a straight leg), the
  ``--runs`` split evenly over its conditions, condition k on the replicates of seed
  ``--train-seed`` + k (its own common random numbers), the objectives the means over all of them.
- **Search**: each controller's ``SEARCH`` ranges (declared beside its parameters in
  ``shipmc/control/controllers.py``) with its ``TUNING_FIXED`` settings; Optuna's NSGA-II, ``--population``
  candidates per generation, ``--generations`` generations: the same number of trials for every
  controller.
- **Objectives**, both minimised over the training replicates: the mean cross-track RMS [m] and
  the mean rudder travel [deg per run]; a candidate with any diverged replicate is infeasible (a
  hard failure, NSGA-II's constraint), never averaged.
- **Held out**: each controller's feasible Pareto front is re-run on ``--heldout-runs`` replicates
  of ``--heldout-seed`` (seeds the search never saw), with 95 % CIs.  The tuned point is the
  front point with the least held-out cross-track RMS among those that never diverged and whose
  held-out mean rudder travel is within ``--budget`` [deg per run] (and mean reversals within
  ``--reversals-budget`` where given), the same budget for every controller; it is written as
  ``<presets>/<controller>.yaml`` with its provenance (``controller=<c> tuning=physical``, the
  default).

Deterministic with ``--seed``: each generation's sampler is seeded from (seed, controller,
generation), so an interrupted study resumes (Optuna journal storage in ``<out>/optuna.journal``;
trials cut off are marked failed and their generation re-asked) to the numbers of an
uninterrupted one.  Controllers' studies run in parallel on the local cores (``--workers``) or as
the tasks of one Slurm array (``--launcher slurm``, the ``[slurm]`` extra) sharing that storage.

Writes ``trials.csv``, ``fronts.csv`` (training and held-out metrics of every front point),
``selected.csv``, ``settings.json`` (the problem and effort), ``fig_fronts.png`` and ``tuning.md``
into ``--out`` (results/tune/); with ``--envelope`` also ``conditions.csv`` (the front points per
condition).  A controller of your own (a class with ``SEARCH``, docs/extending.md) is tuned the
same way with ``--controllers NAME --out DIR --presets DIR`` and the ``hydra.searchpath`` override
that finds its config; ``pipelines.compare --add DIR`` sets it beside the committed baselines.
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import subprocess
import sys
import time
import zlib
from pathlib import Path

import numpy as np
import pandas as pd
from omegaconf import OmegaConf

from pipelines.args import ArgumentParser
from pipelines.common import COLOURS, CORES, LABELS, PAGE, figure, plain_log_ticks, save
from shipmc.assembly import build, config
from shipmc.assembly.progress import eta
from shipmc.base import labels
from shipmc.base.errors import ConfigError
from shipmc.control import controllers
from shipmc.reporting.aggregation import cell_table
from shipmc.reporting.tables import mean_ci
from shipmc.running import api
from shipmc.simulation.metrics import TRACKING_AND_WEAR, run_in
from shipmc.storage import manifest

CONTROLLERS = ("eso_bftsm", "eso_bntsm", "backstepping", "backstepping_noeso", "pid")
OBJECTIVES = ("xte_rms_m", "rudder_travel_deg")
REPORTED = TRACKING_AND_WEAR
ROOT = Path(__file__).resolve().parents[1]
PRESETS = ROOT / "conf" / "tuned" / "physical"
#: settings of one tuning (stored with each study: a resumed study must have the same)
SETTINGS = ("population", "generations", "runs", "train_seed", "seed", "overrides")
SETTINGS_FILE = "settings.json"
#: the operating envelope of ``--envelope``: the weather and geometry one autopilot setting serves
#: on a voyage, as overrides of the default job (Hs 3 m at 135 deg on the sinusoid) [choice,
#: docs/compare.md, Tuning]; wave directions are those the waves travel towards relative to the
#: track's mean course (0 following, 180 head)
ENVELOPE = {
    "calm": ["waves=calm"],
    "Hs 1 m, 135 deg": ["waves.Hs=1"],
    "Hs 3 m, 180 deg": ["waves.chi_deg=180"],
    "Hs 3 m, 135 deg": [],
    "Hs 3 m, 90 deg": ["waves.chi_deg=90"],
    "Hs 3 m, 0 deg": ["waves.chi_deg=0"],
    "Hs 5 m, 135 deg": ["waves.Hs=5"],
    "Hs 3 m, 135 deg, straight leg": ["track=straight"],
}


def problem(name: str, extra=(), w0_below_waves: bool = False):
    """(class, configured parameters, search space, fixed overrides) of controller option ``name``
    on the tuning problem: the default job with the controller's own gains (``tuning=none``), the
    ranges in the problem ship's own time unit L / U (``controllers.search_space``: YULONG's are as
    declared); with ``w0_below_waves`` the ESO bandwidth searched only up to
    ``api.eso_bandwidth_limit``."""
    cfg = api.compose([f"controller={name}", "tuning=none", *extra])
    params = OmegaConf.to_container(cfg.controller, resolve=True)
    cls = build.plugin_class(cfg.controller, "controller")
    if not isinstance(getattr(cls, "SEARCH", None), dict) or not cls.SEARCH:
        raise ConfigError(
            f"controller={name} ({cfg.controller._target_}) declares no SEARCH; allowed: a controller class with "
            "SEARCH = {gain: shipmc.control.controllers.Tune(lo, hi)} (docs/extending.md, Tuning your controller)"
        )
    fixed = [f"controller.{k}={str(v).lower()}" for k, v in getattr(cls, "TUNING_FIXED", {}).items()]
    labels.register(name, cls)  # a plug-in's own label in the tables and figures
    # the ESO's bandwidth below the waves, which are then the wave filter's alone to remove
    w0_max = api.eso_bandwidth_limit(cfg) if w0_below_waves and "w0" in params else None
    ship = build.make_ship(cfg.ship)
    return cls, params, controllers.search_space(cls, params, w0_max, ship.L / ship.U), fixed


def distributions(space: dict):
    import optuna

    return {k: optuna.distributions.FloatDistribution(t.lo, t.hi, log=t.log) for k, t in space.items()}


def base_overrides(name: str, args, fixed) -> list[str]:
    """The tuning problem of controller ``name``, without its replicates (``training`` and
    ``held_out`` add theirs)."""
    return [f"controller={name}", "tuning=none", *fixed, *args.overrides]


def conditions(args) -> dict[str, list[str]]:
    """The tuning problem's conditions, {name: overrides}: ``ENVELOPE``, or the default sea alone."""
    return dict(ENVELOPE) if args.envelope else {"default sea": []}


def runs_of(name: str, args, fixed, runs: int, seed: int) -> dict[str, list[str]]:
    """{condition: its overrides}: ``runs`` replicates split evenly over the conditions, condition k
    on seed + k."""
    cs = conditions(args)
    per = runs // len(cs)
    base = base_overrides(name, args, fixed)
    return {c: [*base, *over, f"mc.runs={per}", f"mc.seed={seed + k}"] for k, (c, over) in enumerate(cs.items())}


def training_overrides(name: str, args, fixed) -> dict[str, list[str]]:
    """What every candidate is trained on: the problem on ``--runs`` replicates of ``--train-seed``."""
    return runs_of(name, args, fixed, args.runs, args.train_seed)


def evaluate(gains: list[dict], runs: dict[str, list[str]]) -> pd.DataFrame:
    """Per-replicate metrics of every gain set on every condition of ``runs`` (``api.candidates``),
    with a ``condition`` column."""
    return pd.concat([api.candidates(gains, over).assign(condition=c) for c, over in runs.items()], ignore_index=True)


def objectives(df: pd.DataFrame) -> pd.DataFrame:
    """Per candidate: diverged count and the objectives' means over the replicates that did not
    diverge (NaN where all did)."""
    out = df.groupby("candidate").status.apply(lambda s: int((s == "diverged").sum())).to_frame("n_diverged")
    means = df[df.status != "diverged"].groupby("candidate")[list(OBJECTIVES)].mean()
    return out.join(means)  # a candidate all of whose replicates diverged: NaN objectives


def sampler(args, name: str, generation: int):
    """NSGA-II seeded from (seed, controller, generation): a resumed study asks what an
    uninterrupted one would.

    Optuna hands a generation's first ask its parents in selection order, as it selects them, and
    every later ask the same parents in trial order, as its study cache returns them; the
    tournament picks parents by position. A study cut off after asking a generation found its
    parents cached on resume, and its first trial came out otherwise (a cut at a generation's first
    tell: that trial differed, and every later generation with it). Here the first ask of every
    sampler, which ``study`` makes anew for each generation, gets them in selection order."""
    import optuna

    seed = int(np.random.SeedSequence([args.seed, zlib.crc32(name.encode()), generation]).generate_state(1)[0])
    s = optuna.samplers.NSGAIISampler(population_size=args.population, seed=seed)
    cached = s.get_parent_population

    def first(study, g):
        del s.get_parent_population  # the later asks: the cache's order, as always
        parents = cached(study, g)  # selects and caches them unless an earlier process did
        return s.select_parent(study, g) if g > 0 else parents

    s.get_parent_population = first
    return s


def storage(out: Path):
    from optuna.storages import JournalStorage
    from optuna.storages.journal import JournalFileBackend

    return JournalStorage(JournalFileBackend(str(out / "optuna.journal")))


def settings_of(args) -> dict:
    out = {k: (list(v) if isinstance(v, list | tuple) else v) for k, v in vars(args).items() if k in SETTINGS}
    for flag in ("w0_below_waves", "envelope"):  # only when set: the studies stored before the option match without it
        if getattr(args, flag):
            out[flag] = True
    return out


def recorded(args) -> dict:
    """What a tuning's problem and effort were (``settings.json``): a controller tuned later into
    another folder joins a comparison only if its tuning recorded the same (``pipelines.compare --add``)."""
    keep = ("heldout_runs", "heldout_seed", "budget", "reversals_budget")
    out = {"controllers": list(args.controllers), **settings_of(args), **{k: getattr(args, k) for k in keep}}
    return {k: v for k, v in out.items() if not (k == "reversals_budget" and v is None)}  # older tunings had none


def study(name: str, args) -> pd.DataFrame:
    """Run (or resume) controller ``name``'s study to ``args.generations`` generations; its trials."""
    import optuna
    from optuna.trial import TrialState

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    _, _, space, fixed = problem(name, args.overrides, args.w0_below_waves)
    dists = distributions(space)
    try:
        st = optuna.create_study(
            study_name=name,
            storage=storage(args.out),
            directions=["minimize", "minimize"],
            sampler=sampler(args, name, 0),
            load_if_exists=True,
        )
    except (ValueError, UnicodeDecodeError) as e:  # a truncated or foreign journal (JSONDecodeError is a ValueError)
        raise ConfigError(
            f"{args.out / 'optuna.journal'}: not a readable Optuna journal ({type(e).__name__}); allowed: a journal "
            "this tuner wrote, or another --out"
        ) from None
    base = training_overrides(name, args, fixed)
    # what the candidates run: a journal of trials trained otherwise (before --runs and --train-seed
    # reached them, say) cannot be resumed into this study
    want = {**settings_of(args), "training": list(base.values()) if args.envelope else base["default sea"]}
    have = st.user_attrs.get("settings")
    if have is None:
        st.set_user_attr("settings", want)
    elif have != want:
        diff = ", ".join(f"{k} {have.get(k)!r} -> {want.get(k)!r}" for k in want if have.get(k) != want.get(k))
        raise SystemExit(f"{args.out}/optuna.journal holds a {name} study with other settings ({diff}): another --out")
    for t in st.get_trials(deepcopy=False, states=(TrialState.RUNNING, TrialState.WAITING)):
        st.tell(t.number, state=TrialState.FAIL)  # cut off by an interruption: its generation is re-asked
    t0, done0 = time.perf_counter(), None
    total = args.population * args.generations
    while (n_done := len(st.get_trials(deepcopy=False, states=(TrialState.COMPLETE,)))) < total:
        g = n_done // args.population
        done0 = n_done if done0 is None else done0
        st.sampler = sampler(args, name, g)
        trials = [st.ask(dists) for _ in range(args.population)]
        for t in trials[: n_done % args.population]:  # asked before the interruption and told: the same again
            st.tell(t, state=TrialState.FAIL)
        trials = trials[n_done % args.population :]
        res = objectives(evaluate([t.params for t in trials], base))
        for t, (_, row) in zip(trials, res.iterrows(), strict=True):
            t.set_user_attr("n_diverged", int(row.n_diverged))
            t.set_constraint("diverged", float(row.n_diverged))  # feasible: none diverged
            # values of an all-diverged candidate: a finite placeholder (infeasible, ranked by NSGA-II's constraint)
            st.tell(t, [float(np.nan_to_num(row[m], nan=1e6)) for m in OBJECTIVES])
        frac = (n_done + len(trials) - done0) / (total - done0)
        elapsed = time.perf_counter() - t0
        print(
            f"  {name}: generation {g + 1}/{args.generations} ({n_done + len(trials)}/{total} trials) "
            f"{elapsed:.0f} s; ETA {eta(frac, elapsed)}",
            flush=True,
        )
    rows = []
    # numbered among the complete trials: the trials an interruption cut off (failed) do not count
    for i, t in enumerate(st.get_trials(deepcopy=False, states=(TrialState.COMPLETE,))):
        rows.append(
            {
                "controller": name,
                "trial": i,
                "generation": t.system_attrs["NSGAIISampler:generation"],
                **{m: v for m, v in zip(OBJECTIVES, t.values, strict=True)},
                "n_diverged": t.user_attrs["n_diverged"],
                **{f"gain.{k}": v for k, v in t.params.items()},
            }
        )
    return pd.DataFrame(rows)


def pareto(df: pd.DataFrame) -> pd.DataFrame:
    """The feasible (no diverged replicate) trials no other feasible trial beats in both objectives;
    of trials with the same objectives (NSGA-II repeats a candidate) the first."""
    f = df[df.n_diverged == 0]
    v = f[list(OBJECTIVES)].to_numpy()
    keep = [not np.any(np.all(v <= p, axis=1) & np.any(v < p, axis=1)) for p in v]
    return f[keep].drop_duplicates(list(OBJECTIVES)).sort_values("rudder_travel_deg")


def gains_of(row) -> dict:
    return {k.removeprefix("gain."): float(v) for k, v in row.items() if k.startswith("gain.") and pd.notna(v)}


def held_out(name: str, front: pd.DataFrame, args) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The front's points on the held-out replicates: one row per point, CIs and failure rates (over
    every condition's replicates pooled); and one row per point and condition."""
    _, _, _, fixed = problem(name, args.overrides, args.w0_below_waves)
    rep = evaluate(
        [gains_of(r) for _, r in front.iterrows()], runs_of(name, args, fixed, args.heldout_runs, args.heldout_seed)
    )
    tabs = []
    for keys in (["candidate"], ["candidate", "condition"]):
        tab = cell_table(rep, keys, REPORTED)
        tab.insert(0, "trial", front.trial.to_numpy()[tab.candidate.to_numpy()])
        tab.insert(0, "controller", name)
        tabs.append(tab.drop(columns="candidate"))
    return tabs[0], tabs[1]


def select(heldout: pd.DataFrame, budget: float, reversals: float | None = None) -> pd.DataFrame:
    """Per controller, the tuned point: least held-out cross-track RMS among the front points with
    no held-out divergence, mean rudder travel <= budget and (unless None) mean reversals <=
    ``reversals``; ``within_budget`` False where none is (then the least travel among those that
    never diverged)."""
    rows = []
    for _, g in heldout.groupby("controller", sort=False):
        ok = g[g.n_diverged == 0]
        if ok.empty:
            continue
        within = ok[(ok.rudder_travel_deg <= budget) & (reversals is None or ok.rudder_reversals <= reversals)]
        pick = within.nsmallest(1, "xte_rms_m") if len(within) else ok.nsmallest(1, "rudder_travel_deg")
        rows.append(pick.assign(within_budget=bool(len(within))))
    return pd.concat(rows, ignore_index=True) if rows else pd.DataFrame()


def commit() -> str:
    """The checkout's commit, marked ``+changes`` where tracked files other than the outputs
    (results/, conf/tuned/) differ from it, and ``+other-configs`` where the configs composed are not
    this checkout's (an editable install of another clone maps ``shipmc.conf`` there: a worktree's
    runs would compose the other clone's conf/)."""

    def git(*a):
        return subprocess.run(["git", "-C", str(ROOT), *a], capture_output=True, text=True, check=True).stdout.strip()

    try:
        dirty = git("status", "--porcelain", "-uno", "--", ".", ":!results", ":!conf/tuned")
        elsewhere = Path(config.conf_dir()).resolve() != (ROOT / "conf").resolve()
        marks = ("+changes" if dirty else "") + ("+other-configs" if elsewhere else "")
        return git("rev-parse", "--short", "HEAD") + marks
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def where(args) -> str:
    """The tuning problem in words, for the preset, the report and the seeds it ran on."""
    if not args.envelope:
        return "on the default sea"
    return f"over the operating envelope (pipelines.tune.ENVELOPE, {len(ENVELOPE)} conditions, condition k on seed + k)"


def wear_budget(args) -> str:
    """The selection rule's wear budget in words."""
    rev = "" if args.reversals_budget is None else f" and at most {args.reversals_budget:g} reversals"
    return f"rudder travel <= {args.budget:g} deg{rev} per run"


def write_preset(path: Path, name: str, row, trials: pd.DataFrame, args) -> None:
    """The tuned point of ``name`` as a controller preset with its provenance."""
    cls, _, space, _ = problem(name, args.overrides, args.w0_below_waves)
    t = trials[(trials.controller == name) & (trials.trial == row.trial)].iloc[0]
    gains = gains_of(t)
    lines = [
        f"# {LABELS.get(name, name)} tuned {where(args)} by `python -m pipelines.tune` (generated: do not edit).",
        f"# Objective: mean cross-track RMS and rudder travel, {args.runs} replicates of mc.seed={args.train_seed};",
        "# any divergence infeasible; NSGA-II, "
        f"{args.population} x {args.generations} trials, seed {args.seed}; search ranges {cls.__name__}.SEARCH.",
        f"# Chosen: least held-out cross-track RMS with {wear_budget(args)} on "
        f"{args.heldout_runs} replicates of mc.seed={args.heldout_seed}"
        + ("" if row.within_budget else " (no front point within the budget: the least travel)"),
        f"# Held out: cross-track RMS {row.xte_rms_m:.3g} m, rudder travel {row.rudder_travel_deg:.4g} deg, "
        f"{row.n_diverged}/{row.n} diverged. Trial {int(row.trial)}; commit {commit()}, "
        f"{datetime.date.today().isoformat()}.",
        *(f"# Extra overrides: {' '.join(args.overrides)}" for _ in [0] if args.overrides),
        *(["# The ESO's bandwidth searched only up to a third of the peak encounter frequency"] * args.w0_below_waves),
        *(f"{k}: {str(v).lower() if isinstance(v, bool) else v}" for k, v in getattr(cls, "TUNING_FIXED", {}).items()),
        *(f"{k}: {float(gains[k])!r}" for k in space),
    ]
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines) + "\n")


def scored_s(overrides) -> float:
    """The scored part [s] of a run of the problem ``overrides`` set: ``sim.duration`` after the
    run-in (``metrics.run_in``), the window the rudder travel is counted over."""
    cfg = api.compose(list(overrides))
    return cfg.sim.duration - run_in(cfg.metrics.run_in, cfg.sim.duration)


def figure_fronts(
    fronts: pd.DataFrame, stars: pd.DataFrame, path: Path, title: str, scored: float, budget=None
) -> None:
    """Each controller's front (held-out means with 95 % CIs, no diverged replicate) as a line, and
    a point per controller in ``stars`` (``controller``, ``rudder_travel_deg``, ``xte_rms_m``):
    the whole fronts (log scale) and, beside them, the region of the stars."""
    fig, axes = figure(PAGE, 0.42 * PAGE, ncols=2)
    ok = fronts[fronts.n_diverged == 0]
    for ax in axes:
        for name, g in ok.groupby("controller", sort=False):
            g = g.sort_values("rudder_travel_deg")
            ax.errorbar(
                g.rudder_travel_deg,
                g.xte_rms_m,
                yerr=np.clip([g.xte_rms_m - g.xte_rms_m_ci_lo, g.xte_rms_m_ci_hi - g.xte_rms_m], 0, None),
                xerr=np.clip(
                    [g.rudder_travel_deg - g.rudder_travel_deg_ci_lo, g.rudder_travel_deg_ci_hi - g.rudder_travel_deg],
                    0,
                    None,
                ),
                marker="o",
                ms=2.5,
                lw=0.8,
                capsize=1.5,
                color=COLOURS.get(name),
                label=LABELS.get(name, name),
            )
        for _, r in stars.iterrows():
            ax.plot(r.rudder_travel_deg, r.xte_rms_m, "*", ms=9, mfc="none", color=COLOURS.get(r.controller))
        if budget is not None:
            ax.axvline(budget, color="0.4", ls="--", lw=0.8, label=f"budget {budget:g} deg")
        ax.set(xlabel=f"rudder travel [deg per {scored:.0f} s run]", ylabel="cross-track RMS [m]")
    axes[0].set_yscale("log")
    plain_log_ticks(axes[0].yaxis)
    if len(stars):  # the zoom: around the stars, every front point there
        x0, x1 = 0.6 * stars.rudder_travel_deg.min(), 1.3 * max(stars.rudder_travel_deg.max(), budget or 0)
        near = ok[ok.rudder_travel_deg.between(x0, x1)]
        y0 = min(near.xte_rms_m_ci_lo.min(), stars.xte_rms_m.min()) if len(near) else stars.xte_rms_m.min()
        axes[1].set(xlim=(x0, x1), ylim=(0.95 * y0, 2.0 * y0), title="near the tuned points")
    axes[0].set_title("whole fronts")
    # the legend above the panels: inside, it hid the fronts' low-travel end (50-250 m at 50-150 deg)
    handles, names = axes[0].get_legend_handles_labels()
    fig.legend(handles, names, loc="upper center", ncol=len(names), frameon=False, bbox_to_anchor=(0.5, 0.94))
    fig.suptitle(title, fontsize=8)
    fig.tight_layout(rect=(0, 0, 1, 0.86))
    save(fig, path, tight=False)


def command(args) -> str:
    """The command line of a tuning, its settings that differ from the defaults (folders relative to
    the repository)."""
    parts = ["python -m pipelines.tune"]
    if list(args.controllers) != list(CONTROLLERS):
        parts.append("--controllers " + " ".join(args.controllers))
    default = parse_args([])
    names = ("population", "generations", "runs", "train_seed", "heldout_runs", "heldout_seed", "budget")
    for name in (*names, "reversals_budget", "seed"):
        if getattr(args, name) != getattr(default, name):  # what the search ran with, --quick expanded
            parts.append(f"--{name.replace('_', '-')} {getattr(args, name):g}")
    for flag, path, default in (("--out", args.out, ROOT / "results" / "tune"), ("--presets", args.presets, PRESETS)):
        path = Path(path).resolve()
        if path != default:
            parts.append(f"{flag} {path.relative_to(ROOT) if path.is_relative_to(ROOT) else path}")
    flags = [f for f, on in (("--w0-below-waves", args.w0_below_waves), ("--envelope", args.envelope)) if on]
    return " ".join([*parts, *flags, *args.overrides])


def per_condition(selected, by_condition) -> list[str]:
    """The tuned points' held-out metrics per envelope condition, as markdown lines."""
    lines = [
        "",
        "Tuned points per condition of the envelope (held out): cross-track RMS [m] / rudder travel [deg] "
        "(diverged of replicates).",
        "",
    ]
    names = list(dict.fromkeys(by_condition.condition))
    lines += ["| controller | " + " | ".join(names) + " |", "|---|" + "---|" * len(names)]
    for _, r in selected.iterrows():
        g = by_condition[(by_condition.controller == r.controller) & (by_condition.trial == r.trial)]
        g = g.set_index("condition")
        cells = (
            f"{g.xte_rms_m[c]:.2f} / {g.rudder_travel_deg[c]:.0f} ({int(g.n_diverged[c])}/{int(g.n[c])})" for c in names
        )
        lines.append(f"| {LABELS.get(r.controller, r.controller)} | " + " | ".join(cells) + " |")
    return lines


#: how near a bound a tuned gain is flagged, as a fraction of its range (log-scaled where searched so)
EDGE = 0.05


def at_bounds(space: dict, gains: dict) -> list[str]:
    """The gains of ``gains`` within EDGE of a bound of their ``space`` range: ["tau (upper)", ...]."""
    out = []
    for k, t in space.items():
        lo, hi, v = (np.log(x) for x in (t.lo, t.hi, gains[k])) if t.log else (t.lo, t.hi, gains[k])
        where = (v - lo) / (hi - lo)
        if where <= EDGE or where >= 1 - EDGE:
            out.append(f"{k} ({'lower' if where <= EDGE else 'upper'})")
    return out


def report(trials, heldout, selected, args, by_condition=None) -> str:
    extra = f" with {' '.join(args.overrides)}" if args.overrides else ""
    if args.w0_below_waves:
        extra += " (every ESO's bandwidth w0 searched only up to a third of the peak encounter frequency)"
    lines = [
        f"# Controllers tuned alike (generated by `{command(args)}`)",
        "",
        f"Every controller: NSGA-II, {args.population} x {args.generations} = {args.population * args.generations} "
        f"trials {where(args)}{extra}, {args.runs} training replicates of mc.seed={args.train_seed}; the front's "
        f"points re-run on {args.heldout_runs} replicates of mc.seed={args.heldout_seed}; the tuned point: least "
        f"held-out cross-track RMS with {wear_budget(args)} and no divergence. "
        "Mean [95 % CI] on the held-out replicates; failures with their count.",
        "",
        "| controller | front points | feasible trials | tuned: cross-track RMS [m] | rudder travel [deg] "
        "| reversals | time at rate limit | diverged |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for _, r in selected.iterrows():
        t = trials[trials.controller == r.controller]
        nf = int((heldout.controller == r.controller).sum())

        def ci(m, fmt):
            return mean_ci(r, m, fmt)

        lines.append(
            f"| {LABELS.get(r.controller, r.controller)} | {nf} | {int((t.n_diverged == 0).sum())}/{len(t)} | "
            f"{ci('xte_rms_m', '.2f')} | {ci('rudder_travel_deg', '.0f')}"
            f"{'' if r.within_budget else ' (over budget)'} | "
            f"{ci('rudder_reversals', '.0f')} | {ci('frac_rate_limit', '.3f')} | {int(r.n_diverged)}/{int(r.n)} |"
        )
    if by_condition is not None and len(selected):
        lines += per_condition(selected, by_condition)
    lines += ["", "Search ranges (log-uniform; `SEARCH` in shipmc/control/controllers.py) and fixed settings:", ""]
    edges = []
    for name in args.controllers:
        cls, _, space, fixed = problem(name, args.overrides, args.w0_below_waves)
        ranges = ", ".join(f"{k} [{t.lo:g}, {t.hi:g}]" for k, t in space.items())
        lines.append(
            f"- {LABELS.get(name, name)} ({cls.__name__}): {ranges}" + (f"; {', '.join(fixed)}" if fixed else "")
        )
        chosen = selected[selected.controller == name]
        if len(chosen):
            row = trials[(trials.controller == name) & (trials.trial == chosen.trial.iloc[0])].iloc[0]
            if at := at_bounds(space, gains_of(row)):
                edges.append(f"{LABELS.get(name, name)} {', '.join(at)}")
    ship = build.make_ship(api.compose(list(args.overrides)).ship)
    if ship.L / ship.U != controllers.SEARCH_L_OVER_U:
        lines += [
            "",
            f"The ranges are `SEARCH`'s carried to {ship.name}'s own time unit L / U = {ship.L / ship.U:.4g} s "
            f"(`SEARCH` is set for {controllers.SEARCH_L_OVER_U:g} s, YULONG's): each bound times "
            f"{ship.L / ship.U / controllers.SEARCH_L_OVER_U:.4g}^p, p the power of seconds in the gain's unit.",
        ]
    lines += [
        "",
        f"Tuned gains within {EDGE * 100:g} % of their range from a bound (the range, not the controller, may limit "
        f"them): {'; '.join(edges)}."
        if edges
        else f"No tuned gain lies within {EDGE * 100:g} % of its range from a bound.",
    ]
    missing = [c for c in args.controllers if c not in set(selected.controller)]
    if missing:
        lines += ["", f"No feasible tuned point: {', '.join(LABELS.get(c, c) for c in missing)}."]
    return "\n".join(lines) + "\n"


def _tune(job):
    """One controller's study, its feasible front and the front on the held-out replicates (pooled,
    and per condition)."""
    name, args = job
    trials = study(name, args)
    front = pareto(trials)
    print(f"  {name}: {len(front)} front points on the held-out replicates", flush=True)
    return trials, held_out(name, front, args) if len(front) else None


def on_slurm(jobs, args):
    """Each controller's study as a task of one Slurm array (submitit), sharing the journal storage
    in ``--out`` (which must be on a filesystem the nodes share); the tasks' results come back here."""
    try:
        import submitit
    except ImportError:
        raise SystemExit('--launcher slurm needs the [slurm] extra: pip install "shipmc[slurm]"') from None
    ex = submitit.AutoExecutor(folder=args.out / ".submitit" / "%j", cluster="slurm")
    ex.update_parameters(
        timeout_min=args.slurm_timeout, cpus_per_task=1, mem_gb=2, slurm_array_parallelism=len(jobs), name="shipmc-tune"
    )
    if args.partition:
        ex.update_parameters(slurm_partition=args.partition)
    tasks = ex.map_array(_tune, jobs)
    print(f"submitted Slurm array {tasks[0].job_id.split('_')[0]} ({len(tasks)} studies)", flush=True)
    return [t.result() for t in tasks]


def count(lo: int):
    """An argparse type: a whole number >= ``lo``."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r}: expected a whole number >= {lo}") from None
        if value < lo:
            raise argparse.ArgumentTypeError(f"{value}: expected a whole number >= {lo}")
        return value

    return parse


def positive(text: str) -> float:
    """An argparse type: a finite number > 0."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: expected a number > 0") from None
    if not np.isfinite(value) or value <= 0:
        raise argparse.ArgumentTypeError(f"{value:g}: expected a finite number > 0")
    return value


def parse_args(argv=None) -> argparse.Namespace:
    """The tuning's settings from the command line; ``--quick`` expanded."""
    ap = ArgumentParser(prog="python -m pipelines.tune", description=__doc__.split("\n")[0])
    ap.add_argument("--controllers", nargs="+", default=list(CONTROLLERS))
    ap.add_argument("--population", type=count(1), default=16, help="candidates per NSGA-II generation")
    ap.add_argument("--generations", type=count(1), default=8)
    ap.add_argument("--runs", type=count(1), default=16, help="training replicates")
    ap.add_argument("--train-seed", type=count(0), default=1000)
    ap.add_argument("--heldout-runs", type=count(1), default=128)
    ap.add_argument("--heldout-seed", type=count(0), default=2000)
    ap.add_argument("--budget", type=positive, default=400.0, help="rudder travel budget [deg per run]")
    ap.add_argument(
        "--reversals-budget", type=positive, default=None, help="and rudder reversals per run (default: no limit)"
    )
    ap.add_argument("--seed", type=count(0), default=0, help="the samplers' seed")
    ap.add_argument(
        "--w0-below-waves",
        action="store_true",
        help="search every ESO's bandwidth only up to a third of the peak encounter frequency (the advisory's limit)",
    )
    ap.add_argument(
        "--envelope",
        action="store_true",
        help=f"tune over the operating envelope (ENVELOPE, {len(ENVELOPE)} conditions), not the default sea alone",
    )
    ap.add_argument("--workers", type=count(1), default=CORES, help="controllers' studies in parallel (local)")
    ap.add_argument("--launcher", choices=("local", "slurm"), default="local", help="slurm: one array task a study")
    ap.add_argument("--partition", default=None, help="Slurm partition (default: the cluster's)")
    ap.add_argument("--slurm-timeout", type=count(1), default=240, help="minutes per Slurm task")
    ap.add_argument("--out", type=Path, default=ROOT / "results" / "tune")
    ap.add_argument("--presets", type=Path, default=PRESETS, help="where the tuned presets go")
    ap.add_argument("--quick", action="store_true", help="a tiny tuning (60 s runs, 4 x 2 trials): a check")
    ap.add_argument(
        "--from-csv",
        action="store_true",
        help="redo tuning.md and the fronts figure from OUT's trials.csv, fronts.csv and selected.csv, no tuning",
    )
    ap.add_argument("overrides", nargs="*", help="shipmc overrides applied to every run (e.g. waves.Hs=5)")
    args = ap.parse_args(argv)
    # overrides typed after --controllers' names (which never hold "=") are overrides all the same
    args.overrides = [c for c in args.controllers if "=" in c] + list(args.overrides)
    args.controllers = [c for c in args.controllers if "=" not in c]
    if not args.controllers:
        ap.error("--controllers: no name given; allowed: controller options, e.g. --controllers pid eso_bftsm")
    for o in args.overrides:  # the replicates are the tuning's own settings, not an override's
        key = o.split("=", 1)[0].lstrip("+~")
        if key in ("mc.runs", "mc.seed"):
            ap.error(
                f"{o}: the training replicates are set by --runs and --train-seed, the held-out ones by "
                "--heldout-runs and --heldout-seed"
            )
    if args.quick:
        k = len(ENVELOPE) if args.envelope else 1
        args.population, args.generations, args.runs, args.heldout_runs = 4, 2, 2 * k, 4 * k
        args.overrides = ["sim.duration=60", "metrics.run_in=null", *args.overrides]  # as compare --quick
    k = len(conditions(args))
    for flag in ("runs", "heldout_runs"):  # every condition the same replicates: the means weigh them alike
        if getattr(args, flag) % k:
            ap.error(f"--{flag.replace('_', '-')} {getattr(args, flag)}: allowed a multiple of the {k} conditions")
    return args


def main(argv=None) -> None:
    args = parse_args(argv)
    if args.from_csv:  # the report of a finished tuning again (new labels, say), nothing re-run
        names = ("trials.csv", "fronts.csv", "selected.csv")
        if missing := [f for f in names if not (args.out / f).is_file()]:
            raise ConfigError(
                f"--from-csv: {args.out} has no {', '.join(missing)}; allowed: the folder of a finished tuning"
            )
        trials, heldout, selected = (pd.read_csv(args.out / f) for f in names)
        by_condition = pd.read_csv(args.out / "conditions.csv") if args.envelope else None
        report_files(trials, heldout, selected, args, by_condition)
        return
    for folder in (args.out, args.presets):  # before any work, not after the whole tuning
        folder.mkdir(parents=True, exist_ok=True)
        if not os.access(folder, os.W_OK):
            raise ConfigError(f"{folder}: not writable; allowed: a folder this user can write (--out, --presets)")
    with manifest.lock(args.out, "another --out"):  # one tuning per folder: two would write one journal
        tune(args)


def tune(args) -> None:
    """The tuning ``args`` describe, into ``args.out`` and ``args.presets``."""
    for name in args.controllers:
        problem(name, args.overrides, args.w0_below_waves)  # a bad controller or override fails here, before any work
    print(
        f"tuning {len(args.controllers)} controllers: {args.population} x {args.generations} trials each, "
        f"{args.runs} replicates per trial, into {args.out}",
        flush=True,
    )
    jobs = [(c, args) for c in args.controllers]
    if args.launcher == "slurm":
        results = on_slurm(jobs, args)
    elif args.workers > 1 and len(jobs) > 1:
        import multiprocessing as mp
        from concurrent.futures import ProcessPoolExecutor

        with ProcessPoolExecutor(min(args.workers, len(jobs)), mp_context=mp.get_context("fork")) as pool:
            results = list(pool.map(_tune, jobs))
    else:
        results = [_tune(j) for j in jobs]
    trials = pd.concat([t for t, _ in results], ignore_index=True)
    trials.to_csv(args.out / "trials.csv", index=False)
    heldout = pd.concat([h[0] for _, h in results if h is not None], ignore_index=True)
    by_condition = None
    if args.envelope:
        by_condition = pd.concat([h[1] for _, h in results if h is not None], ignore_index=True)
        by_condition.to_csv(args.out / "conditions.csv", index=False)
    train = trials.set_index(["controller", "trial"])[list(OBJECTIVES)].add_prefix("train_")
    heldout.join(train, on=["controller", "trial"]).to_csv(args.out / "fronts.csv", index=False)
    selected = select(heldout, args.budget, args.reversals_budget)
    selected.to_csv(args.out / "selected.csv", index=False)
    for _, r in selected.iterrows():
        write_preset(args.presets / f"{r.controller}.yaml", r.controller, r, trials, args)
    report_files(trials, heldout, selected, args, by_condition)


def report_files(trials, heldout, selected, args, by_condition=None) -> None:
    """fig_fronts, tuning.md and settings.json of a tuning into ``args.out``."""
    title = "Pareto fronts, held-out replicates (95 % CI; star: the tuned point)"
    if args.envelope:
        title += "; means over the envelope"
    figure_fronts(heldout, selected, args.out / "fig_fronts", title, scored_s(args.overrides), budget=args.budget)
    (args.out / "tuning.md").write_text(report(trials, heldout, selected, args, by_condition))
    (args.out / SETTINGS_FILE).write_text(json.dumps(recorded(args), indent=1) + "\n")
    print((args.out / "tuning.md").read_text())


def run(argv=None) -> int:
    """``main`` with its errors as one line: an input error (exit 2), a disk that fails (exit 1), an
    interruption (exit 130); the journal keeps every finished trial, and a rerun resumes."""
    try:
        main(argv)
    except ConfigError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    except OSError as e:
        print(f"error: {e.filename or ''}: {e.strerror or e}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("interrupted: the journal keeps the finished trials; the same command resumes", file=sys.stderr)
        return 130
    return 0


if __name__ == "__main__":
    sys.exit(run())
