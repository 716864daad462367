"""shipmc's local launcher where Hydra takes launchers from (``hydra/launcher=local``, the
default); the code and its documentation are in ``shipmc.running.launching``."""

from shipmc.running.launching import LocalLauncher as _Impl


class LocalLauncher(_Impl):
    """shipmc.running.launching.LocalLauncher, registered under the hydra_plugins package."""
