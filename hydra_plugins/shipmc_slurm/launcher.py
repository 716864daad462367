"""shipmc's Slurm launcher where Hydra takes launchers from (``hydra/launcher=slurm``); the code
and its documentation are in ``shipmc.slurm``."""

from shipmc.slurm import SlurmLauncher as _Impl


class SlurmLauncher(_Impl):
    """shipmc.slurm.SlurmLauncher, registered under the hydra_plugins package."""
