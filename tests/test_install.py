"""A base install (no extras) runs everything but the cluster.

The test environment has the ``[test]`` extra, which brings Hydra's submitit launcher; a fresh
``pip install -e .`` does not.  Each test here starts a Python in which the extra's modules cannot
be imported (``None`` in ``sys.modules`` is how Python marks a module as unimportable) and checks
what a new user sees.  ``.ci/run`` also runs the README's commands in real fresh venvs.
"""

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

WITHOUT_SLURM_EXTRA = """
import sys
sys.modules["hydra_plugins.hydra_submitit_launcher"] = None
sys.modules["submitit"] = None
"""


def _python(code: str, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-c", WITHOUT_SLURM_EXTRA + code], cwd=cwd, capture_output=True, text=True, timeout=300
    )


@pytest.mark.slow  # over 2 s: the fast tier stays under a minute
def test_default_job_runs_without_the_slurm_extra(tmp_path):
    out = tmp_path / "run"
    p = _python(
        "from shipmc.running.cli import cli\n"
        f"sys.argv = ['shipmc', 'debug=default', 'record=none', 'hydra.run.dir={out}']\ncli()",
        ROOT,
    )
    assert p.returncode == 0, p.stderr
    assert (out / "metrics.csv").exists() and (out / "summary.csv").exists()
    assert "Error" not in p.stderr and "Warning" not in p.stderr, p.stderr


@pytest.mark.slow  # the fast tier keeps the default job's check
def test_api_runs_without_the_slurm_extra_and_without_warnings(tmp_path):
    p = _python("import shipmc\nprint(len(shipmc.simulate(['debug=default', 'record=none'])))", tmp_path)
    assert p.returncode == 0, p.stderr
    assert p.stdout.split()[-1] == "2"
    assert "Warning" not in p.stderr and "Error importing" not in p.stderr, p.stderr


@pytest.mark.slow
def test_slurm_launcher_without_the_extra_is_one_line_naming_it(tmp_path):
    p = _python(
        "from shipmc.running.cli import cli\n"
        f"sys.argv = ['shipmc', '+sweep=waves', 'hydra/launcher=slurm', 'hydra.sweep.dir={tmp_path / 's'}']\ncli()",
        ROOT,
    )
    assert p.returncode == 2
    assert p.stderr.strip().splitlines() == [
        "error: hydra/launcher=slurm needs Hydra's submitit launcher, which is not installed: "
        'pip install "shipmc[slurm]" (or pip install -e ".[slurm]" in a clone)'
    ]
    assert not (tmp_path / "s").exists()
