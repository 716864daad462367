"""Robustness study the paper did not run: python -m pipelines.robustness [--quick] [--out DIR].

Every controller across wave heights, steering-gear rate limits, initial offsets and model
uncertainty, on common random numbers (``--plant clarke|mmg``: on a 3-DOF truth plant instead of the
design model, without the K, T, alpha perturbation); per cell the failure rate (diverged replicates) and the
rudder wear.  Writes ``cells.csv`` (one row per cell), ``failure_rate.{csv,md}``,
``rudder_travel.{csv,md}``, ``xte_steady.{csv,md}``, ``fig_failure_rate.png``,
``fig_rudder_wear.png`` and ``finding.md`` into results/robustness/.
"""

from __future__ import annotations

import argparse
import itertools
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
import pandas as pd

from pipelines.common import CORES, LABELS, cfg_of, plt, save
from shipmc import montecarlo

CONTROLLERS = ("eso_bftsm", "eso_bftsm_robust", "eso_bntsm", "backstepping", "pid")
HS = (1.0, 3.0, 5.0)
RATES = (2.3, 10.0)  # deg/s: the IMO minimum and a fast gear
STARTS = {"on track": ["start=on_track"], "20 deg / 100 m off": ["start=offset"]}
UNCERTAINTY = (0.0, 20.0)  # +- % on K, T, alpha


def cell(args):
    ctrl, Hs, rate, start, unc, runs, duration, truth = args
    over = [
        "scenario=paper",  # the study of the paper's setting (results/robustness/)
        *truth,
        f"controller={ctrl}",
        f"waves.Hs={Hs}",
        f"ship.rate_max_deg_s={rate}",
        f"mc.runs={runs}",
        f"sim.duration={duration}",
        "metrics.steady_after=400" if duration > 400 else f"metrics.steady_after={duration / 2}",
        *STARTS[start],
    ] + ([f"mc.perturb.K_pct={unc}", f"mc.perturb.T_pct={unc}", f"mc.perturb.alpha_pct={unc}"] if unc else [])
    df = montecarlo.run(cfg_of(*over), workers=1)
    ok = df[df.status != "diverged"]
    return dict(
        controller=ctrl,
        Hs_m=Hs,
        rate_max_deg_s=rate,
        start=start,
        uncertainty_pct=unc,
        n=len(df),
        n_diverged=int((df.status == "diverged").sum()),
        failure_rate=float((df.status == "diverged").mean()),
        rudder_travel_deg=ok.rudder_travel_deg.mean(),
        rudder_reversals=ok.rudder_reversals.mean(),
        xte_rms_steady_m=ok.xte_rms_steady_m.mean(),
        rudder_max_deg=ok.rudder_max_deg.mean(),
        frac_rate_limit=ok.frac_rate_limit.mean(),
    )


def wide(cells, value, fmt):
    t = cells.pivot_table(
        index=["start", "uncertainty_pct", "rate_max_deg_s", "Hs_m"],
        columns="controller",
        values=value,
        aggfunc="first",
    )[list(CONTROLLERS)]
    t.columns = [LABELS[c] for c in t.columns]
    return t.map(fmt).reset_index()


def finding(cells) -> str:
    HS, RATES, UNCERTAINTY = (sorted(cells[k].unique()) for k in ("Hs_m", "rate_max_deg_s", "uncertainty_pct"))
    by = cells.groupby("controller")
    fail = by.failure_rate.mean()
    lines = [
        "# Robustness: what the paper did not test",
        "",
        f"{int(cells.n.iloc[0])} replicates per cell; {len(cells)} cells: wave height "
        f"{', '.join(f'{h:g}' for h in HS)} m x gear rate {', '.join(f'{r:g}' for r in RATES)} deg/s "
        f"x start ({', '.join(STARTS)}) x model uncertainty "
        f"{', '.join(f'±{u:g}' for u in UNCERTAINTY)} % on K, T, alpha.",
        "",
        "| controller | mean failure rate | cells with any failure | mean rudder travel of the survivors [deg] |",
        "|---|---|---|---|",
    ]
    for c in CONTROLLERS:
        g = cells[cells.controller == c]
        lines.append(
            f"| {LABELS[c]} | {fail[c]:.0%} | {int((g.failure_rate > 0).sum())} / {len(g)} | "
            f"{g.rudder_travel_deg.mean():.0f} |"
        )
    slow = cells[cells.rate_max_deg_s == min(RATES)].groupby("controller").failure_rate.mean()
    off = cells[cells.start != "on track"].groupby("controller").failure_rate.mean()
    lines += [
        "",
        f"With the {min(RATES):g} deg/s gear the failure rates are "
        + ", ".join(f"{LABELS[c]} {slow[c]:.0%}" for c in CONTROLLERS)
        + "; from the "
        "20 deg / 100 m start " + ", ".join(f"{LABELS[c]} {off[c]:.0%}" for c in CONTROLLERS) + ".",
    ]
    return "\n".join(lines) + "\n"


def main(argv=None):
    p = argparse.ArgumentParser(description="Monte-Carlo robustness study")
    p.add_argument("--quick", action="store_true", help="few replicates, short runs (tests)")
    p.add_argument("--out", default="results/robustness")
    p.add_argument(
        "--plant",
        default="norrbin",
        choices=("norrbin", "clarke", "mmg"),
        help="truth plant (ship.model); mmg runs KVLCC2. On a 3-DOF truth the mismatch is structural: "
        "no K, T, alpha perturbation",
    )
    args = p.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    runs, duration = (2, 30.0) if args.quick else (16, 800.0)
    grid = (
        (CONTROLLERS, HS[1:2], RATES[:1], STARTS, UNCERTAINTY[:1])
        if args.quick
        else (CONTROLLERS, HS, RATES, STARTS, UNCERTAINTY)
    )
    truth = [] if args.plant == "norrbin" else [f"ship.model={args.plant}"]
    if args.plant == "mmg":
        truth.insert(0, "ship=kvlcc2")
    if truth:
        grid = grid[:-1] + (UNCERTAINTY[:1],)
    jobs = [(c, h, r, s, u, runs, duration, truth) for c, h, r, s, u in itertools.product(*grid)]
    with ProcessPoolExecutor(max_workers=CORES) as pool:
        cells = pd.DataFrame(list(pool.map(cell, jobs)))
    cells.to_csv(out / "cells.csv", index=False)
    for name, value, fmt in (
        ("failure_rate", "failure_rate", lambda v: f"{v:.0%}"),
        ("rudder_travel", "rudder_travel_deg", lambda v: "n/a" if np.isnan(v) else f"{v:.0f}"),
        ("xte_steady", "xte_rms_steady_m", lambda v: "n/a" if np.isnan(v) else f"{v:.3g}"),
    ):
        t = wide(cells, value, fmt)
        t.to_csv(out / f"{name}.csv", index=False)
        (out / f"{name}.md").write_text(t.to_markdown(index=False) + "\n")
    fig, axes = plt.subplots(1, 2, figsize=(10, 4), sharey=True)
    for ax, start in zip(axes, STARTS):
        g = cells[cells.start == start].groupby(["controller", "rate_max_deg_s"]).failure_rate.mean().unstack(0)
        for c in CONTROLLERS:
            ax.plot(g.index, 100 * g[c], "o-", label=LABELS[c])
        ax.set(xlabel="rudder rate limit [deg/s]", title=f"start {start}")
    axes[0].set_ylabel("failure rate [%] (mean over Hs, uncertainty)")
    axes[0].legend(fontsize=8)
    save(fig, out / "fig_failure_rate.png")
    fig, ax = plt.subplots(figsize=(6, 4))
    g = cells[(cells.start == "on track") & (cells.uncertainty_pct == 0)]
    for c in CONTROLLERS:
        for r, ls in zip(RATES, ("-", "--")):
            h = g[(g.controller == c) & (g.rate_max_deg_s == r)]
            ax.plot(h.Hs_m, h.rudder_travel_deg, ls, marker="o", label=f"{LABELS[c]}, {r:g} deg/s")
    ax.set(
        xlabel="significant wave height Hs [m]",
        ylabel=f"rudder travel in {duration:g} s [deg]",
        title="Rudder wear (survivors, on-track start)",
    )
    ax.legend(fontsize=7)
    save(fig, out / "fig_rudder_wear.png")
    text = finding(cells) + (f"\nTruth plant: {' '.join(truth)}.\n" if truth else "")
    (out / "finding.md").write_text(text)
    print(text)


if __name__ == "__main__":
    main()
