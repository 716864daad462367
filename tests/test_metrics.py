"""Metrics accumulated online against the same quantities recomputed from the full trace."""

import numpy as np
import pandas as pd
import pytest
from conftest import make_cfg

from shipmc.assembly import montecarlo
from shipmc.simulation.tracing import Trace


def reversals(delta, db, scored=None):
    """Direction changes by more than the deadband db, plain loop (independent of metrics.py);
    counted at the instants ``scored`` (a mask, None: all), the direction followed throughout."""
    scored = np.ones(len(delta), bool) if scored is None else scored
    count, direction, ext = 0, 0, delta[0]
    for d, on in zip(delta[1:], scored[1:]):
        if direction >= 0 and d < ext - db:
            count += on and direction > 0
            direction, ext = -1, d
        elif direction <= 0 and d > ext + db:
            count += on and direction < 0
            direction, ext = 1, d
        elif (direction > 0 and d > ext) or (direction < 0 and d < ext):
            ext = d
    return count


@pytest.mark.slow
@pytest.mark.parametrize("mode", ["continuous", "sampled", "physical"])
def test_online_metrics_equal_the_trace(mode):
    """ "physical": the truth behind sensors and wave filter (the default config).  Scored after a
    run-in of 2 s, the start-up responses (settling, convergence) from t = 0."""
    c = make_cfg(
        *(() if mode == "physical" else ("scenario=paper", f"sim.mode={mode}", "sim.dt=0.1")),
        "sim.duration=400",
        "ship.rate_max_deg_s=3",
        "mc.runs=2",
        "controller=eso_bftsm_robust",
        "sim.init.dy=50",
        "sim.init.dpsi_deg=20",
        "metrics.steady_after=250",
        "metrics.run_in=2",
    )
    tr = Trace([1])
    df = montecarlo.run_batch(c, [0, 1], trace=tr)
    a = {k: v[:, 0] if v.ndim == 2 else v for k, v in tr.arrays().items()}
    m = df.iloc[1]
    t = a["t"]
    on = t >= 2
    dy_all = a["dy"]
    dy, delta, e1, dd = dy_all[on], a["delta"][on], a["e1"][on], a["delta_dot"][on]
    assert 0 < (~on).sum() < on.sum()
    assert m.xte_rms_m == pytest.approx(np.sqrt(np.mean(dy**2)), rel=1e-12)
    assert m.xte_max_m == pytest.approx(np.max(np.abs(dy)), rel=1e-12)
    steady = t >= 250
    assert m.xte_rms_steady_m == pytest.approx(np.sqrt(np.mean(dy_all[steady] ** 2)), rel=1e-12)

    def last_out(out):  # last time outside the band; NaN if still outside at the end
        return np.nan if out[-1] else (t[out][-1] if out.any() else 0.0)

    assert m.settling_time_s == pytest.approx(last_out(np.abs(dy_all) > c.metrics.xte_band), nan_ok=True)
    assert m.heading_err_rms_deg == pytest.approx(np.rad2deg(np.sqrt(np.mean(e1**2))), rel=1e-12)
    assert m.rudder_max_deg == pytest.approx(np.rad2deg(np.max(np.abs(delta))), rel=1e-12)
    steps = np.abs(np.diff(a["delta"]))[on[1:]]  # a step counts at the instant it ends
    assert m.rudder_travel_deg == pytest.approx(np.rad2deg(np.sum(steps)), rel=1e-9)
    assert m.rudder_reversals == reversals(a["delta"], np.deg2rad(c.metrics.reversal_deadband_deg), on)
    rate_max = np.deg2rad(c.ship.rate_max_deg_s)
    assert m.frac_rate_limit == pytest.approx(np.mean(np.abs(dd) >= 0.99 * rate_max))
    assert 0 < m.frac_rate_limit < 1  # the 50 m, 20 deg start does push the 3 deg/s gear
    err = (a["h_hat"] - a["h"])[on]
    assert m.eso_err_rms == pytest.approx(np.sqrt(np.mean(err**2)), rel=1e-9)
    assert m.s_conv_time_s == pytest.approx(last_out(np.abs(a["s"]) > c.metrics.s_band), nan_ok=True)


def test_the_ci_of_a_million_replicates_is_the_normal_interval_and_agrees_with_the_bootstrap():
    """Above BOOTSTRAP_MAX_N the CI is mean +- z s/sqrt(n); on skewed data just above the limit it
    agrees with an independent percentile bootstrap to a few percent of its width."""
    from shipmc.reporting import aggregation

    rng = np.random.default_rng(1)
    v = rng.exponential(2.0, aggregation.BOOTSTRAP_MAX_N + 10_000)
    lo, hi = aggregation.bootstrap_ci(v)
    half = 1.959964 * v.std(ddof=1) / np.sqrt(v.size)
    assert (lo, hi) == pytest.approx((v.mean() - half, v.mean() + half), rel=1e-9)
    means = np.array([v[rng.integers(0, v.size, v.size)].mean() for _ in range(2000)])
    blo, bhi = np.percentile(means, [2.5, 97.5])
    assert abs(lo - blo) < 0.05 * (hi - lo) and abs(hi - bhi) < 0.05 * (hi - lo)


def test_a_table_cell_keeps_the_ci_asymmetric_its_digits_honest_and_counts_the_rest():
    from shipmc.reporting.tables import cell

    assert cell(4.0512, 1.2, 9.7) == "4.1 [1.2, 9.7]"  # skewed: not "4.05 ± 4.2"
    assert cell(0.0054491, 0.0054485, 0.0054497) == "0.0054491 [0.0054485, 0.0054497]"
    assert cell(12.3, 11.0, 13.9, n_div=2, n=14) == "12.3 [11.0, 13.9] (2/16 failed)"
    assert cell(300.0, 250.0, 350.0, n=887, n_undef=39) == "300 [250, 350] (39/926 never reached)"
    assert cell(float("nan"), float("nan"), float("nan"), n_div=16) == "n/a (16/16 failed)"


@pytest.mark.slow  # over 2 s: the fast tier stays under a minute
def test_the_catalogue_names_every_metric_a_job_writes():
    """metrics.CATALOGUE is the one list of metric names: every numeric column of a job's rows is
    in it, in the rows' order, and nothing else is (a plant with sway, 3-DOF or the yaw-only one with
    the drift's sway inertia, adds the drift metrics)."""
    from shipmc.reporting.aggregation import STATUS_COLUMNS
    from shipmc.simulation.metrics import CATALOGUE

    yaw = montecarlo.run(make_cfg("debug=default", "sim.duration=5", "waves.sea.sway_inertia=false", "mc.runs=1"))
    sway = montecarlo.run(make_cfg("debug=default", "sim.duration=5", "ship.model=clarke", "mc.runs=1"))
    cols = [c for c in sway.columns if c not in STATUS_COLUMNS]
    assert cols == list(CATALOGUE)
    assert [c for c in yaw.columns if c not in STATUS_COLUMNS] == [
        c for c in cols if not c.startswith(("drift", "speed"))
    ]


def test_the_steady_window_is_the_runs_second_half_when_the_run_is_short():
    """metrics.steady_after null: 300 s, or half the run if that is earlier; the steady RMS is the
    RMS over t >= that start, recomputed from the trace."""
    from shipmc.simulation.metrics import steady_after

    assert steady_after(None, 600.0) == steady_after(None, 1400.0) == 300.0
    assert steady_after(None, 200.0) == 100.0 and steady_after(250.0, 300.0) == 250.0
    c = make_cfg("sim.duration=200", "mc.runs=1")
    assert c.metrics.steady_after is None
    tr = Trace([0])
    m = montecarlo.run_batch(c, [0], trace=tr).iloc[0]
    a = {k: v[:, 0] if v.ndim == 2 else v for k, v in tr.arrays().items()}
    steady = a["t"] >= 100
    assert 900 <= steady.sum() <= 1001  # the second half of 2000 samples, not one sample
    assert m.xte_rms_steady_m == pytest.approx(np.sqrt(np.mean(a["dy"][steady] ** 2)), rel=1e-12)
    assert m.xte_rms_steady_m < m.xte_max_steady_m


def test_the_run_in_is_a_quarter_of_a_short_run_and_the_presets_that_score_the_start_score_it():
    from shipmc.simulation.metrics import run_in

    assert run_in(None, 750.0) == run_in(None, 3000.0) == 150.0
    assert run_in(None, 200.0) == 50.0 and run_in(0.0, 750.0) == 0.0
    assert make_cfg().metrics.run_in is None and make_cfg().sim.duration == 750.0  # 600 s scored
    for preset in ("start=offset", "scenario=paper"):  # the start-up response is what they measure
        assert make_cfg(preset).metrics.run_in == 0.0


def test_a_metric_a_controller_does_not_have_is_no_column():
    """PID has neither a sliding variable nor an ESO: no s_conv_time_s or eso_err_rms column (a
    dash in the tables), where ESO-BFTSM's are numbers or NaN for "never reached"."""
    pid = montecarlo.run_batch(make_cfg("controller=pid", "sim.duration=20", "mc.runs=1"), [0])
    smc = montecarlo.run_batch(make_cfg("sim.duration=20", "mc.runs=1"), [0])
    assert {"s_conv_time_s", "eso_err_rms"} <= set(smc.columns)
    assert not {"s_conv_time_s", "eso_err_rms"} & set(pid.columns)


def test_the_xte_split_is_an_orthogonal_decomposition_of_each_replicates_mean_square():
    from shipmc.simulation.metrics import xte_split

    g = np.random.default_rng(4)
    t = np.linspace(0, 600, 601)
    common = 5 * np.sin(2 * np.pi * t / 300)  # locked to the track: the same in every replicate
    dy = common[:, None] + g.standard_normal((601, 200)) * 2.0
    live = np.ones_like(dy)
    live[300:, 7] = 0  # replicate 7 finished half-way: its later samples are not its motion
    counted = np.ones(200, bool)
    counted[3] = False  # replicate 3 diverged: in neither part, nor in the ensemble mean
    dy[:, 3] = 1e6
    locked, random = xte_split(dy, live, counted)
    assert np.isnan(locked[3]) and np.isnan(random[3])
    assert locked[0] == pytest.approx(5 / np.sqrt(2), rel=0.02) and np.nanmean(random) == pytest.approx(2.0, rel=0.02)
    # over replicates live throughout, the parts' mean squares add up to the mean square exactly
    full = counted & (live > 0).all(axis=0)
    l2, r2 = xte_split(dy[:, full], live[:, full], np.ones(full.sum(), bool))
    assert np.mean(l2**2) + np.mean(r2**2) == pytest.approx(np.mean(dy[:, full] ** 2), rel=1e-12)


def test_a_jobs_xte_split_is_that_of_its_traced_ensemble_whatever_the_batches():
    """The job's track-locked and random parts (kept by the metrics every second, split over all
    its replicates at the end) equal metrics.xte_split of the same replicates' 1 s traces on the
    scored window; diverged replicates are in neither, and a batch that ended early (all its
    replicates diverged) does not shorten the others."""
    from shipmc.running import api
    from shipmc.simulation.metrics import run_in, xte_split

    def split_of_traces(over, duration):
        cfg = api.compose([*over, f"sim.duration={duration}"])
        df, a = api.ensemble(cfg)
        on = a["t"] >= run_in(cfg.metrics.run_in, duration)
        locked, random = xte_split(a["dy"][on], a["live"][on], (df.status != "diverged").to_numpy())
        np.testing.assert_array_equal(df.xte_locked_m, locked)
        np.testing.assert_array_equal(df.xte_random_m, random)
        return df

    # a 2.5 km leg from random starts, done seconds apart before 600 s: a replicate's frozen state
    # after it is done is no sample of its error
    leg = ["mc.runs=3", "track=straight", "track.waypoints=[[0,0],[2500,0]]", "start=offset", "mc.init_dy_std=50"]
    done = split_of_traces([*leg, "mc.init_dpsi_std_deg=20"], 600)
    assert set(done.status) == {"done"} and np.ptp(done.duration_s) > 5 and done.duration_s.max() < 450
    over = ["mc.runs=8", "waves.Hs=6", "sim.diverge_xte=36"]  # replicates 0-2 all diverge
    df = split_of_traces([*over, "mc.batch=3"], 150)
    assert 0 < (df.status == "diverged").sum() < len(df)
    ok = df.status != "diverged"
    assert df.xte_locked_m[~ok].isna().all() and df.xte_random_m[ok].gt(0).all()
    pd.testing.assert_frame_equal(api.simulate([*over, "mc.batch=8", "sim.duration=150"]), df, check_exact=True)
