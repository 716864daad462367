"""Bad input, diverging replicates, and a sweep killed midway then resumed."""

import contextlib
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from conftest import make_cfg

import shipmc
from shipmc.assembly import build, montecarlo
from shipmc.assembly.validation import refuse_renamed
from shipmc.base.errors import ConfigError
from shipmc.reporting.outputs import JobOutputs
from shipmc.running import app
from shipmc.running.cli import precheck
from shipmc.storage import manifest

ROOT = Path(__file__).resolve().parents[1]


def cli(*args, timeout=120):
    return subprocess.run(
        [sys.executable, "-m", "shipmc", *args], cwd=ROOT, capture_output=True, text=True, timeout=timeout
    )


@pytest.mark.parametrize(
    "override, field",
    [
        ("waves.Hs=-1", "waves.Hs"),
        ("waves.Hs=nan", "waves.Hs"),
        ("ship.speed=-3", "ship.speed"),
        ("sim.duration=0", "sim.duration"),
        ("sim.dt=-0.1", "sim.dt"),
        ("mc.runs=0", "mc.runs"),
        ("sim.mode=sampled sim.Ts=0.05", "sim.Ts"),
        ("scenario=paper sim.scheme=rk4 sim.dt=0.05", "sim.dt"),
        ("track=route track.turn_radius=5000", "track.turn_radius"),
        ("track=route track.waypoints=[[0,0]]", "track.waypoints"),
        ("track=route track.waypoints=[[0,0],[0,0],[5,5]]", "track.waypoints"),
        ("track=route_csv track.path=/nonexistent.csv", "track.path"),
        ("waves.yaw_model=foo", "waves.yaw_model"),
    ],
)
def test_bad_input_names_the_field(override, field):
    """The check the CLI and the API share (in process; the CLI's one-line form is tested below)."""
    with pytest.raises(ConfigError) as e:
        shipmc.compose(override.split())
    msg = str(e.value)
    assert field in msg and "\n" not in msg


@pytest.mark.slow
@pytest.mark.parametrize(
    "override, field",
    [
        ("sim.mode=sampled sim.Ts=0.05", "sim.Ts"),
        ("track=route_csv track.path=/nonexistent.csv", "track.path"),
        ("sim.duration_s=5", "sim.duration_s was renamed sim.duration"),
    ],
)
def test_bad_input_is_one_line_on_the_cli(tmp_path, override, field):
    p = cli(*override.split(), f"hydra.run.dir={tmp_path}/run")
    assert p.returncode == 2
    last = p.stderr.strip().splitlines()
    assert len(last) == 1 and last[0].startswith("error: ") and field in last[0], p.stderr
    assert "Traceback" not in p.stderr
    assert not (tmp_path / "run" / "metrics.csv").exists()


COMPOSITION_ERRORS = [
    ("controller=foo", "available options in 'controller': backstepping, backstepping_noeso, eso_bftsm"),
    ("waves.wave_height=3", "waves.wave_height: no such key in waves (its keys: Hs, chi_deg,"),
    ("+waves.wave_height=3", "waves.wave_height: no such key in waves (its keys: Hs, chi_deg,"),
    ("mc.runs=many", "mc.runs=many: expected an integer"),
    ("+sweep=nosuch", "available options in 'sweep':"),
    ("sim.mode=fast", "sim.mode='fast' is out of range: allowed continuous, sampled"),
]


def _slow(*cases):
    return [pytest.param(*c, marks=pytest.mark.slow) for c in cases]


@pytest.mark.parametrize(
    "override, says",
    [
        ("mc.runs=2.5", "mc.runs=2.5: expected an integer"),
        ("waves.chi=45", "waves.chi: no such key; did you mean waves.chi_deg?"),
        ("+waves.chi=45", "waves.chi: no such key; did you mean waves.chi_deg?"),
        ("scenario=physical", "scenario=physical: no such option; the physical sea is the default"),
        ("wave_filter.kind=kalmann", "wave_filter.kind='kalmann' is out of range: allowed none, kalman, notch"),
        ("sim.scheme=euler", "sim.scheme='euler' is out of range: allowed etdrk4, rk4"),
        ("record.sink=file", "record.sink='file' is out of range: allowed save, spawn, connect, none"),
        ("waves.spectrum=jonswap", "waves/spectrum is a config group, chosen with a slash: waves/spectrum=jonswap"),
        ("waves.hydro=box", "waves.hydro moved to waves.sea.hydro"),
    ]
    + _slow(
        *COMPOSITION_ERRORS,
        ("mc.runs=true", "mc.runs=true: expected an integer"),
        ("waves.Hs=abc", "waves.Hs=abc: expected a number"),
        ("record.replicates=3", "record.replicates=3: expected a list"),
        ("mc.rnus=3", "mc.rnus: no such key; did you mean mc.runs?"),
        ("controller.w=3", "controller.w: no such key; did you mean controller.w0?"),
        ("wave.Hs=3", "wave.Hs: no such key; did you mean waves.Hs"),
    ),
)
def test_composition_errors_teach(tmp_path, override, says):
    """What the CLI prints after ``error:`` (one line): the type expected, the nearest keys, the
    options; checked in process as shipmc.running.cli.cli does (the next test runs some of them through the
    command line)."""
    with pytest.raises(ConfigError) as e:
        refuse_renamed([override])
        precheck([override, f"hydra.run.dir={tmp_path}/run"])
    assert says in str(e.value) and "\n" not in str(e.value), str(e.value)


@pytest.mark.slow
@pytest.mark.parametrize("override, says", COMPOSITION_ERRORS)
def test_composition_errors_are_one_line_exit_2_and_write_nothing(tmp_path, override, says):
    """Hydra's composition errors as the project's own: one line, exit 2, no run folder; a misspelt
    key added with Hydra's suggested + is refused too, not silently ignored."""
    p = cli(override, f"hydra.run.dir={tmp_path}/run", f"hydra.sweep.dir={tmp_path}/sweep")
    assert p.returncode == 2 and "Traceback" not in p.stderr
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and says in lines[0], lines
    assert not (tmp_path / "run").exists() and not (tmp_path / "sweep").exists()


@pytest.mark.slow
def test_every_value_of_a_command_line_sweep_is_checked_before_any_job_runs(tmp_path):
    p = cli("-m", "waves.Hs=1,-2", "mc.runs=1", "sim.duration=1", f"hydra.sweep.dir={tmp_path}/sweep")
    assert p.returncode == 2 and p.stderr.strip().startswith("error: waves.Hs=-2.0 is out of range")
    assert not (tmp_path / "sweep").exists()


@pytest.mark.slow
def test_a_bad_data_file_of_one_swept_value_is_found_before_any_job_runs(tmp_path):
    good, bad = tmp_path / "good.csv", tmp_path / "bad.csv"
    good.write_text("x_m,y_m\n0,0\n3000,0\n")
    bad.write_text("x_m,y_m\n0,0\nfoo,0\n")
    p = cli("-m", "track=route_csv", f"track.path={good},{bad}", "mc.runs=1", f"hydra.sweep.dir={tmp_path}/sweep")
    assert p.returncode == 2 and p.stderr.strip() == f"error: track.path='{bad}': row 2 is not a pair of finite numbers"
    assert not (tmp_path / "sweep").exists()


def test_a_folder_name_too_long_for_the_file_system_is_refused_before_anything_runs(tmp_path):
    from shipmc.running.cli import check_writable

    with pytest.raises(ConfigError, match="a folder name of 300 bytes; allowed: at most 255 bytes per name"):
        check_writable(tmp_path / ("a" * 300) / "run")


@pytest.mark.slow
@pytest.mark.parametrize("override", ["+ship.mmg.k0=0.3", "ship.mmg={k0:0.3}"])
def test_keys_of_a_block_the_config_has_as_null_are_one_line(tmp_path, override):
    """OmegaConf fails on these with an assertion or an attribute error and no message of its own."""
    p = cli("ship=yulong", override, "mc.runs=2", f"hydra.run.dir={tmp_path / 'run'}")
    assert p.returncode == 2 and p.stderr.strip() == (
        f"error: {override}: ship.mmg is null in this config, so its keys cannot be set; allowed: a config "
        "that has ship.mmg (ship=kvlcc2 has ship.mmg) and its keys"
    )


@pytest.mark.parametrize("waypoints", ["[[0,0],[3000]]", "[[0,0],[a,b]]"])
def test_ragged_or_text_waypoints_are_refused(waypoints):
    refused(f"track=route track.waypoints={waypoints}", "track.waypoints: need a list of [x, y] pairs in metres")


def test_a_route_path_that_is_no_regular_file_is_refused_without_blocking(tmp_path):
    fifo = tmp_path / "route.csv"
    os.mkfifo(fifo)  # reading it would wait for a writer forever
    refused(f"track=route_csv track.path={fifo}", f"track.path='{fifo}': not a regular file")


@pytest.mark.slow
def test_a_calm_sea_works(tmp_path):
    p = cli("waves.Hs=0", "mc.runs=2", "sim.duration=10", f"hydra.run.dir={tmp_path}")
    assert p.returncode == 0 and (tmp_path / "metrics.csv").exists()


@pytest.mark.slow
def test_a_diverging_replicate_is_flagged_frozen_and_excluded():
    # paper gains from a 30 deg heading error diverge; a batch mixes them with healthy ones
    loop_cfg = [make_cfg("scenario=paper", "sim.duration=400", f"sim.init.dpsi_deg={d}") for d in (0, 30)]
    ok = montecarlo.run_batch(loop_cfg[0], [0, 1])
    bad = montecarlo.run_batch(loop_cfg[1], [0, 1])
    assert (ok.status == "ok").all() and (bad.status == "diverged").all()
    assert bad.t_diverged_s.notna().all() and bad.xte_rms_m.isna().all()
    assert set(bad.diverged_reason) <= {"circling", "xte", "yaw_rate", "nonfinite"}
    from shipmc.reporting.aggregation import summarise

    s = summarise(pd.concat([ok, bad])).set_index("metric")
    assert s.loc["xte_rms_m", "n_diverged"] == 2 and s.loc["xte_rms_m", "n"] == 2
    assert s.loc["xte_rms_m", "mean"] == pytest.approx(ok.xte_rms_m.mean())


@pytest.mark.slow  # 2.5 s: the fast tier stays under a minute
def test_nonfinite_state_cannot_poison_the_batch():
    """A replicate whose state turns NaN mid-run is flagged 'nonfinite'; the others are exactly
    what they are when run alone."""
    c = make_cfg("sim.duration=60", "mc.runs=3", "controller.w0=20")
    loop = build.build_loop(c, [0, 1, 2])
    orig = loop.controller.__class__.__call__

    def poisoned(self, sig, states):
        d, ds, ex = orig(self, sig, states)
        if np.abs(sig.r[1]) > 1e-4:  # once replicate 1 has started to turn
            d = d.copy()
            d[1] = np.nan
        return d, ds, ex

    from tests_support import measured

    from shipmc.simulation.integrator import simulate

    loop.controller.__class__ = type("Poisoned", (loop.controller.__class__,), {"__call__": poisoned})
    st = build.settings(c)
    m, mon = measured(loop, build.metric_settings(c))
    simulate(loop, st, m, mon)
    r = pd.DataFrame(m.result(mon))
    assert list(r.status) == ["ok", "diverged", "ok"] and r.diverged_reason[1] == "nonfinite"
    alone = montecarlo.run_batch(c, [0, 2])
    for col in ("xte_rms_m", "rudder_travel_deg", "rudder_max_deg"):
        np.testing.assert_array_equal(r[col].to_numpy()[[0, 2]], alone[col].to_numpy())


@pytest.mark.slow
def test_a_killed_sweep_keeps_finished_jobs_and_resumes(tmp_path):
    out = tmp_path / "sweep"
    args = [
        sys.executable,
        "-m",
        "shipmc",
        "+sweep=waves",
        "mc.runs=4",
        "sim.duration=150",
        "hydra/launcher=basic",
        "record=none",
        f"hydra.sweep.dir={out}",
    ]
    p = subprocess.Popen(args, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    t0 = time.time()
    while len(list(out.glob("*/manifest.json"))) < 2 and time.time() - t0 < 120:
        time.sleep(0.05)
    os.killpg(p.pid, signal.SIGKILL)
    p.wait()
    # a job is finished when its manifest is written (after its metrics.csv)
    finished = sorted(m.parent / "metrics.csv" for m in out.glob("*/manifest.json"))
    assert 2 <= len(finished) < 6, "the sweep should have been killed midway"
    stamps = {f: f.stat().st_mtime_ns for f in finished}
    for f in finished:
        assert len(pd.read_csv(f)) == 4  # complete files: written atomically
    assert not (out / "replicates.csv").exists()
    # re-run into the same folder: only the missing jobs run, then all six are aggregated
    r = subprocess.run(args + ["resume=true"], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr[-2000:]
    assert all(f.stat().st_mtime_ns == stamps[f] for f in finished)
    assert len(list(out.glob("*/metrics.csv"))) == 6
    rep = pd.read_csv(out / "replicates.csv")
    assert sorted(rep["waves.Hs"].unique()) == [1, 2, 3, 4, 5, 6] and len(rep) == 24


@pytest.mark.slow
def test_resume_refuses_a_different_config(tmp_path):
    assert cli("mc.runs=2", "sim.duration=5", f"hydra.run.dir={tmp_path}").returncode == 0
    stamps = {f: f.stat().st_mtime_ns for f in tmp_path.rglob("*") if f.is_file()}
    again = cli("mc.runs=3", "sim.duration=5", "resume=true", f"hydra.run.dir={tmp_path}")
    assert again.returncode == 2 and "different config" in again.stderr
    assert {f: f.stat().st_mtime_ns for f in tmp_path.rglob("*") if f.is_file()} == stamps  # nothing rewritten
    same = cli("mc.runs=2", "sim.duration=5", "resume=true", f"hydra.run.dir={tmp_path}")
    assert same.returncode == 0 and "is complete, skipped" in same.stdout + same.stderr


@pytest.mark.parametrize(
    "override, says",
    [
        ("controller.c1=nan", "controller.c1=nan"),
        ("wind=gusty wind.speed=nan", "wind.speed=nan"),
        ("sim.diverge_xte=nan", "sim.diverge_xte=nan"),
        ("controller.w0=inf", "controller.w0=inf"),
        ("mc.seed=-1", "mc.seed=-1"),
        ("sim.duration=1 sim.dt=0.3", "it would simulate 0.9 s"),
        ("ship.K_E=0", "ship.K_E=0.0"),
        ("current=uniform current.speed=-1", "current.speed=-1.0"),
        ("mc.perturb.K_pct=150", "mc.perturb.K_pct=150.0"),
        ("metrics.xte_band=0", "metrics.xte_band=0.0"),
        # metrics over no autopilot sample, or a tail dropped between two
        ("sim.mode=sampled sim.Ts=20 sim.duration=10", "sim.Ts=20.0 is out of range: allowed <= sim.duration"),
        ("sim.mode=sampled sim.Ts=0.3 sim.duration=10", "a whole number of autopilot samples sim.Ts = 0.3 s"),
        # each inside its range, meaningless together
        ("ship.Cb=1", "ship.Cb=1.0 is out of range: allowed [0.3, 0.95]"),  # the sea divided by 1 - Cb
        ("ship.B=200", "ship.B=200.0 is out of range: allowed < ship.L = 126.0 m"),
        ("ship.d=30", "ship.d=30.0 is out of range: allowed < ship.B = 20.8 m"),
        ("ship=frigate ship.table_U=[9,6,12]", "ship.table_U=[9.0, 6.0, 12.0] is out of range: allowed increasing"),
        ("ship=frigate ship.table_K=[0.1,0.2]", "allowed one value per ship.table_U speed (3)"),
        ("ship=kvlcc2 ship.model=mmg ship.L=10 ship.B=5 ship.d=2", "ship.mmg.nabla=312600.0 is out of range"),
        ("sim.init.dy=2000", "sim.init.dy=2000.0 is out of range: allowed |dy| < sim.diverge_xte = 1000.0 m"),
        ("sim.init.r_deg_s=40", "sim.init.r_deg_s=40.0 is out of range: allowed |r| < sim.diverge_r_deg_s"),
        ("record=save record.replicates=[3,3] mc.runs=5", "record.replicates=[3, 3] is out of range: allowed distinct"),
        ("record=save record.replicates=[7] mc.runs=5", "allowed replicates < mc.runs = 5"),
        # finite extremes inside the old ranges: tracebacks, hangs or gigabytes
        ("waves.Hs=1e300", "waves.Hs=1e+300 is out of range: allowed [0, 20] m"),
        ("waves.Hs=1e-300", "waves.Hs=1e-300 is out of range: allowed 0 (calm sea) or >= 0.01 m"),
        ("ship.speed=1e-300", "ship.speed=1e-300 is out of range: allowed [0.1, 30] m/s"),
        ("ship.L=1e300", "ship.L=1e+300 is out of range: allowed [1, 500] m"),
        ("controller.w0=1e300", "controller.w0=1e+300 is out of range: allowed (0, 10000] rad/s"),
        ("sim.dt=1e-300", "at most 1e+08 steps of sim.dt = 1e-300 s"),
        ("sim.duration=1e300", "at most 1e+08 steps of sim.dt = 0.1 s"),
        ("waves.n_components=1000000", "waves.n_components=1000000 is out of range: allowed [0, 4096]"),
        # finite extremes that gave tracebacks (the wave filter's design, the spectrum, the MMG
        # tables) or replicates diverged at their first step, found by an attack over every setting
        ("ship.K=1e-300", "ship.K=1e-300 is out of range: allowed [0.0001, 10] 1/s"),
        ("ship.T=1e300", "ship.T=1e+300 is out of range: allowed [0.1, 10000] s"),
        ("ship.alpha=1e300", "ship.alpha=1e+300 is out of range: allowed [0, 1e+07] s^3"),
        ("ship.d=1e-300", "ship.d=1e-300 is out of range: allowed >= ship.B / 20 = 1.04 m (B/d <= 20)"),
        ("ship.B=4 ship.d=1", "ship.B=4.0 is out of range: allowed >= ship.L / 30 = 4.2 m (L/B <= 30)"),
        (
            "ship=kvlcc2 ship.model=mmg ship.mmg.C2_plus=1e300",
            "ship.mmg.C2_plus=1e+300 is out of range: allowed [-10, 10]",
        ),
        ("ship=kvlcc2 ship.model=mmg ship.mmg.k_zz=1e300", "ship.mmg.k_zz=1e+300 is out of range: allowed (0, 0.5]"),
        ("ship=kvlcc2 ship.model=mmg ship.mmg.k0=-10", "ship.mmg: no propeller rate drives kvlcc2 straight ahead"),
        ("sim.init.sigma0=-1e7", "sim.init.sigma0=-10000000.0 is out of range: allowed on the track: [0, inf]"),
        ("track.wavelength=1e-300", "track.wavelength=1e-300 is out of range: allowed a finite value >= 10 m"),
        ("guidance.l2=1e300", "guidance.l2=1e+300 is out of range: allowed (0, 1] rad/s"),
        ("controller.tau=1e-300", "controller.tau=1e-300 is out of range: allowed >= the control step 0.1 s"),
        ("controller=pid controller.wn=1e300", "controller.wn=1e+300 is out of range: allowed (0, 10] rad/s"),
        ("waves.spectrum.Hs=1e-300", "waves.spectrum.Hs=1e-300 is out of range: allowed 0 (calm sea) or >= 0.01 m"),
        # periods that put the whole spectrum outside any finite grid: NaN, ZeroDivision, Overflow
        ("waves/spectrum=jonswap waves.spectrum.Tp=1e-9", "waves.spectrum.Tp=1e-09 is out of range: allowed [1, 30] s"),
        ("waves/spectrum=ittc waves.spectrum.T1=1e300", "waves.spectrum.T1=1e+300 is out of range: allowed [1, 30] s"),
        (
            "waves/spectrum=jonswap waves.spectrum.gamma=1e300",
            "waves.spectrum.gamma=1e+300 is out of range: allowed [1, 7]",
        ),
        ("sensors.heading_std_deg=1e300", "sensors.heading_std_deg=1e+300 is out of range: allowed [0, 30] deg"),
        ("sensors.position_period=1e300", "sensors.position_period=1e+300 is out of range: allowed [0, 3600] s"),
        ("wind.speed=1e300", "wind.speed=1e+300 is out of range: allowed [0, 120] m/s"),
        ("current.speed=1e300", "current.speed=1e+300 is out of range: allowed [0, 10] m/s"),
        ("sim.diverge_xte=1e-300", "sim.diverge_xte=1e-300 is out of range: allowed a finite value >= 1 m"),
        ("sim.init.sigma0=1e300", "sim.init.sigma0=1e+300 is out of range: allowed [-1e+07, 1e+07]"),
        ("mc.init_dy_std=1e300", "mc.init_dy_std=1e+300 is out of range: allowed < sim.diverge_xte / 4 = 250 m"),
        # a run that would end at once and count as ok: a vanishing lap, a route given in degrees
        ("track=circle track.laps=1e-300", "track: 1.26e-296 m long, shorter than the ship (ship.L = 126.0 m)"),
        ("track=route track.waypoints=[[57.1,11.2],[57.2,11.3]]", "track: 0.141 m long, shorter than the ship"),
    ],
)
def test_numbers_that_would_change_the_physics_silently_are_refused(override, says):
    refused(override, says)


def test_an_unbounded_track_is_allowed():
    assert shipmc.compose(["mc.runs=1"]).track.length_x == float("inf")


@pytest.mark.slow
@pytest.mark.parametrize("sig, workers", [(signal.SIGTERM, 2), (signal.SIGINT, 2), (signal.SIGTERM, 1)])
def test_a_signal_stops_a_job_at_once_and_cleanly(tmp_path, sig, workers):
    """SIGTERM (a scheduler) to the job, SIGINT (Ctrl-C) to its process group: exit 128 + signal
    within seconds, one line and no traceback, no process left, no results, a valid recording."""
    out = tmp_path / "job"
    # a terminal's job takes SIGINT; one started in the background of a script without job control
    # inherits SIGINT ignored (and rightly keeps ignoring it), so the test restores the default
    p = subprocess.Popen(
        [sys.executable, "-m", "shipmc", "mc.runs=4000", f"mc.workers={workers}", f"hydra.run.dir={out}"],
        cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )  # fmt: skip
    deadline = time.time() + 60
    while not (out / "replicate_000.rrd").exists() and time.time() < deadline:
        time.sleep(0.2)
    time.sleep(2)  # simulating, the recording open
    t0 = time.time()
    os.killpg(p.pid, sig) if sig == signal.SIGINT else p.send_signal(sig)
    _, err = p.communicate(timeout=60)
    took = time.time() - t0
    assert p.returncode == 128 + sig, err[-2000:]
    assert took < 15  # about 0.4 s on a quiet machine; a loaded CI machine needs more
    assert err.strip().splitlines() == [
        f"interrupted ({sig.name}): {out} has no results (resume=true reruns it); finished jobs are kept"
    ]
    time.sleep(0.5)
    left = subprocess.run(["pgrep", "-f", f"hydra.run.dir={out}"], capture_output=True, text=True).stdout.split()
    assert left == []
    assert not (out / "metrics.csv").exists()
    rerun = Path(sys.executable).with_name("rerun")
    if rerun.exists():
        v = subprocess.run(
            [str(rerun), "rrd", "verify", str(out / "replicate_000.rrd")], capture_output=True, text=True
        )
        assert v.returncode == 0, f"{v.stdout}{v.stderr} (the job ended {took:.1f} s after the signal)"


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_a_signal_during_start_up_is_one_line(tmp_path, sig):
    """Ctrl-C or SIGTERM while Python still imports numpy, pandas and Hydra: one line, not a
    traceback through the import machinery."""
    for delay in (0.3, 0.6, 1.0):  # importing: the first import of pandas alone takes longer
        p = subprocess.Popen(
            [sys.executable, "-m", "shipmc", "mc.runs=2", f"hydra.run.dir={tmp_path / 'job'}"],
            cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True,
            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
        )  # fmt: skip
        time.sleep(delay)
        p.send_signal(sig)
        _, err = p.communicate(timeout=60)
        if p.returncode != -sig:  # -sig: killed before the interpreter had set any handler (a loaded machine)
            break
    assert p.returncode == 128 + sig and err.strip().splitlines() == [
        f"interrupted ({sig.name}) while starting: no job ran"
    ], err[-2000:]


@pytest.mark.slow
def test_an_interrupted_joblib_sweep_is_one_line_and_keeps_nothing_running(tmp_path):
    out = tmp_path / "sweep"
    p = subprocess.Popen(
        [sys.executable, "-m", "shipmc", "+sweep=waves", "mc.runs=2000", "record=none", f"hydra.sweep.dir={out}"],
        cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )  # fmt: skip
    deadline = time.time() + 90
    while not list(out.glob("*/.lock")) and time.time() < deadline:  # the jobs running
        time.sleep(0.2)
    time.sleep(1)
    os.killpg(p.pid, signal.SIGINT)  # Ctrl-C: the whole process group
    _, err = p.communicate(timeout=60)
    lines = err.strip().splitlines()
    # one line from each running job (each in its own process, which got the Ctrl-C too), then the sweep's
    assert p.returncode == 130 and lines[-1] == (
        f"interrupted (SIGINT): the sweep in {out} stopped; its finished jobs are kept "
        "(the same command with resume=true runs the others)"
    ), err[-3000:]
    job_line = rf"interrupted \(SIGINT\): {out}/\d_waves.Hs=\d has no results .*"
    assert len(lines) <= 3 and all(re.fullmatch(job_line, ln) for ln in lines[:-1]), "\n".join(lines)
    deadline = time.time() + 15
    while (left := running_in_group(p.pid)) and time.time() < deadline:
        time.sleep(0.5)
    assert left == []


def running_in_group(pgid: int) -> list[str]:
    """The processes of group ``pgid`` that still run (a zombie has ended: its reaper is init)."""
    out = subprocess.run(["ps", "-o", "pid=,stat=", "-g", str(pgid)], capture_output=True, text=True).stdout
    return [pid for pid, stat in (ln.split() for ln in out.splitlines()) if not stat.startswith("Z")]


@pytest.mark.slow
def test_an_interrupted_rerun_of_a_finished_job_says_its_results_are_kept(tmp_path):
    """The same config run again into its finished folder and stopped midway: the earlier results
    stay whole (atomic writes), and the line says so instead of 'has no results'."""
    out = tmp_path / "job"
    args = [sys.executable, "-m", "shipmc", "mc.runs=1000", "sim.duration=300", "record=none", f"hydra.run.dir={out}"]
    first = subprocess.run(args, cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert first.returncode == 0, first.stderr[-2000:]
    before = (out / "metrics.csv").read_bytes()
    p = subprocess.Popen(args, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 60
    while not (out / ".lock").exists() and time.time() < deadline:  # the job has its folder: running
        time.sleep(0.1)
    time.sleep(1)  # simulating: the run takes several seconds (a fixed wait let a fast machine finish)
    p.send_signal(signal.SIGTERM)
    _, err = p.communicate(timeout=60)
    assert p.returncode == 143, err[-2000:]
    assert err.strip().splitlines() == [
        f"interrupted (SIGTERM): {out} keeps the results of its earlier finished run; finished jobs are kept"
    ]
    assert (out / "metrics.csv").read_bytes() == before


@pytest.mark.slow
def test_a_worker_killed_from_outside_ends_the_job_in_one_line(tmp_path):
    """SIGKILL to one of the job's pool workers (what the out-of-memory killer does): the job stops
    its other workers and says so in one line, exit 1, no traceback, no results, no process left."""
    out = tmp_path / "job"
    p = subprocess.Popen(
        [sys.executable, "-m", "shipmc", "mc.runs=4000", "mc.workers=2", "record=none", f"hydra.run.dir={out}"],
        cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True,
    )  # fmt: skip
    deadline, workers = time.time() + 60, []
    while not workers and time.time() < deadline:
        time.sleep(0.5)
        workers = subprocess.run(["pgrep", "-P", str(p.pid)], capture_output=True, text=True).stdout.split()
    assert workers, "the job started no worker"
    time.sleep(2)  # simulating
    os.kill(int(workers[0]), signal.SIGKILL)
    _, err = p.communicate(timeout=60)
    assert p.returncode == 1, err[-2000:]
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: a worker process died without a word"), lines
    assert "Traceback" not in err and not (out / "metrics.csv").exists()
    time.sleep(0.5)
    left = subprocess.run(["pgrep", "-f", f"hydra.run.dir={out}"], capture_output=True, text=True).stdout.split()
    assert left == []


def _mount_tmpfs(path: Path, *opts) -> bool:
    """A small tmpfs at ``path`` (root only: CI and this machine run as root), or False."""
    path.mkdir()
    r = subprocess.run(["mount", "-t", "tmpfs", "-o", ",".join(opts), "tmpfs", str(path)], capture_output=True)
    return r.returncode == 0


@pytest.fixture
def tmpfs(tmp_path):
    mounted = []

    def make(name, *opts):
        p = tmp_path / name
        if not _mount_tmpfs(p, *opts):
            pytest.skip("cannot mount a tmpfs here (needs root)")
        mounted.append(p)
        return p

    yield make
    for p in mounted:
        subprocess.run(["umount", str(p)], capture_output=True)


@pytest.mark.slow
def test_a_full_disk_is_refused_before_simulating_in_one_line(tmpfs):
    full = tmpfs("full", "size=200k")
    p = cli("mc.runs=4", "sim.duration=300", f"hydra.run.dir={full}/job")
    assert p.returncode == 2 and p.stderr.count("\n") == 1, p.stderr
    assert "MB free, the job writes about" in p.stderr and "record=none" in p.stderr
    assert not list(full.rglob("metrics.csv")) and not list(full.rglob("*.tmp*"))


@pytest.mark.slow
def test_a_disk_that_fills_mid_job_is_one_error_line_without_the_recorders_own(tmpfs):
    """The disk fills once the recording has started: the job ends with one error line (exit 1),
    at most one warning each for the log file and the recording, and none of the Rerun SDK's own
    log lines (quiet unless RUST_LOG says otherwise: shipmc/__main__.py)."""
    disk = tmpfs("filling", "size=16m")
    env = {k: v for k, v in os.environ.items() if k != "RUST_LOG"}
    job = subprocess.Popen(
        [sys.executable, "-m", "shipmc", "mc.runs=4", "sim.duration=300", f"hydra.run.dir={disk}/job"],
        cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env,
    )  # fmt: skip
    deadline = time.time() + 60
    while not (disk / "job" / "replicate_000.rrd").exists() and time.time() < deadline:
        time.sleep(0.05)
    with open(disk / "fill", "wb") as f, contextlib.suppress(OSError):
        while True:
            f.write(bytes(1 << 20))
    out, err = job.communicate(timeout=120)
    lines = err.strip().splitlines()
    assert job.returncode == 1 and lines[-1].startswith("error: cannot write the results to"), err
    assert "No space left on device" in lines[-1] and "Traceback" not in err
    assert sum("cannot write the log" in x for x in lines) <= 1, err
    assert sum("recording failed" in x for x in (out + err).splitlines()) <= 1
    assert "re_sdk" not in err and "re_log_encoding" not in err, err


@pytest.mark.slow
def test_a_sweep_folder_that_stops_taking_files_ends_in_one_line_per_lost_job(tmp_path):
    """The sweep's folder stops taking new entries once its first job has finished (chattr +i,
    as a disk remounted read-only: jobs cannot make their folders): each lost job says so in one
    line, the sweep's last line says what is kept and that missing.csv and the tables could not be
    written, exit 3, no traceback (Hydra's own mkdir, the launcher's list, the sweep's lock)."""
    out = tmp_path / "sweep"
    out.mkdir()
    if subprocess.run(["chattr", "+i", str(out)], capture_output=True).returncode:
        pytest.skip("chattr +i needs root on a file system that has it (ext4)")
    subprocess.run(["chattr", "-i", str(out)], check=True)
    args = ["-m", "waves.Hs=1,2,3,4", "mc.runs=2", "sim.duration=60", "hydra.launcher.n_jobs=1"]
    job = subprocess.Popen(
        [sys.executable, "-m", "shipmc", *args, f"hydra.sweep.dir={out}"],
        cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip
    deadline = time.time() + 120
    while not list(out.glob("0_*/manifest.json")) and time.time() < deadline:
        time.sleep(0.05)
    subprocess.run(["chattr", "+i", str(out)], check=True)
    try:
        _, err = job.communicate(timeout=300)
    finally:
        subprocess.run(["chattr", "-i", str(out)], check=True)
    lines = [x for x in err.splitlines() if "% simulated" not in x]
    lost = [x for x in lines if "cannot write the job's folder" in x]
    assert job.returncode == 3 and "Traceback" not in err, err
    assert 2 <= len(lost) <= 3 and all(x.startswith(f"error: {out}/") for x in lost), err
    assert lines[-1].startswith(f"error: {len(lost)} of 4 jobs ended without results")
    assert "missing.csv could not be written" in lines[-1] and "finish with: python -m pipelines.aggregate" in lines[-1]


@pytest.mark.slow
def test_a_job_that_would_not_fit_in_memory_is_refused_before_simulating(monkeypatch):
    from shipmc.running import app

    monkeypatch.setattr(app, "available_memory", lambda: 1e9)
    cfg = shipmc.compose(["mc.runs=10000", "mc.batch=4096", "waves.n_components=1024"])
    # chunks of 2500 on 2 workers: 2 x (250 MB + 2500 x (25 kB + 1024 x 330 B)) + 3 x 8 B x 10,000 x 751 = 2.49 GB
    with pytest.raises(ConfigError, match=r"mc.batch=4096: the job needs about 2.49 GB \(2 worker\(s\)"):
        app.check_memory(cfg, 2)
    app.check_memory(shipmc.compose(["mc.runs=10000", "mc.batch=256"]), 2)  # the same replicates in smaller chunks


@pytest.mark.slow
def test_the_memory_estimate_bounds_the_measured_peak():
    """The estimate against a worker's measured peak RSS: above it, and not by more than 2x."""
    from shipmc.running import app

    over = ["mc.runs=4096", "mc.batch=4096", "mc.workers=1", "waves.n_components=256", "sim.duration=10", "record=none"]
    # VmHWM: this process's own peak; ru_maxrss after fork and exec reports the forking process's
    # size if it was larger (a long-running xdist worker of 843 MB made this test fail)
    script = (
        "import sys, shipmc; shipmc.simulate(sys.argv[1:]); "
        "print(next(int(l.split()[1]) * 1024 for l in open('/proc/self/status') if l.startswith('VmHWM:')))"
    )
    p = subprocess.run([sys.executable, "-c", script, *over], cwd=ROOT, capture_output=True, text=True, timeout=300)
    peak = int(p.stdout.split()[-1])
    estimate = app.memory_bytes(shipmc.compose(over), 1)
    assert peak < estimate < 2 * peak, (peak, estimate)


def test_a_read_only_folder_is_refused_in_one_line(tmpfs):
    ro = tmpfs("ro", "ro", "size=1m")
    for args in (["mc.runs=2", f"hydra.run.dir={ro}/job"], ["-m", "waves.Hs=1,2", f"hydra.sweep.dir={ro}/sweep"]):
        p = cli(*args, "sim.duration=10")
        assert p.returncode == 2 and p.stderr.startswith("error: ") and p.stderr.count("\n") == 1, p.stderr
        assert "read-only or not writable" in p.stderr


@pytest.mark.slow  # two job start-ups, 3-7 s: the fast tier stays under a minute
def test_a_run_folder_that_is_a_file_is_named_so(tmp_path):
    (tmp_path / "taken").write_text("a file")
    for where in ("taken", "taken/job"):
        p = cli("mc.runs=2", "sim.duration=10", f"hydra.run.dir={tmp_path / where}")
        assert p.returncode == 2 and p.stderr.count("\n") == 1, p.stderr
        assert f"{tmp_path / 'taken'} is a file, not a folder" in p.stderr
    assert (tmp_path / "taken").read_text() == "a file"


@pytest.mark.slow  # a job's start-up, 3 s
def test_a_disk_too_full_for_hydras_own_files_is_one_line(tmp_path):
    """A disk with room for the precheck's metrics but not for the config files Hydra writes first
    (a few kB): one line naming the folder, exit 2, where Hydra printed its traceback, exit 1."""
    disk = tmp_path / "disk"
    disk.mkdir()
    if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs", str(disk)], capture_output=True).returncode:
        pytest.skip("cannot mount a small tmpfs here (needs root)")
    try:
        (disk / "fill").write_bytes(bytes(60 * 1024))  # 4 kB left: less than Hydra's three files
        p = cli("mc.runs=1", "sim.duration=10", "record=none", f"hydra.run.dir={disk / 'run'}")
        assert p.returncode == 2 and p.stderr.count("\n") == 1, p.stderr
        assert p.stderr.startswith(f"error: {disk / 'run'}: 4 kB free on its disk; allowed: a folder with at least")
    finally:
        subprocess.run(["umount", str(disk)], check=True)


@pytest.mark.slow  # 2.5 s: the fast tier stays under a minute
def test_a_failing_recording_never_costs_the_metrics(tmp_path, monkeypatch, caplog):
    from shipmc.reporting import recording

    c = make_cfg("sim.duration=30", "mc.runs=2")
    expected = montecarlo.run_batch(make_cfg("sim.duration=30", "mc.runs=2", "record=none"), [0, 1])

    def full_disk(*_a, **_k):
        raise RuntimeError("File-writer thread shut down prematurely")  # what rerun raises on ENOSPC

    monkeypatch.setattr(recording.Recorder, "_send_one", full_disk)
    with caplog.at_level("WARNING", logger="shipmc"):
        df = montecarlo.run_batch(c, [0, 1], outputs=JobOutputs(tmp_path))
    pd.testing.assert_frame_equal(df, expected)
    assert sum("recording failed" in r.message for r in caplog.records) == 1  # one warning, not one per chunk


def test_an_atomic_write_that_fails_leaves_nothing_behind(tmp_path):
    from shipmc.storage.files import write_atomic

    def half(tmp):
        tmp.write_text("half a file")
        raise OSError(28, "No space left on device")

    with pytest.raises(OSError):
        write_atomic(tmp_path / "metrics.csv", half)
    assert list(tmp_path.iterdir()) == []


def _sweep(out, *over, resume=False):
    return cli(
        "-m",
        "waves.Hs=1,2",
        "sim.duration=10",
        "record=none",
        "hydra/launcher=basic",
        f"hydra.sweep.dir={out}",
        *over,
        *(["resume=true"] if resume else []),
    )


@pytest.mark.slow
def test_a_damaged_job_is_named_left_out_and_rerun_on_resume(tmp_path):
    out = tmp_path / "sweep"
    assert _sweep(out, "mc.runs=4").returncode == 0
    before = pd.read_csv(out / "replicates.csv")
    metrics = next(out.glob("1_*")) / "metrics.csv"  # the folder says its setting: 1_waves.Hs=2
    metrics.write_text("".join(metrics.read_text().splitlines(keepends=True)[:3]))  # truncated: 2 of 4 rows
    p = subprocess.run(
        [sys.executable, "-m", "pipelines.aggregate", str(out)], cwd=ROOT, capture_output=True, text=True
    )
    assert "1_waves.Hs=2: damaged" in p.stderr + p.stdout
    left = pd.read_csv(out / "replicates.csv")
    assert left.job.unique().tolist() == [0] and len(left) == 4  # job 1 never averaged in
    r = _sweep(out, "mc.runs=4", resume=True)
    assert r.returncode == 0 and "has results without an intact manifest" in r.stderr + r.stdout
    pd.testing.assert_frame_equal(pd.read_csv(out / "replicates.csv"), before)  # rerun: the same numbers


@pytest.mark.slow
def test_a_refused_resume_leaves_the_aggregate_right(tmp_path):
    out = tmp_path / "sweep"
    assert _sweep(out, "mc.runs=3").returncode == 0
    stamps = {f: f.stat().st_mtime_ns for f in out.rglob("*") if f.is_file()}
    r = _sweep(out, "mc.runs=4", resume=True)
    assert r.returncode == 2 and "different config" in r.stderr and r.stderr.count("\n") == 1
    # refused before Hydra started: not one file written, Hydra's .hydra/ and multirun.yaml included
    assert {f: f.stat().st_mtime_ns for f in out.rglob("*") if f.is_file()} == stamps
    again = _sweep(out, "mc.runs=3", resume=True)  # the same config resumes: nothing is refused
    assert again.returncode == 0 and (again.stdout + again.stderr).count("is complete, skipped") == 2
    p = subprocess.run(
        [sys.executable, "-m", "pipelines.aggregate", str(out)], cwd=ROOT, capture_output=True, text=True
    )
    assert p.returncode == 0
    rep = pd.read_csv(out / "replicates.csv")
    assert len(rep) == 6  # 3 replicates per job, labelled from the manifests, not Hydra's rewritten files
    assert "3 replicates of" in (out / "tables" / "xte_rms_m.md").read_text()  # the caption, in words


@pytest.mark.slow
@pytest.mark.parametrize("damage", ["truncated", "no status", "a row lost"])
def test_a_folder_without_manifests_is_read_only_where_whole(tmp_path, damage):
    """Jobs written before manifests: each is checked for its status columns and its replicates."""
    from shipmc.reporting import aggregation

    out = tmp_path / "sweep"
    assert _sweep(out, "mc.runs=3").returncode == 0
    for m in out.glob("*/manifest.json"):
        m.unlink()
    f = next(out.glob("1_*")) / "metrics.csv"
    text = f.read_text()
    lines = text.splitlines(keepends=True)
    if damage == "truncated":  # killed mid-write: the last row ends in the middle
        f.write_text(text[: len(text) - len(lines[-1]) // 2])
    elif damage == "no status":
        f.write_text(text.replace(",ok,", ",,", 1))
    else:
        f.write_text("".join(lines[:-1]))
    rep = aggregation.collect(out)
    assert rep.attrs["damaged"] == ["1_waves.Hs=2"] and set(rep.job) == {0} and len(rep) == 3


@pytest.mark.slow
@pytest.mark.parametrize("text", ["controller: {_target_: [", "- a list, not settings"])
def test_a_job_whose_config_no_longer_reads_is_damaged_not_a_traceback(tmp_path, text):
    """An edited or truncated config.yaml: the sweep's aggregate leaves the job out as damaged (its
    manifest no longer holds), and pipelines.plot refuses the folder in one line naming the file."""
    from shipmc.reporting import aggregation

    out = tmp_path / "sweep"
    assert _sweep(out, "mc.runs=3").returncode == 0
    job = next(out.glob("1_*"))
    (job / "config.yaml").write_text(text)
    rep = aggregation.collect(out)
    assert rep.attrs["damaged"] == [job.name] and set(rep.job) == {0} and len(rep) == 3
    p = subprocess.run(
        [sys.executable, "-m", "pipelines.plot", str(job)], cwd=ROOT, capture_output=True, text=True, timeout=120
    )
    assert p.returncode == 2 and p.stderr.count("\n") == 1 and "Traceback" not in p.stderr, p.stderr
    assert (
        p.stderr.startswith(f"error: {job / 'config.yaml'}: not a")
        and "allowed: the config.yaml a job wrote" in p.stderr
    )


def test_a_config_file_that_does_not_read_is_one_config_error_naming_it(tmp_path):
    from shipmc.storage import files

    for text, why in (("a: [", "not a readable config"), ("- a\n- b\n", "not a config"), ("\xff\xfe", "not a")):
        (tmp_path / "config.yaml").write_bytes(text.encode("latin-1"))
        for read in (lambda: files.read_config(tmp_path), lambda: files.config_dict(tmp_path / "config.yaml")):
            with pytest.raises(ConfigError, match=re.escape(f"{tmp_path / 'config.yaml'}: {why}")) as e:
                read()
            assert "\n" not in str(e.value)
    with pytest.raises(ConfigError, match="does not exist: not a job folder"):
        files.read_config(tmp_path / "nowhere")


def test_paired_comparisons_of_an_older_sweep_skip_the_metrics_it_lacks():
    from shipmc.reporting import aggregation

    rows = [
        {"controller": c, "replicate": i, "status": "ok", "xte_rms_m": 5.0 + i + (c == "b"), "rudder_travel_deg": 300.0}
        for c in "ab"
        for i in range(8)
    ]
    p = aggregation.paired_comparisons(pd.DataFrame(rows), ["controller"])  # no xte_random_m: written before it
    assert set(p.metric) == {"xte_rms_m", "rudder_travel_deg"}


@pytest.mark.slow
def test_without_hydra_subdirs_the_cells_stay_apart(tmp_path):
    out = tmp_path / "sweep"
    assert _sweep(out, "mc.runs=2", "hydra.output_subdir=null").returncode == 0
    assert sorted(pd.read_csv(out / "replicates.csv")["waves.Hs"].unique()) == [1, 2]


@pytest.mark.slow
def test_a_second_writer_into_a_job_folder_is_refused(tmp_path):
    from shipmc.storage import manifest

    with manifest.lock(tmp_path / "job"):
        p = cli("mc.runs=2", "sim.duration=5", "record=none", f"hydra.run.dir={tmp_path / 'job'}")
    assert p.returncode == 2 and p.stderr.count("\n") == 1 and "another shipmc is writing there" in p.stderr
    assert f"pid {os.getpid()}" in p.stderr
    assert not (tmp_path / "job" / "metrics.csv").exists()


def test_the_folder_lock_refuses_a_second_holder_and_goes_with_the_first(tmp_path):
    from shipmc.storage import manifest

    with manifest.lock(tmp_path / "job"):
        assert (tmp_path / "job" / ".lock").read_text() == f"pid {os.getpid()}\n"
        with pytest.raises(ConfigError, match=f"another shipmc is writing there \\(pid {os.getpid()}\\)"):
            with manifest.lock(tmp_path / "job"):
                pass
    assert not (tmp_path / "job" / ".lock").exists()
    with manifest.lock(tmp_path / "job"):  # and it can be taken again
        pass


def test_a_worker_whose_parent_died_before_it_was_ready_exits():
    """The kernel's parent-death signal covers only a death after the worker asked for it: a
    worker that finds itself orphaned on start exits instead of waiting for work forever."""
    from shipmc.assembly import montecarlo

    r, w = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child: "its parent" is a process that is not its parent (one that died)
        try:
            montecarlo.die_with_parent(parent=1)
            os.write(w, b"survived")
        finally:
            os._exit(0)
    _, status = os.waitpid(pid, 0)
    os.close(w)
    assert os.read(r, 100) == b"" and os.waitstatus_to_exitcode(status) == 128 + signal.SIGTERM
    os.close(r)


def test_a_worker_that_outlives_its_parent_does_not_hold_the_folder_lock(tmp_path):
    """A forked worker shares its parent's flock; it lets go of it, so the folder's lock dies with
    the job and the refusal names the real holder."""
    from shipmc.assembly import montecarlo
    from shipmc.storage import manifest

    ready_r, ready_w = os.pipe()
    holder = os.fork()
    if holder == 0:  # a job: takes the lock, starts a worker, then dies without cleaning up
        with manifest.lock(tmp_path / "job"):
            worker = os.fork()
            if worker == 0:
                montecarlo._worker_init()
                os.write(ready_w, b"%d" % os.getpid())
                signal.signal(signal.SIGTERM, signal.SIG_IGN)  # a worker stuck past the parent's death
                time.sleep(30)
                os._exit(0)
            time.sleep(0.5)
            os._exit(9)
    worker = int(os.read(ready_r, 100))
    os.waitpid(holder, 0)
    try:
        with manifest.lock(tmp_path / "job"):  # the job is dead: its lock with it
            pass
    finally:
        os.kill(worker, signal.SIGKILL)  # not our child (the job's): init reaps it


def test_a_lock_whose_named_holder_is_gone_names_who_still_holds_it(tmp_path):
    from shipmc.storage import manifest

    with manifest.lock(tmp_path / "job"):
        (tmp_path / "job" / ".lock").write_text("pid 999999999\n")  # a holder that no longer runs
        with pytest.raises(ConfigError, match=f"pid 999999999 has exited; still held by pid {os.getpid()}"):
            with manifest.lock(tmp_path / "job"):
                pass


def test_every_numeric_setting_declares_its_range():
    """A numeric field of any schema (the groups' dataclasses and the plug-ins' constructors)
    without a declared range would take any value: this fails for a new one added without."""
    import dataclasses
    import typing

    from shipmc.assembly import config
    from shipmc.base.ranges import is_numeric, range_of
    from shipmc.plants.mmg import MMGParams

    seen, missing = set(), []

    def walk(t):
        if t in seen:
            return
        seen.add(t)
        for name, hint in typing.get_type_hints(t, include_extras=True).items():
            for arg in (hint, *typing.get_args(hint)):
                if isinstance(arg, type) and dataclasses.is_dataclass(arg):
                    walk(arg)
            if is_numeric(hint) and range_of(hint) is None:
                missing.append(f"{t.__name__}.{name}")

    for t in (config.Config, MMGParams, *config.SCHEMAS.values()):
        walk(t)
    assert len(seen) > 20 and not missing, missing


def _extremes(node, path=""):
    """(key, value) at both ends of every declared range of a composed config's scalar settings:
    a closed end itself, just inside an open one (1e-300 above 0), 1e300 for an unbounded one."""
    import dataclasses
    import typing

    from omegaconf import DictConfig, OmegaConf

    from shipmc.base.ranges import range_of

    t = OmegaConf.get_type(node)
    if dataclasses.is_dataclass(t):
        for name, hint in typing.get_type_hints(t, include_extras=True).items():
            r = range_of(hint)
            if r is None or name not in node or isinstance(node.get(name), (list, DictConfig)) or "list" in str(hint):
                continue
            for end, sign in ((r.lo, -1), (r.hi, 1)):
                if end is None:
                    v = sign * 1e300
                elif (r.lo_open if sign < 0 else r.hi_open) and end == 0:
                    v = -sign * 1e-300
                elif r.lo_open if sign < 0 else r.hi_open:
                    v = end * (1 + 1e-9 * -sign) if end > 0 else end * (1 - 1e-9 * -sign)
                else:
                    v = end
                yield f"{path}{name}", int(v) if "int" in str(hint) and abs(v) < 1e18 else v
    for k in node.keys():
        child = node._get_node(k)
        if isinstance(child, DictConfig) and not child._is_none() and not child._is_missing():
            yield from _extremes(child, f"{path}{k}.")


#: what sets the cost (bounded apart: the steps, the memory and the disk checks) or only names things
COST_KEYS = ("mc.runs", "mc.batch", "mc.workers", "sim.duration", "sim.dt", "sim.Ts", "record.", "waves.n_components")


@pytest.mark.slow
@pytest.mark.parametrize(
    "base, keys",
    [([], ""), (["ship=kvlcc2", "ship.model=mmg"], "ship."), (["controller=pid"], "controller.")],
    ids=["default", "mmg", "pid"],
)
def test_no_value_inside_a_declared_range_breaks_the_model(base, keys):
    """Every declared range of every setting at both ends (issue #30; of the ship's keys on the MMG
    plant, of the controller's for PID): refused in one line, or a run
    that ends without a traceback and with no replicate diverged at its first step (a ship cannot
    leave the track by 1 km or turn at 30 deg/s within 0.1 s: a divergence that fast is numerical)."""
    import copy

    from omegaconf import OmegaConf
    from omegaconf.errors import OmegaConfBaseException

    from shipmc.running import app

    tiny = ["mc.runs=2", "sim.duration=2", "record=none", "mc.workers=1"]
    composed = shipmc.compose([*base, *tiny])
    broken = []
    for key, value in _extremes(composed):
        if key.startswith(COST_KEYS) or not key.startswith(keys):  # another config's keys: the default's
            continue
        # the value set on the composed config (as a Hydra override would, its type checked by the
        # schema), then the checks shipmc.compose runs: composing anew each time cost 0.3 s a value
        cfg = copy.deepcopy(composed)
        try:
            OmegaConf.update(cfg, key, value, merge=False)
            app.preflight(cfg)
        except (ConfigError, OmegaConfBaseException):
            continue
        except Exception as e:  # noqa: BLE001 (refused in one line, as compose would, or broken)
            if app.input_error(e) is None:
                broken.append(f"{key}={value!r}: {type(e).__name__}: {str(e)[:120]}")
            continue
        try:
            df = shipmc.simulate(cfg)
        except Exception as e:  # noqa: BLE001 (every other failure is what this test looks for)
            broken.append(f"{key}={value!r}: {type(e).__name__}: {str(e)[:120]}")
            continue
        first = (df.status == "diverged") & (df.t_diverged_s <= 0.1 + 1e-9)
        if first.any():
            broken.append(f"{key}={value!r}: diverged at the first step")
    assert not broken, "\n".join(broken)


@pytest.mark.parametrize(
    "override, says",
    [
        ("controller.c1=-1", "controller.c1=-1.0 is out of range: allowed (0, 10] 1/s"),
        ("waves.f_hi=1e300", "waves.f_hi=1e+300 is out of range: allowed (1, 20] x omega_p"),
        ("metrics.run_in=700", "metrics.run_in=700.0 is out of range: allowed <= 0.9 sim.duration = 675 s"),
        ("waves.f_lo=1e-300", "waves.f_lo=1e-300 is out of range: allowed [0.05, 1) x omega_p"),
        ("guidance=los guidance.lookahead=1e-300", "guidance.lookahead=1e-300 is out of range: allowed [1, 100000] m"),
        ("controller.m_over_n=1.5", "controller.m_over_n=1.5 is out of range: allowed (0, 1)"),
        ("guidance.l2=0", "guidance.l2=0.0"),
        ("controller=pid controller.zeta=0", "controller.zeta=0.0"),
        ("track=circle track.laps=0", "track.laps=0.0"),
        ("track.amplitudes=[300,nan] track=multisine", "track.amplitudes=[300.0, nan]"),
        ("waves/spectrum=jonswap waves.spectrum.Tp=-3", "waves.spectrum.Tp=-3.0"),
        ("ship=kvlcc2 ship.mmg.t_P=1.2", "ship.mmg.t_P=1.2 is out of range: allowed [0, 0.9]"),
        ("record.every=0", "record.every=0"),
        ("sim.Ts=0", "sim.Ts=0.0"),
        ("ship.speed=inf", "ship.speed=inf"),
        # a steady window of one sample: its RMS is its max (issue #29)
        ("sim.duration=300 metrics.steady_after=300", "metrics.steady_after=300.0 is out of range: allowed <= 0.9 sim"),
    ],
)
def test_declared_ranges_refuse_with_the_range(override, says):
    refused(override, says)


def refused(override, says):
    """The composed overrides are refused with a message that contains ``says``."""
    with pytest.raises(ConfigError, match=re.escape(says)):
        shipmc.compose(override.split())


@pytest.mark.slow
def test_a_killed_sweep_parent_leaves_no_job_running(tmp_path):
    """SIGKILL gives the parent no chance to stop joblib's workers: a worker running a job dies
    with it (an idle worker that never got a job exits on loky's idle timeout)."""
    out = tmp_path / "sweep"
    p = subprocess.Popen(
        [sys.executable, "-m", "shipmc", "+sweep=waves", "mc.runs=2000", "record=none", f"hydra.sweep.dir={out}"],
        cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True,
    )  # fmt: skip
    deadline = time.time() + 60
    while not list(out.glob("*/.lock")) and time.time() < deadline:  # a job running
        time.sleep(0.2)
    time.sleep(2)
    os.kill(p.pid, signal.SIGKILL)
    p.wait()

    def cpu_ticks():
        ticks = {}
        for stat in Path("/proc").glob("[0-9]*/stat"):
            try:
                f = stat.read_text().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if f[2] == str(p.pid):  # process group
                ticks[stat.parent.name] = int(f[11]) + int(f[12])  # utime + stime
        return ticks

    time.sleep(5)
    before = cpu_ticks()
    time.sleep(2)
    after = cpu_ticks()
    busy = {pid for pid in after if after[pid] - before.get(pid, 0) > 20}  # > 0.2 s of CPU in 2 s
    for pid in after:  # the idle leftovers: not the test's to keep
        with contextlib.suppress(ProcessLookupError):
            os.kill(int(pid), signal.SIGKILL)
    assert not busy, f"still computing after the parent was killed: {busy}"
    assert not list(out.glob("*/metrics.csv"))  # the killed jobs left no results to be mistaken for done


@pytest.mark.slow
def test_a_job_that_fails_costs_the_sweep_only_itself(tmp_path):
    """One job of a sweep exits with an input error only it has (no viewer to connect to): the
    other runs and is aggregated, missing.csv names the failed one, exit 3; a resume without the
    fault runs only the missing job."""
    out = tmp_path / "sweep"
    args = ["-m", "mc.runs=2", "sim.duration=5", f"hydra.sweep.dir={out}"]
    p = cli(*args, "record=none,connect", "mc.seed=1,2")
    assert p.returncode == 3, p.stderr[-2000:]
    assert (
        p.stderr.strip()
        .splitlines()[-1]
        .startswith("error: 2 of 4 jobs ended without results (#2 exit 2, #3 exit 2); 2 finished jobs aggregated into")
    )
    missing = pd.read_csv(out / "missing.csv")
    assert missing.job.tolist() == [2, 3] and missing.overrides.str.contains("record=connect").all()
    assert sorted(pd.read_csv(out / "replicates.csv").job.unique().tolist()) == [0, 1]


@pytest.mark.slow
def test_a_killed_sweep_worker_costs_only_its_jobs_and_the_sweep_finishes(tmp_path):
    """SIGKILL of the process running one job of a joblib sweep (what the out-of-memory killer
    does): the jobs running then end without results, the others run in a fresh pool, the
    finished ones are aggregated, one line and exit 3."""
    out = tmp_path / "sweep"
    p = subprocess.Popen(
        [sys.executable, "-m", "shipmc", "-m", "waves.Hs=1,2,3,4", "mc.runs=200", "sim.duration=300",
         "record=none", f"hydra.sweep.dir={out}"],
        cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True,
    )  # fmt: skip
    deadline = time.time() + 90
    while not (lock := out / "0_waves.Hs=1" / ".lock").exists() and time.time() < deadline:
        time.sleep(0.2)
    time.sleep(1)
    os.kill(int(lock.read_text().split()[1]), signal.SIGKILL)
    _, err = p.communicate(timeout=300)
    assert p.returncode == 3, err[-3000:]
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1
    missing = pd.read_csv(out / "missing.csv")
    assert 0 in missing.job.tolist() and (missing.state == "KILLED").all()
    finished = set(pd.read_csv(out / "replicates.csv").job.unique())
    assert finished == {0, 1, 2, 3} - set(missing.job) and {2, 3} <= finished
    assert not (out / ".running").exists()


def test_a_failed_slurm_task_is_reported_by_its_own_line_not_by_srun(tmp_path):
    pytest.importorskip("hydra_plugins.hydra_submitit_launcher", reason="the [slurm] extra is not installed")
    from types import SimpleNamespace

    from shipmc.running import slurm

    log = tmp_path / "task.err"
    log.write_text(
        "[2026-12-18 00:00:00][HYDRA] a log line\n"
        "error: track.path='r.csv': no such file\n"
        "srun: error: node1: task 0: Exited with exit code 2\n"
    )
    job = SimpleNamespace(paths=SimpleNamespace(stderr=log))
    assert slurm._from_log(job, "FAILED", "NonZeroExitCode") == (
        "FAILED",
        "NonZeroExitCode: error: track.path='r.csv': no such file",
    )


@pytest.mark.slow  # over 2 s: the fast tier stays under a minute
def test_a_swept_value_given_twice_is_refused():
    """waves.Hs=2,2.0 would run the same job twice and count its replicates twice (n doubled, the
    confidence interval narrowed)."""
    with pytest.raises(ConfigError, match=re.escape("waves.Hs=2,2.0,3: 2 and 2.0 are the same value")):
        precheck(["-m", "waves.Hs=2,2.0,3", "mc.runs=2"])
    with pytest.raises(ConfigError, match="pid and pid are the same value"):
        precheck(["-m", "controller=pid,eso_bftsm,pid", "mc.runs=2"])
    precheck(["-m", "waves.Hs=2,3", "mc.runs=2"])  # distinct values pass


@pytest.mark.slow  # over 2 s: the fast tier stays under a minute
def test_finished_results_of_another_config_are_never_replaced(tmp_path):
    from shipmc.running.app import run_job

    tiny = ("mc.runs=2", "sim.duration=5", "record=none")
    run_job(make_cfg(*tiny), tmp_path, overrides=["mc.runs=2"])
    files = {f: f.read_bytes() for f in tmp_path.rglob("*") if f.is_file()}
    with pytest.raises(ConfigError) as e:  # a repeated timestamped folder, another config
        run_job(make_cfg(*tiny, "waves.Hs=4"), tmp_path)
    assert str(e.value).startswith(f"{tmp_path} holds the finished results of a different config (mc.runs=2)")
    assert {f: f.read_bytes() for f in tmp_path.rglob("*") if f.is_file()} == files
    run_job(make_cfg(*tiny), tmp_path, overrides=["mc.runs=2"])  # the same config may run again
    assert {f: f.read_bytes() for f in tmp_path.rglob("*") if f.is_file()} == files  # the same numbers
    # settings that change no number are the same job: a resume that changes them skips it
    run_job(make_cfg(*tiny, "mc.workers=1", "mc.batch=1", "resume=true"), tmp_path)
    assert {f: f.read_bytes() for f in tmp_path.rglob("*") if f.is_file()} == files


@pytest.mark.slow  # over 2 s: the fast tier stays under a minute
def test_an_edited_data_file_makes_its_results_stale(tmp_path):
    from shipmc.running.app import run_job
    from shipmc.storage import manifest

    route = tmp_path / "route.csv"
    route.write_text("x_m,y_m\n0,0\n2000,0\n2000,2000\n")
    over = ("track=route_csv", f"track.path={route}", "mc.runs=2", "sim.duration=5", "record=none")
    run_job(make_cfg(*over), tmp_path / "job")
    assert manifest.state(tmp_path / "job") == "finished"
    route.write_text("x_m,y_m\n0,0\n2000,0\n2000,-2000\n")  # the route turns the other way now
    assert manifest.state(tmp_path / "job") == "damaged"  # resume reruns it, the aggregate leaves it out


@pytest.mark.slow  # over 2 s: the fast tier stays under a minute
def test_a_manifest_checks_its_rows_and_config(tmp_path):
    from shipmc.running.app import run_job
    from shipmc.storage import manifest

    run_job(make_cfg("mc.runs=3", "sim.duration=5", "record=none"), tmp_path)
    m = (tmp_path / "manifest.json").read_text()
    (tmp_path / "manifest.json").write_text(m.replace('"rows": 3', '"rows": 4'))
    assert manifest.state(tmp_path) == "damaged"
    (tmp_path / "manifest.json").write_text(m)
    assert manifest.state(tmp_path) == "finished"
    cfg = (tmp_path / "config.yaml").read_text()
    (tmp_path / "config.yaml").write_text(cfg.replace("runs: 3", "runs: 30"))
    assert manifest.state(tmp_path) == "damaged"


@pytest.mark.slow
def test_a_sweep_into_a_folder_another_sweep_writes_is_refused_before_hydra_writes(tmp_path):
    from shipmc.storage import manifest

    out = tmp_path / "sweep"
    with manifest.lock(out):  # a first sweep, still running
        p = _sweep(out, "mc.runs=2")
    assert p.returncode == 2 and p.stderr.count("\n") == 1, p.stderr[-2000:]
    assert f"another shipmc is writing there (pid {os.getpid()})" in p.stderr
    assert sorted(f.name for f in out.iterdir()) == []  # no multirun.yaml, no job folder


@pytest.mark.slow
def test_a_sweep_into_finished_jobs_of_another_config_is_refused_before_hydra_writes(tmp_path):
    out = tmp_path / "sweep"
    assert _sweep(out, "mc.runs=3").returncode == 0
    stamps = {f: f.stat().st_mtime_ns for f in out.rglob("*") if f.is_file()}
    r = _sweep(out, "mc.runs=4")
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and "finished results of a different config" in r.stderr
    assert {f: f.stat().st_mtime_ns for f in out.rglob("*") if f.is_file()} == stamps


@pytest.mark.slow
def test_a_failed_aggregate_is_one_line_exit_1_with_the_command_that_finishes_it(tmp_path):
    out = tmp_path / "sweep"
    out.mkdir()
    (out / "tables").write_text("in the way")  # the aggregate cannot make its tables folder
    p = _sweep(out, "mc.runs=2")
    assert p.returncode == 1, p.stderr[-2000:]
    last = p.stderr.strip().splitlines()[-1]
    assert last.startswith(f"error: cannot write the sweep's tables into {out}") and "UserWarning" not in p.stderr
    assert last.endswith(f"finish with: python -m pipelines.aggregate {out}")
    assert all((out / f"{j}_waves.Hs={j + 1}" / "metrics.csv").exists() for j in (0, 1))  # results kept
    (out / "tables").unlink()
    fin = subprocess.run(
        [sys.executable, "-m", "pipelines.aggregate", str(out)], cwd=ROOT, capture_output=True, text=True
    )
    assert fin.returncode == 0 and len(pd.read_csv(out / "replicates.csv")) == 4


@pytest.mark.parametrize(
    "fault, code, says",
    [
        (lambda: shipmc.base.errors.Interrupted(signal.SIGTERM), 143, "interrupted (SIGTERM) while aggregating"),
        (lambda: OSError(28, "No space left on device"), 1, "error: cannot write the sweep's tables"),
        (lambda: RuntimeError("a bug"), 1, "error: the aggregate of"),
    ],
)
def test_every_failure_of_the_aggregate_exits_non_zero(tmp_path, monkeypatch, capsys, fault, code, says):
    from omegaconf import OmegaConf

    from shipmc.reporting import aggregation
    from shipmc.running import callbacks

    def fail(_dir):
        raise fault()

    monkeypatch.setattr(aggregation, "aggregate", fail)
    cb = callbacks.AggregateCallback()
    config = OmegaConf.create({"hydra": {"sweep": {"dir": str(tmp_path)}}})
    cb.on_multirun_start(config)
    with pytest.raises(SystemExit) as e:
        cb.on_multirun_end(config)
    assert e.value.code == code
    last = capsys.readouterr().err.strip().splitlines()[-1]
    assert says in last and last.endswith(f"finish with: python -m pipelines.aggregate {tmp_path}")
    assert not (tmp_path / ".lock").exists()  # the sweep's lock goes with it


@pytest.mark.slow  # subprocesses
def test_a_plug_in_target_must_be_a_contract_class_before_anything_is_called(tmp_path):
    """A _target_ that is a function (builtins.open would empty the file) or a class without the
    contract's methods, or a _target_ nested in a plug-in's parameters, is refused before anything
    it names is called: on the command line, through the API and in a results folder's config."""
    f = tmp_path / "F"
    f.write_text("precious")
    opener = f"{{_target_:builtins.open,file:{f},mode:w}}"
    for over, says in (
        (f"ship.model={opener}", "ship.model: _target_=builtins.open is not an importable class"),
        ("ship.model={_target_:pathlib.Path}", "ship.model pathlib.Path: missing bind, yaw_accel"),
        (f"ship.model={{_target_:shipmc.plants.mmg.MMG,p:{opener}}}", "ship.model.p: a _target_ inside a plug-in"),
        (f"waves.spectrum={opener}", "waves.spectrum: _target_=builtins.open"),
    ):
        with pytest.raises(ConfigError, match=re.escape(says)):
            shipmc.compose(["debug=default", *(["waves.spectrum=null"] if "spectrum" in over else []), over])
    p = cli("debug=default", f"ship.model={opener}", f"hydra.run.dir={tmp_path / 'job'}")
    assert p.returncode == 2 and p.stderr.strip().splitlines() == [
        "error: ship.model: _target_=builtins.open is not an importable class; allowed: a class meeting the "
        "shipmc.base.contracts PlantModel contract"
    ]
    assert cli("debug=default", f"hydra.run.dir={tmp_path / 'ok'}").returncode == 0
    cfg = tmp_path / "ok" / "config.yaml"
    cfg.write_text(
        cfg.read_text().replace("  model: norrbin", f"  model: {{_target_: builtins.open, file: {f}, mode: w}}")
    )
    plot = subprocess.run(
        [sys.executable, "-m", "pipelines.plot", str(tmp_path / "ok")], cwd=ROOT, capture_output=True, text=True
    )
    assert plot.returncode == 2 and "ship.model: _target_=builtins.open" in plot.stderr
    assert f.read_text() == "precious"


@pytest.mark.slow  # subprocesses
def test_a_job_that_lost_its_recording_is_not_finished_and_resume_writes_it_again(tmp_path):
    out = tmp_path / "job"
    run = ["debug=default", "record=save", f"hydra.run.dir={out}"]
    assert cli(*run).returncode == 0
    rec = out / "replicate_000.rrd"
    assert manifest.state(out) == "finished"
    rec.unlink()
    assert manifest.state(out) == "damaged"
    again = cli(*run, "resume=true")
    assert again.returncode == 0 and "complete, skipped" not in again.stderr + again.stdout
    assert rec.stat().st_size > 0 and manifest.state(out) == "finished"  # recorded again (the viewer's ids differ)


def test_a_log_file_that_fills_up_says_so_once_and_is_dropped(tmp_path, capsys):
    """A disk that fills mid-job: logging printed a traceback for every record after it; now one
    warning line, and the file handler is dropped (the terminal keeps the log)."""
    import logging

    root = logging.getLogger()
    h = logging.FileHandler(tmp_path / "app.log")
    root.addHandler(h)

    def full(_):
        raise OSError(28, "No space left on device")

    h.stream.write = full
    try:
        app.log_file_stops_when_full()
        for i in range(3):
            logging.getLogger("shipmc").warning("record %d", i)
    finally:
        root.removeHandler(h)
        h.close()
    err = capsys.readouterr().err
    assert err.count("cannot write the log") == 1 and "No space left on device" in err
    assert "Traceback" not in err and "--- Logging error ---" not in err
