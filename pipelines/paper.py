"""Reproduce the paper: python -m pipelines.paper [--quick] [--out DIR] regenerates results/paper/.

Writes ``sensitivity_a1.{csv,md}`` (the a1 = 1/T choice against the printed a1 = K/T),
``table1.csv`` (Hs, PM peak frequency and period, encounter peak frequencies), the figures
``fig04_spectra.png`` ... ``fig11_heading_comparison.png`` in the spirit of the paper's Figs 4-11,
and ``comparison.csv``/``comparison.md``: ESO-BFTSM vs ESO-BNTSM vs ESO-backstepping over
Monte-Carlo replicates on common random numbers (mean [95 % bootstrap CI]).
Scenario: ``scenario=paper`` (the paper's YULONG, 7.2 m/s, Hs = 3 m, its track and gains, the
calibrated sea and true-state feedback).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

import shipmc
from pipelines.args import ArgumentParser
from pipelines.common import COLOURS, COLUMN, LABELS, PAGE, deg, figure, monte_carlo, save, trajectory
from shipmc.environment.waves import encounter_frequency, pm_peak_frequency, pm_spectrum
from shipmc.reporting import aggregation, tables

CONTROLLERS = ("eso_bftsm", "eso_bntsm", "backstepping")
METRICS = ("xte_rms_m", "settling_time_s", "s_conv_time_s", "rudder_max_deg", "rudder_travel_deg", "rudder_reversals")


def table1(U=7.2):
    Hs = np.arange(1, 7, dtype=float)
    wp = pm_peak_frequency(Hs)
    return pd.DataFrame(
        {
            "Hs_m": Hs,
            "omega_p_rad_s": wp.round(4),
            "T_p_s": (2 * np.pi / wp).round(2),
            "omega_e_peak_head_seas_rad_s": encounter_frequency(wp, U, np.pi).round(4),
            "omega_e_peak_chi45_rad_s": encounter_frequency(wp, U, np.pi / 4).round(4),
        }
    )


def fig_spectra(out):
    w = np.linspace(0.2, 3.0, 600)
    fig, ax = figure(COLUMN)
    for Hs in range(1, 7):
        ax.plot(w, pm_spectrum(w, Hs), label=f"Hs = {Hs} m")
    ax.set(xlabel="wave frequency ω [rad/s]", ylabel="S(ω) [m² s]", title="PM spectra (Table 1 heights)")
    ax.legend()
    save(fig, out / "fig04_spectra.png")


def _with_zoom(path, t, series, window, ylabel, title):
    """``series`` [(y, style, colour, label)] over the whole run, and below it the time ``window``
    magnified (shaded above), where the paper argues about smoothness; the legend under both."""
    fig, (ax, zoom) = figure(COLUMN, 3.6, nrows=2)
    k = (t >= window[0]) & (t <= window[1])
    for y, style, colour, label in series:
        ax.plot(t, y, style, color=colour, lw=0.7, label=label)
        zoom.plot(t[k], y[k], style, color=colour, lw=0.9)
    ax.axvspan(*window, color="0.85", zorder=0)
    ax.set(ylabel=ylabel, title=title)
    zoom.set(xlabel="time [s]", ylabel=ylabel, title=f"{window[0]:g} to {window[1]:g} s magnified")
    handles, labels = ax.get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=min(3, len(labels)), frameon=False)
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    save(fig, path, tight=False)


def fig_single(out, tr, track_y):
    t = tr["t"]
    c = COLOURS["eso_bftsm"]
    # where curves coincide at plot scale, the error is what shows the tracking: a panel below
    fig, (ax, er) = figure(PAGE, 3.6, nrows=2, sharex=True, gridspec_kw={"height_ratios": [2, 1]})
    ax.plot(t, track_y, "k--", label="desired y_d")
    ax.plot(t, tr["y"], color=c, label="ship y (ESO-BFTSM)")
    ax.set(ylabel="lateral position y [m]", title="Lateral position (cf. Fig. 5)")
    ax.legend(loc="lower left")
    er.plot(t, tr["y"] - track_y, color=c)
    er.set(xlabel="time [s]", ylabel="y - y_d [m]")
    save(fig, out / "fig05_lateral_position.png")
    fig, (ax, er) = figure(PAGE, 3.4, nrows=2, sharex=True, gridspec_kw={"height_ratios": [2, 1]})
    xs = np.linspace(0, tr["x"].max(), 800)
    ax.plot(xs, 300 * np.sin(0.0004 * np.pi * xs), "k--", label="desired track")
    ax.plot(tr["x"], tr["y"], color=c, label="ship (ESO-BFTSM)")
    ax.set(ylabel="y (east) [m]", title="Trajectory (cf. Fig. 6)")
    ax.legend(loc="lower left")
    # ship and track coincide at this scale: the cross-track error along the track shows the tracking
    er.plot(tr["x"], tr["dy"], color=c)
    er.set(xlabel="x (north) [m]", ylabel="cross-track dy [m]")
    save(fig, out / "fig06_trajectory.png")
    _with_zoom(
        out / "fig07_sliding_surface.png",
        t,
        [(tr["s"], "-", c, "s")],
        (150, 400),
        "s [rad]",
        "Sliding surface (cf. Fig. 7)",
    )
    _with_zoom(
        out / "fig08_rudder.png",
        t,
        [
            (deg(tr["delta"]), "-", c, "δ"),
            (deg(tr["delta_E"]).clip(-40, 40), ":", "0.3", "command δ_E (clipped to ±40)"),
        ],
        (600, 700),
        "rudder angle δ [deg]",
        "Rudder angle (cf. Fig. 8)",
    )
    fig, (ax, er) = figure(COLUMN, 3.2, nrows=2, sharex=True, gridspec_kw={"height_ratios": [2, 1]})
    ax.plot(t, deg(tr["psi"]), color=c, label="ψ")
    ax.plot(t, deg(tr["psi_d"]), "k--", lw=0.8, label="ψ_d")
    ax.set(ylabel="heading [deg]", title="Heading (cf. Fig. 9)")
    ax.legend(loc="lower left")
    er.plot(t, deg(tr["e1"]), color=c)
    er.set(xlabel="time [s]", ylabel="ψ - ψ_d [deg]")
    save(fig, out / "fig09_heading.png")


def fig_comparison(out, trs):
    _with_zoom(
        out / "fig10_rudder_comparison.png",
        next(iter(trs.values()))["t"],
        [(deg(tr["delta"]), "-", COLOURS[c], LABELS[c]) for c, tr in trs.items()],
        (600, 700),
        "rudder angle δ [deg]",
        "Rudder angle comparison (cf. Fig. 10)",
    )
    # the headings coincide at plot scale: the heading errors are the comparison
    fig, (ax, er) = figure(COLUMN, 3.2, nrows=2, sharex=True, gridspec_kw={"height_ratios": [1, 1]})
    for c, tr in trs.items():
        ax.plot(tr["t"], deg(tr["psi"]), lw=0.8, color=COLOURS[c], label=LABELS[c])
        er.plot(tr["t"], deg(tr["e1"]), lw=0.8, color=COLOURS[c])
    ax.set(ylabel="heading ψ [deg]", title="Heading comparison (cf. Fig. 11)")
    er.set(xlabel="time [s]", ylabel="ψ - ψ_d [deg]")
    fig.legend(*ax.get_legend_handles_labels(), loc="lower center", ncol=3, frameon=False)
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    save(fig, out / "fig11_heading_comparison.png", tight=False)


def comparison(runs, duration):
    rep = monte_carlo(
        {
            (("controller", c),): ["scenario=paper", f"controller={c}", f"mc.runs={runs}", f"sim.duration={duration}"]
            for c in CONTROLLERS
        }
    )
    summ = aggregation.cell_summary(rep, ["controller"])
    s = summ[summ.metric.isin(METRICS)]
    s = s.assign(cell=[tables.cell(m, lo, hi) for m, lo, hi in zip(s["mean"], s.ci_lo, s.ci_hi)])
    wide = s.pivot(index="metric", columns="controller", values="cell").loc[list(METRICS), list(CONTROLLERS)]
    wide.columns = [LABELS[c] for c in wide.columns]
    nd = rep.groupby("controller").status.apply(lambda x: int((x == "diverged").sum()))
    wide.loc["diverged replicates"] = [f"{nd[c]} / {runs}" for c in CONTROLLERS]
    return rep, wide


def sensitivity_a1(runs, duration):
    """ESO-BFTSM on the paper scenario with a1 = 1/T (Norrbin's beta = 1/K, our reading) and with
    the printed a1 = K beta / T at beta = 1 (a1 = K/T), in design model and plant alike."""
    base = ["scenario=paper", f"mc.runs={runs}", f"sim.duration={duration}"]
    rep = monte_carlo({(("a1", "1/T"),): base, (("a1", "K/T"),): [*base, "ship.norrbin_beta=1"]})
    s = aggregation.cell_summary(rep, ["a1"])
    s = s[s.metric.isin(METRICS)]
    s = s.assign(cell=[tables.cell(m, lo, hi) for m, lo, hi in zip(s["mean"], s.ci_lo, s.ci_hi)])
    wide = s.pivot(index="metric", columns="a1", values="cell").loc[list(METRICS), ["1/T", "K/T"]]
    nd = rep.groupby("a1").status.apply(lambda x: int((x == "diverged").sum()))
    wide.loc["diverged replicates"] = [f"{nd[c]} / {runs}" for c in ("1/T", "K/T")]
    return wide


def main(argv=None):
    p = ArgumentParser(description="reproduce the paper's figures and tables")
    p.add_argument("--quick", action="store_true", help="short runs, few replicates (tests)")
    p.add_argument("--out", default="results/paper")
    args = p.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    duration, runs = (200, 4) if args.quick else (1400, 64)
    table1().to_csv(out / "table1.csv", index=False)
    fig_spectra(out)
    trs = {c: trajectory("scenario=paper", f"controller={c}", f"sim.duration={duration}") for c in CONTROLLERS}
    tr = trs["eso_bftsm"]
    fig_single(out, tr, 300 * np.sin(0.0004 * np.pi * tr["x"]))
    fig_comparison(out, trs)
    # the same replicate of each controller in one Rerun recording (not committed: a few MB)
    shipmc.compare(
        {c: ["scenario=paper", f"controller={c}", f"sim.duration={duration}"] for c in CONTROLLERS},
        out / "compare_controllers.rrd",
    )
    rep, wide = comparison(runs, duration)
    wide.to_csv(out / "comparison.csv")
    (out / "comparison.md").write_text(
        f"**ESO-BFTSM vs ESO-BNTSM vs ESO-backstepping**: {runs} replicates of {duration} s each, "
        "common random numbers, mean [95 % bootstrap CI]\n\n" + wide.to_markdown() + "\n"
    )
    # the numbers docs/paper.md quotes: replicate 0 of the paper controller, and its replicates' medians
    t, d = tr["t"], deg(tr["delta"])
    late = t >= 150
    paper = rep[rep.controller == "eso_bftsm"]
    facts = pd.DataFrame(
        [
            dict(
                rudder_min_deg=d.min(),
                rudder_max_deg=d.max(),
                rudder_min_after_150s_deg=d[late].min(),
                rudder_max_after_150s_deg=d[late].max(),
                s_abs_max_rad=np.abs(tr["s"]).max(),
                s_conv_time_s_median=paper.s_conv_time_s.median(),
                heading_err_rms_deg_mean=paper.heading_err_rms_deg.mean(),
            )
        ]
    )
    facts.to_csv(out / "facts.csv", index=False, float_format="%.4g")
    sens = sensitivity_a1(runs, duration)
    sens.to_csv(out / "sensitivity_a1.csv")
    (out / "sensitivity_a1.md").write_text(
        f"**ESO-BFTSM with a1 = 1/T (default) and a1 = K/T**: {runs} replicates of {duration} s, common "
        "random numbers, mean [95 % bootstrap CI]\n\n" + sens.to_markdown() + "\n"
    )
    print(wide.to_string())
    print(f"written {out}")


if __name__ == "__main__":
    main()
