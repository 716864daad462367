"""The sea's second-pass figures (issue #26): python -m pipelines.seacheck [--quick] [--runs N] [--fronts DIR]

For the default job, for ``experiment=sea1`` (the first pass's sea, for comparison; the same
tuned gains) and for the default job with the gains of ``tuning=w0_below_waves`` (every ESO's
bandwidth tuned below the waves; not in --quick), on the same replicates: the wear the rudder
does (travel, reversals, time at the rate limit, each with the failure fraction beside it), the
wave-frequency part of the rudder angle, how slow the sway drift velocity is (the share of its
variance below 0.05 rad/s, over four runs as long), calm water with the marine sensors against
ideal ones and what sets its wear (``calm_figures``), the rudder deadband as hold instead of
the default backlash (``hold_figures``), the wave filter's |psi_hat / psi| on the
job's initial course (``shipmc.running.api.wave_filter_response``) and the least low-frequency overshoot
its structure reaches (``filter_structure_best``), PID with the notch against PID with the Kalman
filter (each with the gains tuned with it), waves at 45 deg (stern-quartering on the mean course)
with the box's encounter floor at 0.02 and 0.15 rad/s, and the mean drift at Hs 3 and 6 m
(``shipmc.running.api.expected_loads``).  Writes results/seacheck/seacheck.csv and prints it.

``--fronts DIR`` instead runs every held-out Pareto point of the tuning in DIR (results/tune) in
calm water (``calm_fronts``, calm_fronts.csv); with ``--every-trial`` every trial of its search
that never diverged (calm_trials.csv).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from pipelines.args import ArgumentParser
from shipmc.base.batchmath import wrap
from shipmc.running import api

OUT = Path("results/seacheck")  #: the default output folder (--out)
#: PID with each wave filter, each with the gains tuned with it (tuning=notch: conf/tuning/notch.yaml)
FILTERS = {"notch": ["tuning=notch"], "kalman": ["wave_filter=kalman"]}
#: the cases, columns of the table: the default job; the first pass's sea; the default job with the
#: gains tuned with every ESO's bandwidth below the waves (conf/tuning/w0_below_waves.yaml)
CASES = {"default": [], "first pass": ["experiment=sea1"], "ESO below the waves": ["tuning=w0_below_waves"]}
FLOORS = (0.02, 0.15)  #: rad/s, the box's encounter floors compared at 45 deg


def band_std(x, dt, lo, hi=np.inf):
    """Standard deviation of the part of x between lo and hi [rad/s]: the periodogram of the record
    under a Hann window, its power corrected for the window's.  Without the window the record's
    ends, which do not meet, leaked the rudder's low-frequency part (several degrees on a curved
    track) into every band: 0.19-0.52 deg above 0.5 rad/s where the window gives 0.15-0.17."""
    x = x - x.mean()
    win = np.hanning(x.size)
    X = np.fft.rfft(x * win)
    w = 2 * np.pi * np.fft.rfftfreq(x.size, dt)
    keep = (w >= lo) & (w < hi)
    return float(np.sqrt(2 * np.sum(np.abs(X[keep]) ** 2) / (x.size**2 * np.mean(win**2))))


#: rad/s: the lower edge of the waves' encounter band on the default job's course (its components
#: start at 0.40 rad/s, its peak at 0.88); below it the rudder answers the drift's difference frequencies
WAVE_BAND = 0.5


def heading_error(tr: pd.DataFrame) -> np.ndarray:
    """The autopilot's heading psi_hat minus the low-frequency heading [rad], per trace row: the
    trace's psi is the total heading, the LF heading plus the WF yaw psi_w (``shipmc.simulation.
    tracing``; psi_w NaN where there is no sea: 0), so a wave filter that removes the WF yaw
    exactly and adds nothing scores 0, where psi_hat - psi would score the WF yaw itself."""
    return wrap(tr.psi_hat.to_numpy() - (tr.psi.to_numpy() - np.nan_to_num(tr.psi_w.to_numpy())))


def trace_figures(over, replicates, steady_after):
    """Over the replicates' steady part: the WF rudder std [deg] above 0.3 rad/s (``wf``), the
    half-width of its 95 % confidence interval over the replicates (``wf_ci95``), its part above
    ``WAVE_BAND`` (``wave``), the share of the sway drift velocity's variance below 0.05 rad/s
    (``slow``) and the heading estimate's error against the low-frequency heading
    (:func:`heading_error`) [deg]: its mean (``heading_bias``) and RMS (``heading_rms``)."""
    tr = api.trace(over, replicates=replicates)
    tr = tr[tr.t > steady_after]
    wf, wave, lo, tot = [], [], 0.0, 0.0
    for _, g in tr.groupby("replicate"):
        dt = float(g.t.iloc[1] - g.t.iloc[0])
        wf.append(np.rad2deg(band_std(g.delta.to_numpy(), dt, 0.3)))
        wave.append(np.rad2deg(band_std(g.delta.to_numpy(), dt, WAVE_BAND)))
        v = g.v.to_numpy()
        lo += band_std(v, dt, 1e-9, 0.05) ** 2
        tot += band_std(v, dt, 1e-9) ** 2
    err = heading_error(tr)
    return {
        "wf": float(np.mean(wf)),
        "wf_ci95": 1.96 * float(np.std(wf, ddof=1)) / np.sqrt(len(wf)) if len(wf) > 1 else np.nan,
        "wave": float(np.mean(wave)),
        "slow": lo / tot if tot > 0 else np.nan,
        "heading_bias": float(np.rad2deg(err.mean())),
        "heading_rms": float(np.rad2deg(np.sqrt(np.mean(err**2)))),
    }


def filter_figures(over):
    """|psi_hat/psi| of the job's wave filter on its initial course: at 0.1 rad/s, the largest
    below 0.3 rad/s, the largest across omega_e +- 30 %, at 3 rad/s."""
    cfg = api.compose(over)  # one composition for the three responses
    at = api.wave_filter_response(cfg, [0.1, 3.0])
    return {
        "filter_at_0.1": at[0],
        "filter_max_below_0.3": api.wave_filter_response(cfg, np.linspace(0.01, 0.3, 59)).max(),
        "filter_max_we_30pct": api.wave_filter_response(cfg, np.linspace(0.7, 1.3, 25), relative=True).max(),
        "filter_at_3": at[1],
    }


#: the Kalman filter's settings searched for its least low-frequency overshoot: WF damping lam,
#: rate noise s_r, bias noise s_b (wave_filter.damping, .rate_noise, .bias_noise)
STRUCTURE = [
    (lam, s_r, s_b) for lam in (0.1, 0.3, 0.7) for s_r in (1e-5, 1e-4, 1e-3, 3e-3) for s_b in (2e-5, 2e-4, 2e-3)
]


def filter_structure_best(over, grid=STRUCTURE):
    """The least largest |psi_hat/psi| below 0.3 rad/s over the filter settings ``grid`` that keep
    the band omega_e +- 30 % at most 0.1 and 3 rad/s at most 0.3 (NaN if none does)."""
    best = np.nan
    for lam, s_r, s_b in grid:
        o = [*over, f"wave_filter.damping={lam}", f"wave_filter.rate_noise={s_r}", f"wave_filter.bias_noise={s_b}"]
        cfg = api.compose(o)  # one composition for both responses
        low = api.wave_filter_response(cfg, [*np.linspace(0.01, 0.3, 59), 3.0])
        band = api.wave_filter_response(cfg, np.linspace(0.7, 1.3, 25), relative=True)
        if band.max() <= 0.1 and low[-1] <= 0.3:
            best = np.fmin(best, low[:-1].max())
    return best


#: a Kalman design whose low-frequency part does not overshoot (|psi_hat/psi| <= 1.05 below
#: 0.3 rad/s): a heading random walk beside the Nomoto model, trusting the model's rate and bias
#: more (wave_filter.heading_noise, .rate_noise, .bias_noise); ``flat_filter_figures``
FLAT = ["wave_filter.heading_noise=3e-4", "wave_filter.rate_noise=1e-6", "wave_filter.bias_noise=2e-6"]


def flat_filter_figures(base, replicates, steady_after):
    """The ``FLAT`` design: its |psi_hat/psi| (as ``filter_figures``) and, in the loop with the same
    gains, the sea's cross-track RMS and rudder travel and the heading estimate's mean error [deg]
    over the replicates' steady part (the bias it has no time to learn: the mean drift moment)."""
    out = {f"flat_{k}": v for k, v in filter_figures([*base, *FLAT]).items()}
    w = wear(api.simulate([*base, *FLAT], workers=2))
    out["flat_sea_xte_rms_m"], out["flat_sea_rudder_travel_deg"] = w["xte_rms_m"], w["rudder_travel_deg"]
    out["flat_heading_estimate_bias_deg"] = trace_figures([*base, *FLAT], replicates, steady_after)["heading_bias"]
    return out


def calm_figures(base, ideal):
    """What sets calm water's wear and error: ideal sensors without the autopilot's deadbands, and
    with them; compass and rate-gyro noise alone (no GNSS error, no deadbands); the marine sensors
    without the rudder deadband; the GNSS's slow errors alone (position and velocity; their
    cross-track RMS over that with ideal sensors, ``ideal``)."""
    calm = [*base, "waves.Hs=0"]
    no_db = ["autopilot.yaw_deadband_deg=0", "autopilot.rudder_deadband_deg=0"]
    no_gnss = [f"sensors.{k}=0" for k in ("position_gm_std", "position_std", "velocity_std", "velocity_gm_std")]
    only_gm = [f"sensors.{k}=0" for k in ("heading_std_deg", "heading_gm_std_deg", "rate_std_deg_s", "position_std")]
    only_gm.append("sensors.velocity_std=0")
    cases = {
        "ideal_no_deadbands": ["sensors=ideal", *no_db],
        "compass_gyro_no_deadbands": [*no_gnss, *no_db],
        "no_rudder_deadband": ["autopilot.rudder_deadband_deg=0"],
    }
    out = {}
    for name, o in cases.items():
        w = wear(api.simulate([*calm, *o], workers=2))
        out[f"calm_{name}_travel_deg"], out[f"calm_{name}_reversals"] = w["rudder_travel_deg"], w["rudder_reversals"]
        out[f"calm_{name}_xte_m"] = w["xte_rms_m"]
    out["calm_gm_only_xte_over_ideal"] = wear(api.simulate([*calm, *only_gm], workers=2))["xte_rms_m"] / ideal
    return out


def hold_figures(base):
    """The rudder deadband as hold (the order held, then jumped to the command: the deadband's first
    default, against the default backlash): xte, travel and reversals in the sea and in calm water
    with the marine sensors."""
    out = {}
    for name, o in (("sea", []), ("calm", ["waves.Hs=0"])):
        w = wear(api.simulate([*base, *o, "autopilot.rudder_deadband_kind=hold"], workers=2))
        for k in ("xte_rms_m", "rudder_travel_deg", "rudder_reversals"):
            out[f"{name}_hold_{k}"] = w[k]
    return out


def calm_fronts(tune: Path, runs: int, duration: float, every_trial: bool = False) -> pd.DataFrame:
    """Calm-water wear of every held-out Pareto point of the tuning in ``tune`` (its fronts.csv and
    trials.csv), the front's held-out sea metrics beside; with ``every_trial`` of every trial the
    search ran that never diverged, its training sea metrics beside: whether some tuning of some
    controller meets the calm-water travel target, and at what tracking in the sea."""
    from pipelines.tune import gains_of, problem

    trials = pd.read_csv(tune / "trials.csv")
    if every_trial:
        points = trials[trials.n_diverged == 0].assign(failure_rate=0.0)
    else:
        points = pd.read_csv(tune / "fronts.csv")
    out = []
    for name, front in points.groupby("controller", sort=False):
        params = trials[trials.controller == name].set_index("trial").loc[front.trial]
        _, _, _, fixed = problem(name)
        over = [f"controller={name}", "tuning=none", *fixed, "waves.Hs=0"]
        over += [f"mc.runs={runs}", f"sim.duration={duration}", f"metrics.steady_after={duration / 2}"]
        rep = api.candidates([gains_of(r) for _, r in params.iterrows()], over)
        calm = rep.groupby("candidate").agg(
            calm_failure_fraction=("status", lambda s: float((s == "diverged").mean())),
            calm_rudder_travel_deg=("rudder_travel_deg", "mean"),
            calm_rudder_reversals=("rudder_reversals", "mean"),
            calm_xte_rms_m=("xte_rms_m", "mean"),
        )
        keep = front[["controller", "trial", "xte_rms_m", "rudder_travel_deg", "failure_rate"]].reset_index(drop=True)
        keep.columns = ["controller", "trial", "sea_xte_rms_m", "sea_rudder_travel_deg", "sea_failure_rate"]
        keep.insert(2, "sea_replicates", "training" if every_trial else "held-out")
        out.append(pd.concat([keep, calm.reset_index(drop=True)], axis=1))
    return pd.concat(out, ignore_index=True)


def wear(df):
    ok = df[df.status != "diverged"]
    return {
        "failure_fraction": float((df.status == "diverged").mean()),
        "xte_rms_m": ok.xte_rms_m.mean(),
        "rudder_travel_deg": ok.rudder_travel_deg.mean(),
        "rudder_reversals": ok.rudder_reversals.mean(),
        "frac_rate_limit_pct": 100 * ok.frac_rate_limit.mean(),
    }


def main(argv=None):
    ap = ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="4 runs of 120 s, 2 filter settings, 2 cases: a smoke run")
    ap.add_argument("--runs", type=int, default=16)
    ap.add_argument("--out", type=Path, default=OUT)
    ap.add_argument(
        "--fronts",
        type=Path,
        metavar="TUNE_DIR",
        help="instead: calm-water wear of every Pareto point of that tuning (results/tune) -> calm_fronts.csv",
    )
    ap.add_argument(
        "--every-trial", action="store_true", help="with --fronts: every trial, not only the fronts -> calm_trials.csv"
    )
    a = ap.parse_args(argv)
    runs, duration = (4, 120.0) if a.quick else (a.runs, 750.0)  # 600 s scored after the run-in
    if a.fronts:
        df = calm_fronts(a.fronts, runs, duration, a.every_trial)
        a.out.mkdir(parents=True, exist_ok=True)
        path = a.out / ("calm_trials.csv" if a.every_trial else "calm_fronts.csv")
        df.to_csv(path, index=False)
        with pd.option_context("display.float_format", "{:.4g}".format, "display.width", 160, "display.max_rows", 40):
            print(df)
        print(f"wrote {path}")
        return
    base = [f"mc.runs={runs}", f"sim.duration={duration}", f"metrics.steady_after={duration / 2}"]
    rows = []
    for name, over in list(CASES.items())[: 2 if a.quick else None]:
        row = {"case": name, "runs": runs, "duration_s": duration}
        sea = api.simulate([*base, *over], workers=2)
        row.update({f"sea_{k}": v for k, v in wear(sea).items()})
        tf = trace_figures([*base, *over], list(range(runs)), duration / 2)
        # the drift's spectrum needs a long record: 0.05 rad/s is a period of 126 s
        slow = trace_figures([*over, f"sim.duration={4 * duration}"], [0, 1, 2, 3], duration / 2)["slow"]
        row["wf_rudder_std_deg"], row["wf_rudder_std_deg_ci95"] = tf["wf"], tf["wf_ci95"]
        row["wf_rudder_std_wave_band_deg"], row["drift_var_below_0.05"] = tf["wave"], slow
        calm = wear(api.simulate([*base, *over, "waves.Hs=0"], workers=2))
        ideal = wear(api.simulate([*base, *over, "waves.Hs=0", "sensors=ideal"], workers=2))
        row.update({f"calm_{k}": v for k, v in calm.items()})
        row["calm_xte_over_ideal"] = calm["xte_rms_m"] / ideal["xte_rms_m"]
        # the ship follows the GNSS's slow error as any ship on GNSS does: the excess over ideal
        # sensors in quadrature, against the slow position error's sigma (target <= 1.1 sigma_GM)
        excess = np.sqrt(max(calm["xte_rms_m"] ** 2 - ideal["xte_rms_m"] ** 2, 0.0))
        row["calm_xte_excess_over_ideal_m"] = excess
        gm = api.compose([*base, *over]).sensors.position_gm_std
        row["calm_xte_excess_over_sigma_gm"] = excess / gm if gm > 0 else np.nan
        row["calm_ideal_travel_deg"] = ideal["rudder_travel_deg"]
        row["calm_ideal_reversals"] = ideal["rudder_reversals"]
        row.update(calm_figures([*base, *over], ideal["xte_rms_m"]))
        row.update(hold_figures([*base, *over]))
        row.update(filter_figures([*base, *over]))
        row["default_heading_estimate_bias_deg"] = tf["heading_bias"]
        row["default_heading_estimate_rms_deg"] = tf["heading_rms"]
        row.update(flat_filter_figures([*base, *over], list(range(runs)), duration / 2))
        grid = STRUCTURE[:2] if a.quick else STRUCTURE
        row["filter_structure_best_below_0.3"] = filter_structure_best([*base, *over], grid)
        pid = {f: wear(api.simulate([*base, *over, "controller=pid", *o], workers=2)) for f, o in FILTERS.items()}
        row["pid_notch_over_kalman_xte"] = pid["notch"]["xte_rms_m"] / pid["kalman"]["xte_rms_m"]
        at45 = [[*base, *over, "waves.chi_deg=45", f"waves.sea.omega_e_min={f}"] for f in FLOORS]
        xte45 = [wear(api.simulate(o, workers=2))["xte_rms_m"] for o in at45]
        wf45 = [np.rad2deg(api.expected_loads(o)["psi_w_std"]) for o in at45]
        row.update({"chi45_wf_yaw_deg": wf45[0], "chi45_wf_yaw_floor_ratio": wf45[1] / wf45[0]})
        row.update({"chi45_xte_m": xte45[0], "chi45_xte_floor_ratio": xte45[1] / xte45[0]})
        for Hs in (3, 6):
            e = api.expected_loads([*over, f"waves.Hs={Hs}"])
            row[f"mean_yaw_drift_pct_authority_hs{Hs}"] = 100 * e["w_over_authority"]
            row[f"mean_sway_drift_m_s_hs{Hs}"] = e["v"]
        rows.append(row)
        print(f"  {name} done", flush=True)
    df = pd.DataFrame(rows).set_index("case").T
    a.out.mkdir(parents=True, exist_ok=True)
    df.to_csv(a.out / "seacheck.csv")
    with pd.option_context("display.float_format", "{:.4g}".format, "display.width", 120):
        print(df)
    print(f"wrote {a.out / 'seacheck.csv'}")


if __name__ == "__main__":
    main()
