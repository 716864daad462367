import os

# one BLAS thread per test process: xdist runs a process per core, and OpenBLAS's threads spin on
# the tiny matrices of a preflight (the Kalman filter's designs), so that two processes with two
# threads each took twice the CPU (the range-extremes test: 173 s beside another such test, 28 s alone);
# set before numpy loads, inherited by the jobs the tests start
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir

from shipmc.running import app  # noqa: F401  (registers the structured configs)

CONF = str(Path(__file__).resolve().parents[1] / "conf")


def make_cfg(*overrides):
    with initialize_config_dir(config_dir=CONF, version_base="1.3"):
        return compose(config_name="config", overrides=list(overrides))


@pytest.fixture
def cfg():
    return make_cfg
