"""Small helpers shared by test modules."""
from conftest import make_cfg


def cfg_waves(spectrum: str):
    return make_cfg(f"waves/spectrum={spectrum}", "waves.Hs=4")
