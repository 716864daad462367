"""Tuning alike (pipelines.tune) and the fair comparison's configs: search ranges, candidates in one
batch, Pareto fronts, the selection rule, presets, determinism and resumption."""

import re
import subprocess
import sys
import typing

import numpy as np
import optuna
import pandas as pd
import pytest
import yaml
from conftest import CONF

import shipmc
from pipelines import tune
from shipmc.base.errors import ConfigError
from shipmc.base.ranges import range_of
from shipmc.control import controllers
from shipmc.environment.waves import pm_peak_frequency
from shipmc.running import api

LAWS = (controllers.EsoBftsm, controllers.EsoBntsm, controllers.Backstepping, controllers.PID)


@pytest.mark.parametrize("cls", LAWS, ids=lambda c: c.__name__)
def test_every_search_range_is_a_parameter_inside_its_declared_range(cls):
    hints = typing.get_type_hints(cls.__init__, include_extras=True)
    assert cls.SEARCH, "a controller without tunable gains cannot be tuned alike"
    for k, t in cls.SEARCH.items():
        r = range_of(hints[k])
        assert r is not None and r.allows(t.lo) and r.allows(t.hi) and t.lo < t.hi, k
    assert set(cls.TUNING_FIXED) <= set(hints)


def test_the_eso_bandwidth_is_searched_only_where_an_eso_is_used():
    assert "w0" in controllers.search_space(controllers.Backstepping, {"use_eso": True})
    assert "w0" not in controllers.search_space(controllers.Backstepping, {"use_eso": False})


def _seconds(unit: str) -> int:
    """The power of seconds in a declared unit ('1/s' -1, 'rad/s^2' -2, 's' 1, 'rad' 0)."""
    num, _, den = unit.partition("/")

    def power(part):
        base, _, exp = part.partition("^")
        return int(exp or 1) if base == "s" else 0

    return power(num) - power(den)


@pytest.mark.parametrize("cls", LAWS, ids=lambda c: c.__name__)
def test_a_search_range_moves_with_the_ships_time_unit_as_its_unit_says(cls):
    """Tune.time is the power of seconds of the gain's declared unit; search_space carries each
    range to a ship twice as slow (L / U twice YULONG's) by 2^time, and leaves YULONG's as declared."""
    hints = typing.get_type_hints(cls.__init__, include_extras=True)
    for k, t in cls.SEARCH.items():
        unit = range_of(hints[k]).unit
        if unit:  # the gains without a declared unit: the units table of controllers.py
            assert t.time == _seconds(unit), (k, unit)
    params = {"use_eso": True}
    assert controllers.search_space(cls, params) == controllers.search_space(cls, params, l_over_u=126.0 / 7.2)
    slow = controllers.search_space(cls, params, l_over_u=2 * controllers.SEARCH_L_OVER_U)
    for k, t in controllers.search_space(cls, params).items():
        assert (slow[k].lo, slow[k].hi) == pytest.approx((t.lo * 2**t.time, t.hi * 2**t.time), rel=1e-12), k
    assert controllers.search_space(controllers.PID, {}, l_over_u=35.0)["wn"].hi == pytest.approx(0.15)  # 0.3 rad/s / 2


@pytest.mark.slow  # over 2 s: compositions
def test_w0_below_waves_caps_the_eso_bandwidth_at_the_advisorys_limit():
    """--w0-below-waves searches w0 up to the limit above which the default job warns: an
    independent encounter frequency (omega_p + omega_p^2 U cos(chi - psi0) / g, chi - psi0 the
    waves' direction to the initial heading) over three."""
    from shipmc.assembly import validation

    cfg = api.compose([])
    psi0 = float(shipmc.assembly.build.build_loop(cfg, [0]).x0[2][0])
    wp, U = pm_peak_frequency(cfg.waves.Hs), 7.2
    we = wp - wp**2 / 9.81 * U * np.cos(np.deg2rad(cfg.waves.chi_deg) - psi0)
    limit = api.eso_bandwidth_limit(cfg)
    assert limit == pytest.approx(abs(we) / 3, rel=1e-3)
    space = tune.problem("eso_bftsm", w0_below_waves=True)[2]
    assert space["w0"].hi == limit and space["w0"].lo == controllers.Tune(0.05, 20.0).lo
    assert tune.problem("eso_bftsm")[2]["w0"].hi == 20.0 and "w0" not in tune.problem("pid", w0_below_waves=True)[2]
    for w0, warned in ((0.99 * limit, False), (1.01 * limit, True)):
        c = api.compose([f"controller.w0={w0}"])
        assert any("controller.w0" in a for a in validation.advisories(c, psi0)) == warned
    assert api.eso_bandwidth_limit(["waves=calm"]) is None
    noeso = api.compose(["controller=backstepping_noeso", "controller.w0=100"])  # an ESO it does not use
    assert not any("controller.w0" in a for a in validation.advisories(noeso, psi0))


@pytest.mark.slow  # over 2 s: the fast tier stays under a minute
def test_candidates_in_one_batch_are_the_separate_runs_bit_for_bit():
    base = ["controller=eso_bntsm", "tuning=none", "controller.anti_windup=true", "mc.runs=2", "sim.duration=30"]
    gains = [dict(c1=0.03, w0=1.0, k=1e-4), dict(c1=0.1, w0=4.0, tau=6.0, beta=0.05)]
    df = api.candidates(gains, base)
    assert df.candidate.tolist() == [0, 0, 1, 1]
    for i, g in enumerate(gains):
        ref = shipmc.simulate(base + [f"controller.{k}={v}" for k, v in g.items()])
        got = df[df.candidate == i].drop(columns="candidate").reset_index(drop=True)
        pd.testing.assert_frame_equal(got, ref, check_exact=True)


@pytest.mark.slow  # over 2 s: the fast tier stays under a minute
def test_candidates_refuse_a_gain_out_of_range_or_unknown_in_one_line():
    with pytest.raises(ConfigError, match=re.escape("controller.w0=-1.0 is out of range: allowed (0, 10000] rad/s")):
        api.candidates([dict(w0=-1.0)], ["mc.runs=1", "sim.duration=5"])
    with pytest.raises(ConfigError, match=r"controller.wn: not a parameter of EsoBftsm"):
        api.candidates([dict(wn=0.1)], ["mc.runs=1", "sim.duration=5"])


def test_objectives_count_failures_and_never_average_them():
    df = pd.DataFrame(
        dict(
            candidate=[0, 0, 1, 1],
            status=["ok", "diverged", "diverged", "diverged"],
            xte_rms_m=[1.0, np.nan, np.nan, np.nan],
            rudder_travel_deg=[5.0, np.nan, np.nan, np.nan],
        )
    )
    o = tune.objectives(df)
    assert o.n_diverged.tolist() == [1, 2]
    assert o.loc[0, "xte_rms_m"] == 1.0 and np.isnan(o.loc[1, "xte_rms_m"])


def test_the_front_is_the_feasible_trials_no_other_beats():
    rng = np.random.default_rng(3)
    df = pd.DataFrame(dict(xte_rms_m=rng.uniform(1, 5, 60), rudder_travel_deg=rng.uniform(100, 900, 60)))
    df["n_diverged"] = (rng.uniform(size=60) < 0.2).astype(int)
    df["trial"] = range(60)
    front0 = tune.pareto(df)
    df = pd.concat([df, front0.iloc[:1].assign(trial=60)], ignore_index=True)  # NSGA-II repeats a candidate
    front = tune.pareto(df)
    assert front.trial.tolist() == front0.trial.tolist()  # the repeat is not a second front point
    feas = df[df.n_diverged == 0]
    v = feas[["xte_rms_m", "rudder_travel_deg"]].to_numpy()

    def dominated(p):
        return np.any(np.all(v <= p, axis=1) & np.any(v < p, axis=1))

    assert (front.n_diverged == 0).all()
    assert not any(dominated(p) for p in front[["xte_rms_m", "rudder_travel_deg"]].to_numpy())
    rest = feas[~feas.trial.isin(front.trial) & (feas.trial != 60)]
    assert all(dominated(p) for p in rest[["xte_rms_m", "rudder_travel_deg"]].to_numpy())


def test_the_tuned_point_is_the_best_tracker_within_the_budget_that_never_failed():
    h = pd.DataFrame(
        dict(
            controller=["a"] * 4 + ["b"] * 2,
            trial=[0, 1, 2, 3, 0, 1],
            xte_rms_m=[1.0, 2.0, 3.0, 0.5, 2.0, 3.0],
            rudder_travel_deg=[500.0, 300.0, 100.0, 200.0, 600.0, 450.0],
            n_diverged=[0, 0, 0, 1, 0, 0],
        )
    )
    s = tune.select(h, budget=400.0).set_index("controller")
    assert s.loc["a", "trial"] == 1 and s.loc["a", "within_budget"]  # trial 3 is better but failed once
    assert s.loc["b", "trial"] == 1 and not s.loc["b", "within_budget"]  # none within: the least travel
    # a reversals budget as well (a calm-water setting's): trial 1 reverses too often, trial 2 does not
    h["rudder_reversals"] = [10.0, 40.0, 20.0, 5.0, 10.0, 10.0]
    s = tune.select(h, budget=400.0, reversals=30.0).set_index("controller")
    assert s.loc["a", "trial"] == 2 and s.loc["a", "within_budget"]


@pytest.mark.slow  # over 2 s: the fast tier stays under a minute
def test_the_default_takes_the_tuned_preset_and_the_paper_its_own_gains(cfg):
    for name in tune.CONTROLLERS:
        preset = yaml.safe_load((tune.PRESETS / f"{name}.yaml").read_text())
        c = cfg(f"controller={name}")
        assert {k: c.controller[k] for k in preset} == preset
        own, paper = cfg(f"controller={name}", "tuning=none").controller, cfg(f"controller={name}", "scenario=paper")
        assert all(paper.controller[k] == own[k] for k in preset)  # the paper keeps its gains
        assert any(preset[k] != own[k] for k in preset)  # and the preset is not a no-op
    sweep = yaml.safe_load(open(f"{CONF}/sweep/controllers.yaml"))
    assert sweep["hydra"]["sweeper"]["params"]["controller"].split(",") == list(tune.CONTROLLERS)


@pytest.mark.slow  # over 2 s
def test_tuning_notch_is_pid_tuned_with_the_notch_and_that_filter(cfg):
    """tuning=notch takes the filter its gains were tuned with, and gains other than the Kalman
    filter's tuning; the preset says which override it was tuned under."""
    text = (tune.ROOT / "conf/tuned/notch/pid.yaml").read_text()
    assert "# Extra overrides: wave_filter=notch" in text
    notch, kalman = cfg("controller=pid", "tuning=notch"), cfg("controller=pid")
    assert (notch.wave_filter.kind, kalman.wave_filter.kind) == ("notch", "kalman")
    preset = yaml.safe_load(text)
    assert {k: notch.controller[k] for k in preset} == preset and notch.controller.wn != kalman.controller.wn


@pytest.mark.slow  # over 2 s: ten compositions
def test_tuning_calm_is_each_controllers_calm_water_setting_and_changes_nothing_else(cfg):
    """tuning=calm gives every controller the gains tuned in calm water to the calm wear budget
    (travel and reversals), and leaves the sea to the user: the weather setting is the gains."""
    for name in tune.CONTROLLERS:
        text = (tune.ROOT / f"conf/tuned/calm/{name}.yaml").read_text()
        assert "# Extra overrides: waves=calm" in text and "at most 30 reversals per run" in text
        calm, single = cfg(f"controller={name}", "tuning=calm"), cfg(f"controller={name}")
        preset = yaml.safe_load(text)
        assert {k: calm.controller[k] for k in preset} == preset
        assert any(calm.controller[k] != single.controller[k] for k in preset)
        assert calm.waves == single.waves and calm.sensors == single.sensors and calm.autopilot == single.autopilot


def _trials(out, name):
    st = optuna.load_study(study_name=name, storage=tune.storage(out))
    done = [t for t in st.trials if t.state == optuna.trial.TrialState.COMPLETE]
    return [(t.params, t.values) for t in done]


def _trained(tmp_path, seed: int) -> pd.DataFrame:
    """Two PID trials trained on 3 replicates of ``seed``, 20 s each."""
    argv = ["--population", "2", "--generations", "1", "--runs", "3", "--train-seed", str(seed)]
    args = tune.parse_args([*argv, "--out", str(tmp_path / f"s{seed}"), "sim.duration=20"])
    args.out.mkdir()
    return tune.study("pid", args)


def test_a_trial_is_trained_on_the_runs_and_seed_it_records(tmp_path):
    a, b = _trained(tmp_path, 5), _trained(tmp_path, 6)
    gains = [tune.gains_of(r) for _, r in a.iterrows()]
    assert gains == [tune.gains_of(r) for _, r in b.iterrows()]  # the sampler's seed, not the training's
    fixed = tune.problem("pid")[3]
    for seed, trials in ((5, a), (6, b)):
        direct = api.candidates(
            gains, ["controller=pid", "tuning=none", *fixed, "mc.runs=3", f"mc.seed={seed}", "sim.duration=20"]
        )
        assert direct.groupby("candidate").size().tolist() == [3, 3]
        want = tune.objectives(direct)
        np.testing.assert_array_equal(trials[list(tune.OBJECTIVES)].to_numpy(), want[list(tune.OBJECTIVES)].to_numpy())
    assert not np.array_equal(a.xte_rms_m, b.xte_rms_m)


@pytest.mark.slow  # 32 short runs and 16 compositions, 8-17 s: the fast tier stays under a minute
def test_an_envelope_trial_is_the_mean_over_its_conditions_each_on_its_own_seed(tmp_path):
    """With --envelope a trial's objectives are the means over every condition of ``ENVELOPE``,
    condition k run directly on ``--runs / K`` replicates of ``--train-seed + k``."""
    k = len(tune.ENVELOPE)
    argv = ["--population", "2", "--generations", "1", "--runs", str(k), "--train-seed", "5", "--envelope"]
    args = tune.parse_args([*argv, "--out", str(tmp_path / "env"), "sim.duration=20"])
    args.out.mkdir()
    trials = tune.study("pid", args)
    gains = [tune.gains_of(r) for _, r in trials.iterrows()]
    fixed = tune.problem("pid")[3]
    direct = [
        api.candidates(
            gains, ["controller=pid", "tuning=none", *fixed, "sim.duration=20", *over, "mc.runs=1", f"mc.seed={5 + i}"]
        )
        for i, over in enumerate(tune.ENVELOPE.values())
    ]
    want = pd.concat(direct).groupby("candidate")[list(tune.OBJECTIVES)].mean()
    np.testing.assert_allclose(trials[list(tune.OBJECTIVES)].to_numpy(), want.to_numpy(), rtol=1e-12)
    calm = direct[list(tune.ENVELOPE).index("calm")]
    assert (calm.xte_rms_m < want.xte_rms_m.to_numpy()).all()  # the conditions differ: calm water tracks best


def test_the_tuner_refuses_replicates_given_as_overrides_and_counts_below_one(capsys):
    bad = (["mc.seed=3"], ["--runs", "0"], ["--population", "-1"], ["--budget", "-10"], ["--envelope", "--runs", "12"])
    for argv in bad:
        with pytest.raises(SystemExit) as e:
            tune.parse_args(argv)
        assert e.value.code == 2
    err = capsys.readouterr().err
    assert "--runs and --train-seed" in err and "expected a whole number >= 1" in err and "number > 0" in err
    assert "--runs 12: allowed a multiple of the 8 conditions" in err


TINY = ["--controllers", "pid", "--population", "4", "--generations", "2", "--runs", "2", "--heldout-runs", "2"]
TINY += ["--workers", "1", "sim.duration=20"]


@pytest.mark.slow
# the process dies at the second generation's first tell (all its trials asked, none told: its
# parents cached before the cut) or in the middle of its tells
@pytest.mark.parametrize("at", [5, 6])
def test_tuning_is_deterministic_and_an_interrupted_study_resumes_to_the_same_trials(tmp_path, monkeypatch, at):
    a, b = tmp_path / "a", tmp_path / "b"
    tune.main([*TINY, "--out", str(a), "--presets", str(a / "presets")])
    tells = {"n": 0}
    real = optuna.study.Study.tell

    def cut(self, *args, **kw):
        tells["n"] += 1
        if tells["n"] == at:
            raise KeyboardInterrupt
        return real(self, *args, **kw)

    monkeypatch.setattr(optuna.study.Study, "tell", cut)
    with pytest.raises(KeyboardInterrupt):
        tune.main([*TINY, "--out", str(b), "--presets", str(b / "presets")])
    monkeypatch.setattr(optuna.study.Study, "tell", real)
    assert len(_trials(b, "pid")) == at - 1
    tune.main([*TINY, "--out", str(b), "--presets", str(b / "presets")])
    assert _trials(b, "pid") == _trials(a, "pid")
    assert (a / "presets" / "pid.yaml").read_text() == (b / "presets" / "pid.yaml").read_text()
    with pytest.raises(SystemExit, match="other settings"):
        tune.main([*TINY[:-1], "sim.duration=30", "--out", str(b), "--presets", str(b / "presets")])


def test_every_tuned_preset_records_a_clean_commit_of_this_history():
    """A preset's provenance names the commit it was tuned at, from a tree without other changes
    (``tune.commit``), and that commit is in the history: the tuning can be rerun exactly."""
    import shutil
    import subprocess

    presets = sorted((tune.ROOT / "conf" / "tuned").glob("*/*.yaml"))
    assert presets
    commits = {}
    for p in presets:
        m = re.search(r"commit (\S+?),", p.read_text())
        assert m, f"{p}: no commit in its provenance"
        commits[p] = m.group(1)
    dirty = {str(p): c for p, c in commits.items() if not re.fullmatch(r"[0-9a-f]{7,40}", c)}
    assert not dirty, f"presets tuned from a changed tree or outside git: {dirty}"
    if shutil.which("git") is None or not (tune.ROOT / ".git").exists():
        pytest.skip("not a git checkout: the commits cannot be looked up")
    for p, c in commits.items():
        found = subprocess.run(["git", "-C", str(tune.ROOT), "cat-file", "-e", f"{c}^{{commit}}"], capture_output=True)
        assert found.returncode == 0, f"{p}: commit {c} is not in this history"


def test_a_tuning_composed_from_another_clones_configs_is_marked(monkeypatch, tmp_path):
    """Run from a second checkout (a git worktree) while the editable install maps shipmc.conf to
    the first, a tuning composes the first's configs: the preset's commit says so, and the test
    above then refuses it."""
    from shipmc.assembly import config

    here = tune.commit()
    monkeypatch.setattr(config, "conf_dir", lambda: str(tmp_path))
    assert tune.commit() == here + "+other-configs"


def test_a_damaged_journal_or_a_bad_setting_is_one_line_and_exit_2(tmp_path, capsys):
    (tmp_path / "optuna.journal").write_bytes(b'{"op_code": 0, "worker_id"\n\x00\xff')
    argv = ["--controllers", "pid", "--population", "2", "--generations", "1", "--runs", "1", "--heldout-runs", "1"]
    assert tune.run([*argv, "--out", str(tmp_path), "--presets", str(tmp_path / "p"), "sim.duration=5"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f"error: {tmp_path / 'optuna.journal'}: not a readable Optuna journal (JSONDecodeError); allowed: "
                   "a journal this tuner wrote, or another --out"]  # fmt: skip
    assert tune.run([*argv, "--out", str(tmp_path / "b"), "waves.Hs=-1"]) == 2
    assert "waves.Hs=-1" in capsys.readouterr().err


def test_a_second_tuning_into_the_same_folder_and_a_missing_report_are_one_line(tmp_path, capsys):
    from shipmc.storage import manifest

    argv = ["--controllers", "pid", "--population", "2", "--generations", "1", "--runs", "1", "--heldout-runs", "1"]
    with manifest.lock(tmp_path):  # as if another tuning were writing there
        assert tune.run([*argv, "--out", str(tmp_path), "--presets", str(tmp_path / "p"), "sim.duration=5"]) == 2
    assert "another shipmc is writing there" in capsys.readouterr().err
    assert tune.run(["--from-csv", "--out", str(tmp_path)]) == 2
    assert "has no trials.csv, fronts.csv, selected.csv" in capsys.readouterr().err


def test_the_search_spread_is_each_controllers_range_and_std_over_the_searches():
    from pipelines import searches

    frames = {
        s: pd.DataFrame(
            {"controller": ["a", "b"], "xte_rms_m": [4.0 + s, 5.0], "rudder_travel_deg": [300.0, 350 + 10 * s]}
        )
        for s in (0, 1, 2)
    }
    t = searches.spread(frames)
    a = t[(t.controller == "a") & (t.row == "spread")].iloc[0]
    b = t[(t.controller == "b") & (t.row == "std")].iloc[0]
    assert a.xte_rms_m == 2.0 and a.rudder_travel_deg == 0.0 and a.search_seed == 3
    assert b.xte_rms_m == 0.0 and b.rudder_travel_deg == pytest.approx(10.0)  # std of 350, 360, 370
    assert len(t[t.row == "search"]) == 6


@pytest.mark.slow
def test_the_searches_rerun_the_tuning_with_only_the_seed_changed(tmp_path):
    base, out = tmp_path / "base", tmp_path / "searches"
    quick = ["--quick", "--controllers", "pid"]
    for argv in (
        ["pipelines.tune", *quick, "--out", str(base), "--presets", str(base / "presets")],
        ["pipelines.searches", "--seeds", "3", "--base", str(base), "--out", str(out), "--", *quick],
    ):
        p = subprocess.run([sys.executable, "-m", *argv], cwd=tune.ROOT, capture_output=True, text=True, timeout=600)
        assert p.returncode == 0, p.stderr[-2000:]
    t = pd.read_csv(out / "spread.csv")
    assert set(t.search_seed[t.row == "search"]) == {0, 3}
    again = pd.read_csv(out / "seed_3" / "selected.csv")
    assert t[(t.row == "search") & (t.search_seed == 3)].xte_rms_m.iloc[0] == again.xte_rms_m.iloc[0]
    assert "seed 3" in (out / "seed_3" / "tuning.md").read_text()
    assert (out / "seed_3" / "presets" / "pid.yaml").exists()  # its presets beside it, conf/tuned/ untouched


def test_a_tuned_gain_near_a_bound_of_its_range_is_named():
    """tuning.md names a tuned gain within 5 % of its range from a bound: log-scaled where the range
    is searched so (1.2 in [1, 100] is 4 % of the way up), linear where not."""
    from pipelines import tune
    from shipmc.control.controllers import Tune

    space = {"a": Tune(1.0, 100.0), "b": Tune(1.0, 100.0), "c": Tune(0.3, 3.0, log=False), "d": Tune(1.0, 100.0)}
    assert tune.at_bounds(space, {"a": 1.2, "b": 10.0, "c": 0.4, "d": 80.0}) == ["a (lower)", "c (lower)", "d (upper)"]
    assert tune.at_bounds(space, {"a": 1.3, "b": 70.0, "c": 2.8, "d": 10.0}) == []
