"""The Python API, the plug-in contracts, the errors, the packaging and the command line."""

import doctest
import os
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest

import shipmc
from shipmc.assembly import montecarlo
from shipmc.base.errors import ConfigError
from shipmc.running import api

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.slow  # fast tier under a minute; runs in the full suite
def test_the_api_docstring_examples_run():
    r = doctest.testmod(api, optionflags=doctest.ELLIPSIS)
    assert r.attempted >= 6 and r.failed == 0


@pytest.mark.slow  # 3 s: the fast tier stays under a minute
def test_api_metrics_equal_the_job_metrics(cfg):
    df = shipmc.simulate(["mc.runs=3", "sim.duration=50"])
    ref = montecarlo.run(cfg("mc.runs=3", "sim.duration=50", "record=none"))
    assert df.equals(ref)


@pytest.mark.slow  # 2 s: the fast tier stays under a minute
def test_trace_is_the_simulated_path():
    tr = shipmc.trace(["sim.duration=30", "metrics.run_in=10"], replicates=[2])
    m = shipmc.simulate(["sim.duration=30", "metrics.run_in=10", "mc.runs=3"])
    assert set(tr.replicate) == {2} and tr.t.iloc[-1] == pytest.approx(30.0)
    dy = tr.dy.to_numpy()[tr.t.to_numpy() >= 10]  # the scored window
    assert np.sqrt(np.mean(dy * dy)) == pytest.approx(m.xte_rms_m[2], rel=1e-12)


@pytest.mark.parametrize(
    "override, says",
    [
        ("waves.Hs=-2", "waves.Hs=-2.0 is out of range"),
        ("sim.dt_s=0.2", "renamed sim.dt"),
        ("sim.mode=sampled sim.Ts=0.05", "sim.Ts=0.05"),
        ("track=circle track.radius=-1", "radius"),
        ("sim.mode=fast", "sim.mode='fast' is out of range: allowed continuous, sampled"),
        ("sim.dtt=0.1", "sim.dtt: no such key; did you mean sim.dt"),
    ],
)
def test_the_api_refuses_what_the_cli_refuses(override, says):
    with pytest.raises(ConfigError, match=says):
        shipmc.simulate(override.split())


class NoInit:
    """A controller that forgot init()."""

    n_states, uses_eso = 0, False

    def bind(self, ship):
        return self

    def __call__(self, sig, states):
        return 0 * sig.e1, states, {}


class NoBandwidth(NoInit):
    uses_eso = True

    def init(self, sig):
        return np.zeros((0, sig.e1.size))


class WrongShape(NoInit):
    n_states = 1

    def init(self, sig):
        return np.zeros(sig.e1.size)


@pytest.mark.parametrize(
    "cls, says",
    [
        ("NoInit", r"controller test_api.NoInit: missing init \(the Controller contract"),
        ("NoBandwidth", "uses_eso is set but there is no numeric w0"),
        ("WrongShape", r"init\(\) returned states of shape \(3,\), expected \(n_states, N\) = \(1, 3\)"),
    ],
)
def test_a_plugin_that_breaks_its_contract_is_named(cls, says):
    # test_api is importable as pytest imports it: its folder is on sys.path (rootdir, no package)
    with pytest.raises(ConfigError, match=says):
        shipmc.simulate(["~controller", f"+controller={{_target_:test_api.{cls}}}", "mc.runs=3"])


def cli(*args, cwd=ROOT, env=None):
    return subprocess.run(
        [sys.executable, "-m", "shipmc", *args], cwd=cwd, capture_output=True, text=True, timeout=120, env=env
    )


@pytest.mark.slow
def test_a_bug_in_a_user_plugin_shows_its_traceback(tmp_path):
    (tmp_path / "buggy.py").write_text(
        "import numpy as np\n"
        "class Buggy:\n"
        "    n_states, uses_eso = 0, False\n"
        "    def bind(self, ship): return self\n"
        "    def init(self, sig): return np.zeros((0, sig.e1.size))\n"
        "    def __call__(self, sig, states):\n"
        "        return np.dot(np.ones(5), sig.e1), states, {}  # a shape bug: ValueError\n"
    )
    env = {**os.environ, "PYTHONPATH": str(tmp_path)}
    p = cli("~controller", "+controller={_target_:buggy.Buggy}", "mc.runs=2", f"hydra.run.dir={tmp_path}/run", env=env)
    assert p.returncode == 1
    assert "Traceback" in p.stderr and "buggy.py" in p.stderr and "not aligned" in p.stderr
    assert "\nerror: " not in p.stderr


@pytest.mark.slow
def test_a_plugin_whose_initial_states_break_the_contract_is_refused_before_recording(tmp_path):
    # preflight builds no loop: the batches refuse it as they are built, in two workers here, before
    # any recording opens (record=save is the default), in one line with exit 2
    (tmp_path / "wrong.py").write_text(
        "import numpy as np\n"
        "class Wrong:\n"
        "    n_states, uses_eso = 1, False\n"
        "    def bind(self, ship): return self\n"
        "    def init(self, sig): return np.zeros(sig.e1.size)  # (N,), not (1, N)\n"
        "    def __call__(self, sig, states): return 0 * sig.e1, states, {}\n"
    )
    env = {**os.environ, "PYTHONPATH": str(tmp_path)}
    run = tmp_path / "run"
    p = cli("~controller", "+controller={_target_:wrong.Wrong}", "mc.runs=4", "mc.batch=2", "mc.workers=2",
            f"hydra.run.dir={run}", env=env)  # fmt: skip
    assert p.returncode == 2, p.stderr
    assert "expected (n_states, N) = (1, 2)" in p.stderr and "Traceback" not in p.stderr
    assert not list(run.glob("*.rrd")) and not (run / "metrics.csv").exists()


def test_preflight_builds_no_loop(monkeypatch):
    from shipmc.assembly import build
    from shipmc.running import app

    cfg = shipmc.compose([])

    def refuse(*a, **k):
        raise AssertionError("preflight built a loop")

    monkeypatch.setattr(build, "build_loop", refuse)
    app.preflight(cfg)


@pytest.mark.slow
def test_help_names_groups_presets_and_outputs():
    p = cli("--help")
    assert p.returncode == 0
    for word in ("controller", "eso_bftsm_robust", "sweep", "experiment", "debug", "metrics.csv", "results/runs"):
        assert word in p.stdout
    assert "schema" not in p.stdout


@pytest.mark.slow
def test_shell_completion_completes_groups():
    p = subprocess.run(
        [sys.executable, "-m", "shipmc", "-sc", "query=bash"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
        env={**os.environ, "COMP_LINE": "shipmc contr"},
    )
    assert p.returncode == 0 and "controller=" in p.stdout


@pytest.mark.slow
def test_the_wheel_carries_its_configs_and_runs_outside_the_repository(tmp_path):
    """Build the wheel, then use only its contents from another folder: configs found as
    pkg://shipmc.conf, the console script's entry point declared, the API and the CLI run."""
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(tmp_path), str(ROOT)],
        check=True,
        capture_output=True,
        timeout=300,
    )
    wheel = next(tmp_path.glob("shipmc-*.whl"))
    z = zipfile.ZipFile(wheel)
    names = set(z.namelist())
    assert {
        "shipmc/conf/config.yaml",
        "shipmc/conf/controller/eso_bftsm.yaml",
        "shipmc/conf/track/example_route.csv",
        "shipmc/data/mss/s175.mat",  # the default sea's hull data, with its licence notice
        "shipmc/data/mss/LICENSE",
        "hydra_plugins/shipmc_local/launcher.py",  # the default launcher, where Hydra takes launchers from
    } <= names
    ep = next(n for n in names if n.endswith("entry_points.txt"))
    assert "shipmc = shipmc.__main__:main" in z.read(ep).decode()
    site = tmp_path / "site"
    z.extractall(site)
    work = tmp_path / "elsewhere"
    work.mkdir()
    env = {**os.environ, "PYTHONPATH": str(site)}
    script = (
        f"import shipmc; assert shipmc.__file__.startswith({str(site)!r}); "
        "df = shipmc.simulate(['mc.runs=2', 'sim.duration=20', 'track=route_csv']); "
        "print(len(df), df.status.tolist())"
    )
    p = subprocess.run([sys.executable, "-c", script], cwd=work, env=env, capture_output=True, text=True, timeout=120)
    assert p.returncode == 0 and "2 ['ok', 'ok']" in p.stdout, p.stderr[-2000:]
    p = cli("debug=default", "hydra.run.dir=run", cwd=work, env=env)
    assert p.returncode == 0 and (work / "run" / "metrics.csv").exists(), p.stderr[-2000:]


def test_the_package_names_are_the_api_whatever_was_imported_first():
    """The package loads its API lazily: no submodule may shadow an API name (a module
    ``shipmc/trace.py`` once made ``shipmc.trace`` a module once something had imported it)."""
    import importlib
    import pkgutil

    import shipmc
    from shipmc.running import api

    for m in pkgutil.iter_modules(shipmc.__path__):
        if m.name not in ("__main__", "slurm"):
            importlib.import_module(f"shipmc.{m.name}")
    for name in shipmc.__all__[1:]:
        assert getattr(shipmc, name) is getattr(api, name), name


def test_an_ensemble_is_the_same_whatever_the_batch():
    import numpy as np
    import pandas as pd

    from shipmc.running import api

    a = api.ensemble(["mc.runs=5", "sim.duration=30", "mc.batch=2"])
    b = api.ensemble(["mc.runs=5", "sim.duration=30", "mc.batch=64"])
    pd.testing.assert_frame_equal(a[0], b[0], check_exact=True)
    assert a[1]["dy"].shape == (31, 5) and all(np.array_equal(a[1][k], b[1][k], equal_nan=True) for k in a[1])
