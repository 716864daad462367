"""Rudder wear in a physical sea: python -m pipelines.seastudy [--quick] [--out DIR].

Every controller as a 10 Hz autopilot on the physical sea (the default config: hull wave loads,
marine sensors), with and without the Kalman wave filter, over the paper's Table 1 wave heights
(waves at 135 deg, bow-quartering on the track's mean course) and over the wave direction at
Hs = 3 m; common random numbers (replicate i sees the same sea and the same sensor noise in every
cell).  Per cell: failure rate with its Wilson 95 % interval, and over the replicates that did
not diverge the mean and 95 % bootstrap CI of rudder travel, reversals, time at the rate limit
and cross-track RMS; per controller and sea the paired effect of the wave filter.

Writes ``cells.csv``, ``filter_effect.csv``, ``loads.csv`` (the expected wave loads per Hs),
``table_hs.md``, ``fig_wear_vs_hs.png``,
``fig_wear_vs_direction.png`` and ``finding.md`` (generated: rewritten by every run) into
results/sea/.
"""

from __future__ import annotations

import itertools
from pathlib import Path

import numpy as np
import pandas as pd

from pipelines.args import ArgumentParser
from pipelines.common import (
    COLOURS,
    CORES,
    LABELS,
    PAGE,
    cfg_of,
    figure,
    no_failures_said,
    plain_log_ticks,
    run_cells,
    save,
)

# every controller with the gains pipelines.tune gave it on the default sea (the same tuning effort,
# docs/compare.md); the hand-tuned eso_bftsm_robust and the paper's gains are not ranked here
from pipelines.tune import CONTROLLERS
from shipmc.reporting import aggregation
from shipmc.reporting.aggregation import cell_table
from shipmc.running import api
from shipmc.simulation import metrics

FILTERS = ("kalman", "none")
HS = (1.0, 2.0, 3.0, 4.0, 5.0, 6.0)
DIRECTIONS = (45.0, 90.0, 135.0, 180.0)  # deg, the direction the waves travel towards (0 following)
KEYS = ("controller", "wave_filter", "Hs_m", "chi_deg")
METRICS = ("rudder_travel_deg", "rudder_reversals", "frac_rate_limit", "xte_rms_m", "heading_err_rms_deg")


def loads_table() -> pd.DataFrame:
    """Expected wave loads on YULONG at 7.2 m/s, waves at 135 deg on a northward course, per Hs:
    WF yaw std, mean yaw drift (also as a fraction of the rudder's authority b 35 deg) and mean
    sway drift velocity, from the spectrum (no simulation)."""
    rows = []
    for Hs in HS:
        e = api.expected_loads(cfg_of(f"waves.Hs={Hs}"))
        rows.append(
            dict(
                Hs_m=Hs,
                psi_w_std_deg=np.rad2deg(e["psi_w_std"]),
                mean_drift_rad_s2=e["w"],
                mean_drift_over_rudder_authority=e["w_over_authority"],
                sway_drift_m_s=e["v"],
            )
        )
    return pd.DataFrame(rows)


def run_cell(args):
    ctrl, filt, Hs, chi, runs, duration = args
    cfg = cfg_of(
        f"controller={ctrl}",
        "tuning=physical",
        f"wave_filter={filt}",
        f"waves.Hs={Hs}",
        f"waves.chi_deg={chi}",
        f"mc.runs={runs}",
        f"sim.duration={duration}",
        f"metrics.steady_after={duration / 2}",
    )
    df = api.simulate(cfg, workers=1)
    for k, v in (("chi_deg", chi), ("Hs_m", Hs), ("wave_filter", filt), ("controller", ctrl)):
        df.insert(0, k, v)
    return df


def filter_effect(rep: pd.DataFrame) -> pd.DataFrame:
    """Paired (common random numbers) difference kalman - none of the rudder travel, per
    controller and sea, over the replicates that survived both."""
    rows = []
    for (ctrl, Hs, chi), g in rep.groupby(["controller", "Hs_m", "chi_deg"], sort=False):
        d = aggregation.paired_differences(
            g[g.wave_filter == "kalman"], g[g.wave_filter == "none"], "rudder_travel_deg"
        )
        lo, hi = aggregation.bootstrap_ci(d)
        rows.append(
            dict(
                controller=ctrl,
                Hs_m=Hs,
                chi_deg=chi,
                n_pairs=d.size,
                travel_diff_deg=d.mean() if d.size else np.nan,
                ci_lo=lo,
                ci_hi=hi,
            )
        )
    return pd.DataFrame(rows)


def fmt(m, lo, hi, digits=0):
    return "n/a" if not np.isfinite(m) else f"{m:.{digits}f} [{lo:.{digits}f}, {hi:.{digits}f}]"


def wear_figure(c: pd.DataFrame, x: str, xlabel: str, path: Path):
    fig, axes = figure(PAGE, 2.6, ncols=3)
    for ax, (m, label) in zip(
        axes,
        (
            ("rudder_travel_deg", metrics.label("rudder_travel_deg")),
            ("xte_rms_m", metrics.label("xte_rms_m")),
            ("failure_rate", "failure rate [-]"),
        ),
        strict=True,
    ):
        for ctrl, filt in itertools.product(CONTROLLERS, FILTERS):
            g = c[(c.controller == ctrl) & (c.wave_filter == filt)].sort_values(x)
            if g.empty:
                continue
            lo, hi = (g.failure_ci_lo, g.failure_ci_hi) if m == "failure_rate" else (g[f"{m}_ci_lo"], g[f"{m}_ci_hi"])
            ls = "-" if filt == "kalman" else "--"
            ax.plot(
                g[x],
                g[m],
                ls,
                marker="o",
                ms=3,
                color=COLOURS[ctrl],
                label=f"{LABELS[ctrl]}" if filt == "kalman" else None,
            )
            ax.fill_between(g[x], lo, hi, color=COLOURS[ctrl], alpha=0.15, lw=0)
        ax.set(xlabel=xlabel, ylabel=label)
        if m == "xte_rms_m":
            ax.set_yscale("log")
            plain_log_ticks(ax.yaxis)
    no_failures_said(axes[2], c, "bands")
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(
        handles,
        labels,
        loc="upper center",
        ncol=5,
        fontsize=6,
        frameon=False,
        title="solid: Kalman wave filter, dashed: none; bands: 95 % CI",
        title_fontsize=6,
    )
    fig.tight_layout(rect=(0, 0, 1, 0.84))
    save(fig, path, tight=False)


def finding(c: pd.DataFrame, eff: pd.DataFrame, runs: int, duration: float) -> str:
    hs = c[c.chi_deg == 135.0]
    lines = [
        "# Rudder wear in a physical sea (generated by `python -m pipelines.seastudy`)",
        "",
        f"{runs} replicates of {duration:g} s per cell, common random numbers; YULONG at 7.2 m/s, "
        "3 deg/s gear, marine sensors, 10 Hz autopilot; waves at 135 deg for the Hs sweep. "
        "Mean [95 % CI] over the replicates that did not diverge; failure rate with its Wilson interval.",
        "",
        "| controller | filter | Hs [m] | failed | rudder travel [deg] | reversals | cross-track RMS [m] |",
        "|---|---|---|---|---|---|---|",
    ]
    for _, r in hs.iterrows():
        if r.Hs_m not in (1.0, 3.0, 6.0):
            continue
        lines.append(
            f"| {LABELS[r.controller]} | {r.wave_filter} | {r.Hs_m:g} | {r.n_diverged}/{r.n} | "
            f"{fmt(r.rudder_travel_deg, r.rudder_travel_deg_ci_lo, r.rudder_travel_deg_ci_hi)} | "
            f"{fmt(r.rudder_reversals, r.rudder_reversals_ci_lo, r.rudder_reversals_ci_hi)} | "
            f"{fmt(r.xte_rms_m, r.xte_rms_m_ci_lo, r.xte_rms_m_ci_hi, 2)} |"
        )
    e = eff[(eff.chi_deg == 135.0) & eff.travel_diff_deg.notna()]
    lines += ["", "Effect of the Kalman wave filter on rudder travel (paired, kalman - none, Hs sweep):", ""]
    for ctrl in CONTROLLERS:
        g = e[e.controller == ctrl]
        if g.empty:
            lines.append(f"- {LABELS[ctrl]}: no pair where both survived.")
            continue
        parts = ", ".join(
            f"Hs {r.Hs_m:g} m: {r.travel_diff_deg:+.0f} [{r.ci_lo:+.0f}, {r.ci_hi:+.0f}] deg" for _, r in g.iterrows()
        )
        lines.append(f"- {LABELS[ctrl]}: {parts}")
    broke = c[c.failure_rate > 0].groupby("controller").size()
    lines += [
        "",
        "Cells with any failure, per controller: "
        + ", ".join(f"{LABELS[k]} {broke.get(k, 0)}/{int((c.controller == k).sum())}" for k in CONTROLLERS)
        + ".",
    ]
    return "\n".join(lines) + "\n"


def main(argv=None):
    p = ArgumentParser(description="rudder wear in a physical sea")
    p.add_argument("--quick", action="store_true", help="few replicates, short runs (tests)")
    p.add_argument("--out", default="results/sea")
    args = p.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    runs, duration = (2, 40.0) if args.quick else (32, 750.0)  # 600 s scored after the run-in
    hs, dirs = (HS[::5], DIRECTIONS[::2]) if args.quick else (HS, DIRECTIONS)
    jobs = [(c, f, h, 135.0, runs, duration) for c, f, h in itertools.product(CONTROLLERS, FILTERS, hs)]
    jobs += [(c, f, 3.0, d, runs, duration) for c, f, d in itertools.product(CONTROLLERS, FILTERS, dirs) if d != 135.0]
    print(f"{len(jobs)} cells x {runs} replicates x {duration:g} s on {CORES} processes", flush=True)
    rep = run_cells(run_cell, jobs)
    c, eff = cell_table(rep, KEYS, METRICS), filter_effect(rep)
    loads_table().round(6).to_csv(out / "loads.csv", index=False)
    c.to_csv(out / "cells.csv", index=False)
    eff.to_csv(out / "filter_effect.csv", index=False)
    t = c[c.chi_deg == 135.0].pivot_table(
        index="Hs_m", columns=["controller", "wave_filter"], values="rudder_travel_deg"
    )
    (out / "table_hs.md").write_text(
        "**Rudder travel [deg] in " + f"{duration:g} s, waves at 135 deg**\n\n" + t.round(0).to_markdown() + "\n"
    )
    wear_figure(c[c.chi_deg == 135.0], "Hs_m", "Hs [m]", out / "fig_wear_vs_hs.png")
    wear_figure(c[c.Hs_m == 3.0], "chi_deg", "wave direction [deg], 180: head", out / "fig_wear_vs_direction.png")
    text = finding(c, eff, runs, duration)
    (out / "finding.md").write_text(text)
    print(text)


if __name__ == "__main__":
    main()
