"""shipmc's Slurm launcher where Hydra takes launchers from (``hydra/launcher=slurm``); the code
and its documentation are in ``shipmc.running.slurm``.  Hydra's plugin scan imports this module in every
run: without the ``[slurm]`` extra (Hydra's submitit launcher) it defines no launcher and imports
nothing that needs the extra, so a base install starts without a warning."""

from importlib.util import find_spec

if find_spec("hydra_plugins.hydra_submitit_launcher") is not None:
    from shipmc.running.slurm import SlurmLauncher as _Impl

    class SlurmLauncher(_Impl):
        """shipmc.running.slurm.SlurmLauncher, registered under the hydra_plugins package."""
