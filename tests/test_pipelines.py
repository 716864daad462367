"""Each pipeline in quick mode, as a new user would run it."""

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from shipmc.environment.waves import pm_peak_frequency

pytestmark = pytest.mark.slow  # end-to-end: subprocesses and whole pipelines

ROOT = Path(__file__).resolve().parents[1]


def run(*args, timeout=600):
    p = subprocess.run([sys.executable, "-m", *args], cwd=ROOT, capture_output=True, text=True, timeout=timeout)
    assert p.returncode == 0, p.stderr[-3000:]
    return p


def test_paper_pipeline(tmp_path):
    run("pipelines.paper", "--quick", "--out", str(tmp_path))
    t1 = pd.read_csv(tmp_path / "table1.csv")
    assert list(t1.Hs_m) == [1, 2, 3, 4, 5, 6]
    assert t1.omega_p_rad_s.tolist() == pytest.approx(pm_peak_frequency(t1.Hs_m.to_numpy()), abs=1e-4)
    for n in (
        "04_spectra",
        "05_lateral_position",
        "06_trajectory",
        "07_sliding_surface",
        "08_rudder",
        "09_heading",
        "10_rudder_comparison",
        "11_heading_comparison",
    ):
        assert (tmp_path / f"fig{n}.png").stat().st_size > 10_000
    from shipmc.reporting.recording import read_back

    assert {f"/plots/rudder/{i:02d}_{c}" for i, c in enumerate(("eso_bftsm", "eso_bntsm", "backstepping"))} <= set(
        read_back(tmp_path / "compare_controllers.rrd")
    )
    comp = pd.read_csv(tmp_path / "comparison.csv", index_col=0)
    assert list(comp.columns) == ["ESO-BFTSM", "ESO-BNTSM", "ESO-backstepping"]
    assert "rudder_travel_deg" in comp.index and re.fullmatch(
        r"[\d.]+ \[[\d.]+, [\d.]+\]( \(.*\))?", comp.loc["rudder_max_deg", "ESO-BFTSM"]
    )


def test_robustness_pipeline(tmp_path):
    run("pipelines.robustness", "--quick", "--out", str(tmp_path))
    cells = pd.read_csv(tmp_path / "cells.csv")
    assert set(cells.controller) == {"eso_bftsm", "eso_bftsm_robust", "eso_bntsm", "backstepping", "pid"}
    assert (cells.n == 2).all() and cells.failure_rate.between(0, 1).all()
    for f in ("failure_rate.md", "rudder_travel.csv", "fig_failure_rate.png", "fig_rudder_wear.png", "finding.md"):
        assert (tmp_path / f).exists()


def test_figures_from_a_sweep(tmp_path):
    d = tmp_path / "sweep"
    subprocess.run(
        [
            sys.executable,
            "-m",
            "shipmc",
            "+sweep=paper",
            "controller=eso_bftsm,pid",
            "waves.Hs=1,3",
            "mc.runs=3",
            "sim.duration=20",
            "record=none",
            f"hydra.sweep.dir={d}",
        ],
        cwd=ROOT,
        check=True,
        capture_output=True,
        timeout=300,
    )
    run("pipelines.figures", str(d))
    for f in ("xte_rms_m.png", "xte_rms_m.pdf", "rudder_travel_deg.png", "tradeoff.png", "tradeoff.pdf"):
        assert (d / "figures" / f).stat().st_size > 5_000
    for f in ("xte_rms_m.pdf", "tradeoff.pdf"):
        pdf = (d / "figures" / f).read_bytes()
        # embedded TrueType (Type 42 in matplotlib's terms), no Type 3 fonts, which journals refuse
        assert b"/FontFile2" in pdf and b"/Type3" not in pdf
    # an IEEE column wide (3.5 in at 300 dpi) and sharp at that size
    from PIL import Image

    assert Image.open(d / "figures" / "xte_rms_m.png").size[0] == 3.5 * 300
    assert b"/MediaBox [ 0 0 252 " in (d / "figures" / "xte_rms_m.pdf").read_bytes()  # 3.5 in = 252 pt


def test_sea_study_pipeline(tmp_path):
    run("pipelines.seastudy", "--quick", "--out", str(tmp_path))
    cells = pd.read_csv(tmp_path / "cells.csv")
    assert set(cells.wave_filter) == {"kalman", "none"} and (cells.n == 2).all()
    assert cells.failure_ci_lo.between(0, 1).all() and (cells.failure_ci_lo <= cells.failure_rate).all()
    loads = pd.read_csv(tmp_path / "loads.csv")
    assert (loads.psi_w_std_deg.diff().dropna() > 0).all() and (loads.mean_drift_rad_s2.diff().dropna() > 0).all()
    for f in ("filter_effect.csv", "fig_wear_vs_hs.png", "fig_wear_vs_direction.png", "finding.md", "table_hs.md"):
        assert (tmp_path / f).exists()


def test_sea_checks_calm_water_scan_of_a_tunings_fronts(tmp_path):
    """--fronts: every front point of a tuning (here one PID point and one of ESO-BFTSM, in its own
    files) run in calm water, its held-out sea metrics beside; --every-trial: every trial that never
    diverged, its training sea metrics beside."""
    from pipelines.seacheck import calm_fronts

    trials = pd.DataFrame(
        {"controller": ["pid", "eso_bftsm", "pid"], "trial": [3, 7, 4], "gain.wn": [0.05, np.nan, 0.08]}
        | {"gain.c1": [np.nan, 0.05, np.nan], "xte_rms_m": [9.5, 8.5, 12.0], "rudder_travel_deg": [290.0, 300.0, 250.0]}
        | {"n_diverged": [0, 0, 1]}
    )
    fronts = pd.DataFrame(
        {"controller": ["pid", "eso_bftsm"], "trial": [3, 7], "xte_rms_m": [9.0, 8.0]}
        | {"rudder_travel_deg": [300.0, 310.0], "failure_rate": [0.0, 0.0]}
    )
    trials.to_csv(tmp_path / "trials.csv", index=False)
    fronts.to_csv(tmp_path / "fronts.csv", index=False)
    df = calm_fronts(tmp_path, runs=2, duration=60.0)
    assert list(df.controller) == ["pid", "eso_bftsm"] and list(df.sea_xte_rms_m) == [9.0, 8.0]
    assert (df.calm_rudder_travel_deg > 0).all() and (df.calm_failure_fraction == 0).all()
    every = calm_fronts(tmp_path, runs=2, duration=60.0, every_trial=True)
    assert list(every.trial) == [3, 7] and list(every.sea_xte_rms_m) == [9.5, 8.5]  # trial 4 diverged
    assert set(every.sea_replicates) == {"training"}
    # the same gains in the same calm water: the same calm figures either way
    assert list(every.calm_rudder_travel_deg) == list(df.calm_rudder_travel_deg)


def test_sea_check_pipeline(tmp_path):
    run("pipelines.seacheck", "--quick", "--out", str(tmp_path))
    df = pd.read_csv(tmp_path / "seacheck.csv", index_col=0)
    assert list(df.columns) == ["default", "first pass"]
    num = df.drop(["runs", "duration_s"]).astype(float)
    assert (num.loc[["sea_failure_fraction", "calm_failure_fraction"]] == 0).all().all()
    # the band-pass filter removes more of the encounter band and of 3 rad/s than the low-pass one
    assert num.at["filter_max_we_30pct", "default"] < num.at["filter_max_we_30pct", "first pass"]
    assert num.at["filter_at_3", "default"] < num.at["filter_at_3", "first pass"]
    # with sway inertia the drift velocity is mostly slow
    assert num.at["drift_var_below_0.05", "default"] > num.at["drift_var_below_0.05", "first pass"]
    # the hull data need no encounter floor; the box's WF yaw at 45 deg depends on it
    assert num.at["chi45_wf_yaw_floor_ratio", "default"] == 1.0
    assert num.at["chi45_wf_yaw_floor_ratio", "first pass"] < 0.9
    # no filter setting's low-frequency answer lies below its own answer at 0.01 rad/s (about 1)
    assert (num.loc["filter_structure_best_below_0.3"].dropna() > 0.99).all()
    calm = [k for k in num.index if k.startswith("calm_") and "no_deadbands" in k] + ["calm_gm_only_xte_over_ideal"]
    assert len(calm) == 7 and np.isfinite(num.loc[calm]).all().all()
    assert np.isfinite(num.loc[[k for k in num.index if "_hold_" in k]]).all().all()
    assert np.isfinite(num.loc[["wf_rudder_std_deg_ci95", "calm_no_rudder_deadband_travel_deg"]]).all().all()
    # the flat design passes slow heading without overshoot, and then has a heading bias it cannot learn
    assert num.at["flat_filter_max_below_0.3", "default"] < min(1.05, num.at["filter_max_below_0.3", "default"])
    assert abs(num.at["flat_heading_estimate_bias_deg", "default"]) > abs(
        num.at["default_heading_estimate_bias_deg", "default"]
    )
    # the S175's mean drift is larger than the box's and rises with Hs
    for k in ("mean_yaw_drift_pct_authority", "mean_sway_drift_m_s"):
        assert num.at[f"{k}_hs6", "default"] > num.at[f"{k}_hs3", "default"] > num.at[f"{k}_hs3", "first pass"]


def test_manoeuvres_pipeline(tmp_path):
    run("pipelines.manoeuvres", "--quick", "--out", str(tmp_path))
    man = pd.read_csv(tmp_path / "manoeuvres.csv")
    assert set(man.plant) == {"mmg", "norrbin"} and (man.advance_L > 2).all() and (man.tactical_diameter_L < 5).all()
    fit = pd.read_csv(tmp_path / "nomoto_fit.csv")
    assert fit.K_ratio.between(0.99, 1.01).all()  # the stored design model is the fit to the MMG zig-zag
    for f in ("spiral.csv", "fig_zigzag_kvlcc2.png", "fig_spiral.png", "manoeuvres.md"):
        assert (tmp_path / f).exists()


def test_plant_study_pipeline(tmp_path):
    run("pipelines.plantstudy", "--quick", "--out", str(tmp_path))
    cells = pd.read_csv(tmp_path / "cells.csv")
    assert set(zip(cells.ship, cells.plant)) == {
        ("yulong", "norrbin"),
        ("yulong", "clarke"),
        ("kvlcc2", "norrbin"),
        ("kvlcc2", "mmg"),
    }
    # every plant sideslips: the 3-DOF ones by their own sway, the Norrbin one by the drift's sway
    # inertia (waves.sea.sway_inertia, the default sea)
    assert cells.drift_rms_deg.gt(0).all()
    assert len(pd.read_csv(tmp_path / "plant_effect.csv")) == 2


def test_speed_loss_pipeline(tmp_path):
    run("pipelines.speedloss", "--quick", "--out", str(tmp_path))
    t = pd.read_csv(tmp_path / "speedloss.csv")
    assert set(t.Hs_m) == {1.0, 6.0} and t.loss_data_pct.ge(0).all()
    head = t[t.beta_deg == 180].set_index("Hs_m")
    assert head.loss_data_pct[6.0] > head.loss_data_pct[1.0]  # more sea, more loss
    assert head["loss_data_R0x1.5_pct"].lt(head.loss_data_pct).all()  # a larger calm resistance, less loss
    s = pd.read_csv(tmp_path / "simulated.csv")
    assert s.diverged.eq(0).all() and (tmp_path / "speedloss.md").exists()


def test_compare_pipeline(tmp_path):
    from pipelines import tune

    run("pipelines.compare", "--quick", "--out", str(tmp_path))
    cells = pd.read_csv(tmp_path / "cells.csv")
    assert set(cells.controller) == set(tune.CONTROLLERS) and (cells.n == 6).all()
    assert cells.cell.nunique() == 3 and cells.failure_ci_hi.between(0, 1).all()
    paired = pd.read_csv(tmp_path / "paired.csv")
    # every controller pair in every cell, per metric, with the FDR-adjusted p-value beside the raw one
    n_pairs = len(tune.CONTROLLERS) * (len(tune.CONTROLLERS) - 1) // 2
    assert len(paired[paired.metric == "xte_rms_m"]) == 3 * n_pairs
    ok = paired.wilcoxon_p.notna()
    assert (paired.p_fdr_bh[ok] >= paired.wilcoxon_p[ok] - 1e-12).all()
    text = (tmp_path / "finding.md").read_text()
    assert "Does the paper's ESO-BFTSM beat the others" in text and "against PID" in text
    for f in ("table.md", "fig_fronts.png", "fig_vs_hs.png"):
        assert (tmp_path / f).exists()
    # the report again from its CSVs, nothing re-run: the same tables, finding and figures
    before = {f: (tmp_path / f).read_bytes() for f in ("table.md", "finding.md", "fig_vs_hs.png", "fig_vs_hs.pdf")}
    (tmp_path / "fig_vs_hs.png").unlink()
    run("pipelines.compare", "--quick", "--from-csv", "--out", str(tmp_path))
    assert {f: (tmp_path / f).read_bytes() for f in before} == before


def test_compare_pipeline_runs_the_tuning_it_is_given(tmp_path):
    # tuning=notch has PID's preset only: the comparison runs PID alone, with the notch filter's gains
    run("pipelines.compare", "--quick", "--tuning", "notch", "--out", str(tmp_path))
    cells = pd.read_csv(tmp_path / "cells.csv")
    assert set(cells.controller) == {"pid"}
    text = (tmp_path / "finding.md").read_text()
    assert "--tuning notch" in text and "results/tune/notch/tuning.md" in text and "no tuned preset" in text


def test_compare_without_a_tunings_fronts_refuses_before_simulating(tmp_path):
    missing = tmp_path / "nowhere" / "fronts.csv"
    p = subprocess.run(
        [sys.executable, "-m", "pipelines.compare", "--quick", "--fronts", str(missing), "--out", str(tmp_path / "c")],
        cwd=ROOT, capture_output=True, text=True, timeout=60,
    )  # fmt: skip
    assert (
        p.returncode == 2
        and p.stderr
        == f"error: --fronts {missing}: no such file; allowed: a tuning's fronts.csv (pipelines.tune writes it)\n"
    )
    assert "comparing" not in p.stdout and not (tmp_path / "c").exists()  # nothing ran, nothing written


def test_the_benchmarks_scalar_baseline_is_the_same_closed_loop():
    """pipelines.bench's solve_ivp baseline is written without shipmc's code (plain floats): its
    metrics must be shipmc's to within the step error of shipmc at dt = 0.1 s (0.2 %, the accuracy
    study; the preset's 0.25 s allows 1 %), else it would time a different problem."""
    from pipelines import bench
    from shipmc.assembly import montecarlo

    cfg = bench.cfg_of("paper", "sim.duration=120", "mc.runs=2", "sim.dt=0.1")
    ref = montecarlo.run_batch(cfg, [0, 1])
    for i in (0, 1):
        m, _ = bench.scalar_closed_loop(cfg, i)
        for k, v in m.items():
            assert v == pytest.approx(ref[k].iloc[i], rel=5e-3), (i, k)


def test_the_accuracy_study_picks_the_largest_step_within_tolerance():
    from pipelines.bench import REFERENCE_DT, TOLERANCE, largest_step

    rows = [
        dict(dt=dt, metric=m, worst_rel=err, n_diverged_diff=nd)
        for dt, err, nd in (
            (0.1, 0.001, 0),
            (0.2, 0.5 * TOLERANCE, 0),
            (0.25, 0.9 * TOLERANCE, 1),
            (0.4, 3 * TOLERANCE, 0),
        )
        for m in ("a", "b")
    ] + [dict(dt=REFERENCE_DT / 2, metric="a", worst_rel=0.0, n_diverged_diff=0)]
    assert largest_step(pd.DataFrame(rows)) == 0.2  # 0.25 changes a replicate's fate, 0.4 is off by 3 %


def test_the_fused_probe_is_the_same_closed_loop():
    """pipelines.fused (the compiled probe behind the README's decision on a compiled backend),
    run as plain Python: the same scheme on the same replicates gives shipmc's metrics to
    rounding (a different loop or scheme would differ by the step error, 1e-3)."""
    from pipelines import bench, fused
    from shipmc.assembly import montecarlo

    cfg = bench.cfg_of("paper", "sim.duration=30", "mc.runs=3", "mc.perturb.K_pct=20", "mc.perturb.T_pct=20")
    got, _ = fused.run(cfg, [0, 1, 2], compiled=False)
    ref = montecarlo.run_batch(cfg, [0, 1, 2])
    for k in fused.METRICS:
        np.testing.assert_allclose(got[k], ref[k].to_numpy(), rtol=1e-9)


def test_plot_pipeline_draws_the_measured_run(tmp_path):
    """pipelines.plot reruns replicates from the job's config.yaml: the figure's trace gives the
    job's own cross-track RMS (same seed, any batch), and a replicate out of range is one line."""
    job = tmp_path / "job"
    subprocess.run(
        [sys.executable, "-m", "shipmc", "mc.runs=4", "sim.duration=60", "record=none", f"hydra.run.dir={job}"],
        cwd=ROOT, check=True, capture_output=True, timeout=300,
    )  # fmt: skip
    out = run("pipelines.plot", str(job), "--replicate", "2", "--ensemble", "4").stdout
    traced, kept = re.search(r"cross-track RMS (\S+) m from the trace, (\S+) m in metrics.csv", out).groups()
    assert float(traced) == pytest.approx(pd.read_csv(job / "metrics.csv").xte_rms_m[2], rel=1e-5)
    assert traced == kept
    for f in ("replicate_002.png", "replicate_002.pdf", "ensemble.png", "ensemble.pdf"):
        assert (job / "figures" / f).stat().st_size > 5_000
    p = subprocess.run(
        [sys.executable, "-m", "pipelines.plot", str(job), "--replicate", "4"], cwd=ROOT, capture_output=True, text=True
    )
    assert (
        p.returncode == 2 and p.stderr.strip() == "error: --replicate=4 is out of range: allowed 0 to 3 (mc.runs = 4)"
    )


def _summary(means, n_diverged, metric="xte_rms_m"):
    keys = list(means)
    return pd.DataFrame(
        {
            "controller": keys,
            "metric": metric,
            "n": [8 - k for k in n_diverged],
            "n_diverged": n_diverged,
            "n_undefined": 0,
            "mean": list(means.values()),
            "ci_lo": [m * 0.9 for m in means.values()],
            "ci_hi": [m * 1.1 for m in means.values()],
        }
    )


def test_a_figure_marks_failures_orders_the_controllers_and_goes_log_beyond_a_decade():
    from pipelines import figures
    from pipelines.common import figure
    from shipmc.base import labels

    s = _summary({"pid": 200.0, "eso_bftsm": float("nan"), "backstepping": 2.0}, [0, 8, 1])
    fig, ax = figure()
    figures._plot(ax, s, "controller", None, None)
    assert [t.get_text() for t in ax.get_xticklabels()] == [
        labels.LABELS[k] for k in ("eso_bftsm", "backstepping", "pid")
    ]
    notes = sorted(t.get_text() for t in ax.texts)
    assert notes == ["1/8 failed", "8/8 failed"]  # every replicate failed: "no value" goes without saying
    crosses = [ln for ln in ax.lines if ln.get_marker() == "x"]
    assert len(crosses) == 2 and ax.get_yscale() == "log"  # 2 to 200: two decades
    fig, ax = figure()
    figures._plot(ax, _summary({"pid": 5.0, "eso_bftsm": 7.0}, [0, 0]), "controller", None, None)
    assert ax.get_yscale() == "linear" and not ax.texts


def test_a_figure_marks_never_reached_and_keeps_a_mostly_lost_cell_out_of_the_line():
    """The tables' "k/n never reached" on the points; a cell whose mean stands on fewer than half
    its replicates is a hollow point and a gap in the line, not a point of the trend."""
    from pipelines import figures
    from pipelines.common import figure

    s = pd.DataFrame(
        {
            "waves.Hs": [1.0, 2.0, 3.0, 4.0],
            "metric": "settling_time_s",
            "n": [8, 6, 2, 0],
            "n_diverged": 0,
            "n_undefined": [0, 2, 6, 8],
            "mean": [10.0, 20.0, 500.0, float("nan")],
            "ci_lo": [9.0, 18.0, 450.0, float("nan")],
            "ci_hi": [11.0, 22.0, 550.0, float("nan")],
        }
    )
    fig, ax = figure()
    figures._plot(ax, s, "waves.Hs", None, None)
    assert sorted(t.get_text() for t in ax.texts) == ["2/8 never reached", "6/8 never reached", "8/8 never reached"]
    line, hollow = ax.lines[0], ax.lines[1]
    assert np.isnan(line.get_ydata()[2]) and line.get_ydata()[1] == 20.0  # Hs 3 m: 2 of 8 left, out of the line
    assert list(hollow.get_xdata()) == [3.0, 4.0] and hollow.get_markerfacecolor() == "none"


def test_a_metric_the_same_in_every_cell_gets_a_line_not_a_figure(tmp_path, capsys):
    from pipelines import figures

    s = pd.concat(
        [
            _summary({"pid": 3.0, "eso_bftsm": 4.0}, [0, 0]),
            _summary({"pid": 0.0, "eso_bftsm": 0.0}, [0, 0], "settling_time_s"),
        ]
    )
    for c in ("std", "p5", "p50", "p95", "n_ok"):
        s[c] = 0.0
    s.to_csv(tmp_path / "summary.csv", index=False)
    pd.DataFrame(
        {"controller": ["pid", "eso_bftsm"], "status": "ok", "xte_rms_m": 1.0, "rudder_travel_deg": 1.0}
    ).to_csv(tmp_path / "replicates.csv", index=False)
    written = figures.figures(tmp_path)
    assert "settling_time_s: 0 in every cell, no figure" in capsys.readouterr().out
    assert not any("settling_time_s" in p.name for p in written) and any("xte_rms_m" in p.name for p in written)


def test_the_profile_by_stage_adds_up_and_changes_no_number():
    """pipelines.stages on the default job: every stage of the physical sea is timed, the self
    times and the rest add up to the wall time, the call counts are the loop's (one sample per
    autopilot step, four RK4 stages and one yaw acceleration per step), and the timed run gives
    the metrics of an untimed one."""
    from pipelines import stages
    from shipmc.assembly import montecarlo
    from shipmc.running import api

    cfg = api.compose(["sim.duration=5", "mc.runs=8", "record=none"])
    df, wall, result = stages.profile(cfg, np.arange(8))
    t = df.set_index("stage")
    want = {"sea", "sensors", "wave filter", "navigation", "projection", "guidance", "controller", "observer", "plant"}
    assert want | {"metrics", "monitor", "kinematics", "forcing", "the rest"} == set(t.index)
    assert (t.seconds >= 0).all() and t.seconds.sum() == pytest.approx(wall, rel=1e-9)
    steps = round(cfg.sim.duration / cfg.sim.dt)
    assert t.calls["metrics"] == t.calls["monitor"] == steps + 1
    assert t.calls["plant"] == 4 * steps + steps + 1
    pd.testing.assert_frame_equal(result, montecarlo.run_batch(cfg, np.arange(8)))


def test_the_sea_checks_band_std_recovers_a_sinusoid_beside_a_slow_trend():
    """A 0.9 rad/s sinusoid's std (A / sqrt 2) above 0.5 rad/s, beside a trend five times its
    amplitude whose ends do not meet (a curved track's rudder): the window keeps the trend out."""
    from pipelines.seacheck import band_std

    dt, A = 0.1, 0.01
    t = np.arange(0, 300, dt)
    x = A * np.sin(0.9 * t + 0.3) + 0.05 * np.sin(0.01 * t) + 0.02 * t / 300
    assert band_std(x, dt, 0.5) == pytest.approx(A / np.sqrt(2), rel=1e-3)
    assert band_std(x, dt, 0.5, 0.8) < 0.01 * A  # and nothing where there is nothing


def test_the_sea_checks_heading_error_is_against_the_low_frequency_heading():
    """The trace's psi is the total heading (the ideal compass reads it: psi_meas = psi with a
    nonzero WF yaw psi_w), so the heading estimate's error takes psi_w out: an estimate equal to
    the LF heading scores 0, one 0.1 deg off scores 0.1 deg."""
    from pipelines.seacheck import heading_error
    from shipmc.running import api

    tr = api.trace(["sensors=ideal", "sim.duration=60"], replicates=[0])
    assert np.abs(tr.psi_w).max() > np.deg2rad(0.05)
    assert np.allclose(tr.psi_meas, tr.psi, atol=1e-12)
    lf = tr.psi - tr.psi_w
    assert np.abs(heading_error(tr.assign(psi_hat=lf))).max() < 1e-12
    assert heading_error(tr.assign(psi_hat=lf + np.deg2rad(0.1))) == pytest.approx(np.deg2rad(0.1), abs=1e-12)


def test_a_mistyped_pipeline_flag_is_one_line_that_names_the_nearest_flag():
    p = subprocess.run(
        [sys.executable, "-m", "pipelines.tune", "--popluation", "4"], cwd=ROOT, capture_output=True, text=True
    )
    assert p.returncode == 2 and p.stderr.count("\n") == 1, p.stderr
    assert p.stderr.startswith("error: python -m pipelines.tune: unrecognized arguments: --popluation")
    assert "did you mean --population?" in p.stderr


def test_the_finding_names_the_differences_a_second_search_could_undo():
    from pipelines import finding

    spread = pd.DataFrame(
        {
            "controller": ["pid", "eso_bntsm", "eso_bftsm"],
            "row": "spread",
            "search_seed": 3,
            "xte_rms_m": [0.30, 0.05, 0.10],
            "rudder_travel_deg": [20.0, 5.0, 8.0],
        }
    )
    cell = "Hs 3 m, 135 deg"
    table = pd.DataFrame({"cell": cell, "controller": ["eso_bftsm", "eso_bntsm", "pid"], "xte_rms_m": [4.5, 4.0, 4.35]})
    text = finding.search_note(spread, table, finding.spread_path("physical"), cell)
    # ESO-BFTSM and PID differ by 0.15 m < PID's 0.30 m range; ESO-BNTSM is 0.50 m from ESO-BFTSM, 0.35 from PID
    assert "ESO-BFTSM-PID (0.15 m)" in text and "ESO-BNTSM-PID" not in text and "ESO-BFTSM-ESO-BNTSM" not in text
    assert "3 NSGA-II searches" in text and "PID 0.30 m / 20 deg" in text
    assert "not measured here" in finding.search_note(None, table, finding.spread_path("physical"), cell)


def test_the_findings_verdicts_are_data_and_weigh_the_search_spread():
    """finding.verdicts: ESO-BFTSM against each other controller per metric and cell, with the mean
    difference and whether it exceeds the larger search-to-search range of the two; the words of
    the finding count those rows."""
    from pipelines import finding

    table = pd.DataFrame(
        {
            "cell": ["c1", "c1", "c2", "c2"],
            "controller": ["eso_bftsm", "pid"] * 2,
            "xte_rms_m": [4.0, 4.2, 3.0, 4.0],
            "rudder_travel_deg": [100.0, 100.0, 50.0, 50.0],
            "n_diverged": 0,
            "n": 8,
        }
    )
    paired = pd.DataFrame(
        {
            "cell": ["c1", "c2", "c1", "c2"],
            "A": "eso_bftsm",
            "B": "pid",
            "metric": ["xte_rms_m", "xte_rms_m", "rudder_travel_deg", "rudder_travel_deg"],
            "mean_diff": [-0.2, -1.0, 0.0, 0.0],
            "p_fdr_bh": [0.01, 0.001, 0.9, 0.9],
        }
    )
    spread = pd.DataFrame(
        {"controller": ["eso_bftsm", "pid"], "row": "spread", "xte_rms_m": [0.3, 0.5], "rudder_travel_deg": [9.0, 9.0]}
    )
    v = finding.verdicts(table, paired, ["eso_bftsm", "pid"], spread)
    x = v[v.metric == "xte_rms_m"].set_index("cell")
    assert list(x.verdict) == ["better", "better"] and list(x.search_spread) == [0.5, 0.5]
    assert list(x.beyond_spread) == [False, True]  # 0.2 m inside PID's 0.5 m range, 1.0 m beyond it
    np.testing.assert_allclose(x.mean_diff, [-0.2, -1.0])
    no_fronts = pd.DataFrame(columns=["controller", "n_diverged", "rudder_travel_deg", "xte_rms_m"])
    text = finding.against(v, no_fronts, "pid", ["c1", "c2"])
    assert "better in 2, worse in 0" in text and "1 of the 2 stated within the search spread (0.5 m): c1" in text
    best = finding.best_per_cell(table, paired)
    assert list(best[best.metric == "xte_rms_m"].best) == ["eso_bftsm", "eso_bftsm"]
    assert finding.verdicts(table, paired, ["eso_bftsm", "pid"]).beyond_spread.isna().all()  # not measured


def test_compare_cells_take_the_ships_tracks_and_drop_what_the_plant_ignores():
    """compare.cells: --geometry replaces a track cell's overrides; the model-uncertainty cell only
    where mc.perturb acts (the Norrbin truth); a malformed --geometry is refused in one line."""
    from pipelines import compare

    base = compare.cells()
    scaled = compare.cells(geometry=compare.geometry_of(["route=track=route_kvlcc2"]), perturbable=False)
    assert scaled["Hs 3 m, 135 deg, route"][2] == ["waves.Hs=3", "track=route_kvlcc2"]
    assert scaled["Hs 3 m, 135 deg, straight leg"] == base["Hs 3 m, 135 deg, straight leg"]
    assert set(base) - set(scaled) == {"Hs 3 m, 135 deg, model +-20 %"} and len(scaled) == len(base) - 1
    with pytest.raises(SystemExit):
        compare.geometry_of(["route"])


def test_the_rankings_side_by_side_count_kept_and_reversed_verdicts():
    """finding.beside: two comparisons' pair verdicts over their common cells; a difference stated
    in both keeps or reverses its direction; the best per cell and Kendall's tau of the rankings."""
    from pipelines import finding

    def comparison(xte, p_ab):
        table = pd.DataFrame(
            {
                "cell": ["c"] * 3 + ["only here"] * 3,
                "controller": ["a", "b", "d"] * 2,
                "xte_rms_m": [*xte, 1.0, 2.0, 3.0],
                "rudder_travel_deg": [1.0, 2.0, 3.0] * 2,
                "n_diverged": 0,
                "n": 8,
            }
        )
        diffs = {("a", "b"): xte[0] - xte[1], ("a", "d"): xte[0] - xte[2], ("b", "d"): xte[1] - xte[2]}
        rows = [
            dict(
                cell=cell,
                metric=m,
                A=a,
                B=b,
                mean_diff=d if m == "xte_rms_m" else -1.0,
                p_fdr_bh=p_ab if (a, b) == ("a", "b") else 0.001,
            )
            for cell in ("c", "only here")
            for m in ("xte_rms_m", "rudder_travel_deg")
            for (a, b), d in diffs.items()
        ]
        return table, pd.DataFrame(rows)

    here = comparison([1.0, 2.0, 3.0], 0.01)  # a < b < d, every pair stated
    there = comparison([2.0, 1.0, 3.0], 0.01)  # b < a < d: a-b reversed
    other = pd.concat([there[0][there[0].cell == "c"], pd.DataFrame([dict(cell="c", controller="e", xte_rms_m=0.5,
                       rudder_travel_deg=9.0, n_diverged=0, n=8)])])  # fmt: skip
    lines, v = finding.beside(*here, other, there[1][there[1].cell == "c"], ["a", "b", "d"], "there")
    assert set(v.cell) == {"c"} and len(v) == 2 * 3  # common cells only, the three pairs, two metrics
    xte = v[v.metric == "xte_rms_m"].set_index(["A", "B"])
    assert xte.loc[("a", "b")].verdict_here == "better" and xte.loc[("a", "b")].verdict_there == "worse"
    text = "\n".join(lines)
    assert "In short: it survives in part." in text and "5 keep their direction and 1 reverse" in text
    assert "the same controller least in 0 of 1 cells; Kendall's tau of the two rankings median 0.33" in text
    assert "here a < b < d; there b < a < d" in text  # e, tuned there only, is not ranked
    unstated = there[1].assign(p_fdr_bh=0.5)[there[1].cell == "c"]  # no difference stated there
    text = "\n".join(finding.beside(*here, other, unstated, ["a", "b", "d"], "t")[0])
    assert "in both, 0 keep their direction and 0 reverse; 6 are stated here only, 0 there only" in text
    same = "\n".join(finding.beside(*here, *here, ["a", "b", "d"], "itself")[0])
    assert "In short: it survives." in same and "the best tracker is the same in 2 of 2 cells" in same
    worse = there[1].assign(mean_diff=-there[1].mean_diff)  # every difference stated reversed there
    flipped = "\n".join(finding.beside(*here, there[0], worse, ["a", "b", "d"], "t")[0])
    assert "In short: it does not survive." in flipped


def test_compare_on_kvlccs_problem_beside_yulongs(tmp_path):
    """The comparison on another ship's problem (experiment=kvlcc2_simman, its own tuned presets)
    with its rankings beside the committed YULONG comparison's: every controller pair's verdict
    in both, the plain answer, and the overrides in the finding's command line."""
    from pipelines import tune

    run(
        "pipelines.compare", "--quick", "--tuning", "kvlcc2_simman", "--out", str(tmp_path),
        "--beside", "results/compare", "experiment=kvlcc2_simman",
    )  # fmt: skip
    cells = pd.read_csv(tmp_path / "cells.csv")
    assert set(cells.controller) == set(tune.CONTROLLERS) and cells.cell.nunique() == 3
    beside = pd.read_csv(tmp_path / "beside.csv")
    n_pairs = len(tune.CONTROLLERS) * (len(tune.CONTROLLERS) - 1) // 2
    assert len(beside) == 3 * 2 * n_pairs and set(beside.cell) == set(cells.cell)
    text = (tmp_path / "finding.md").read_text()
    assert text.splitlines()[0].endswith("experiment=kvlcc2_simman`)")
    assert "## Beside results/compare: does the ranking survive?" in text and "In short: it " in text


def test_weather_pipeline_pairs_the_calm_setting_against_the_single_one(tmp_path):
    run("pipelines.weather", "--quick", "--runs", "6", "--controllers", "pid", "--out", str(tmp_path))
    cells = pd.read_csv(tmp_path / "cells.csv")
    assert len(cells) == 2 * 3 and set(cells.setting) == {"single", "envelope", "calm"} and (cells.n == 6).all()
    paired = pd.read_csv(tmp_path / "paired.csv").set_index(["cell", "A", "metric"])
    assert (paired.B == "single").all() and set(paired.index.get_level_values("A")) == {"envelope", "calm"}
    for cell, g in cells.groupby("cell"):
        if g.n_diverged.sum():
            continue
        m = g.set_index("setting")
        for setting in ("envelope", "calm"):
            for metric in ("xte_rms_m", "rudder_travel_deg"):
                # on the same replicates the mean paired difference is the difference of the means
                want = m.loc[setting, metric] - m.loc["single", metric]
                assert paired.loc[(cell, setting, metric), "mean_diff"] == pytest.approx(want, rel=1e-9, abs=1e-9)
    assert "- single: xte" in (tmp_path / "table.md").read_text()
