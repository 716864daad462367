from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir

from shipmc import app  # noqa: F401  (registers the structured configs)

CONF = str(Path(__file__).resolve().parents[1] / "conf")


def make_cfg(*overrides):
    with initialize_config_dir(config_dir=CONF, version_base="1.3"):
        return compose(config_name="config", overrides=list(overrides))


@pytest.fixture
def cfg():
    return make_cfg
