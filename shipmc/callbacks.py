"""Hydra callbacks registered for every run (``conf/config.yaml``, ``hydra.callbacks``).

- :class:`SlurmCallback`: on ``hydra/launcher=slurm`` only, registers shipmc's Slurm launcher and
  checks the resource request (``shipmc.slurm``, which needs the ``[slurm]`` extra and is imported
  only then: a base install runs everything but the cluster);
- :class:`AggregateCallback`: aggregates a sweep folder when its multirun ends, and writes the
  comparison recordings when ``record.compare=true``;
- :class:`ProgressCallback`: the swept keys for the jobs' progress labels, and a sweep's
  finished-job count with its ETA.
"""

from __future__ import annotations

import importlib.util
import logging
import os

from hydra.experimental.callback import Callback
from omegaconf import DictConfig

from . import aggregation
from .comparison import compare_sweep
from .progress import SWEPT_ENV, SweepWatcher, n_jobs

log = logging.getLogger("shipmc")

#: the package that the ``[slurm]`` extra installs (Hydra's submitit launcher)
SUBMITIT_PLUGIN = "hydra_plugins.hydra_submitit_launcher"
SLURM_EXTRA_MISSING = (
    "hydra/launcher=slurm needs Hydra's submitit launcher, which is not installed: "
    'pip install "shipmc[slurm]" (or pip install -e ".[slurm]" in a clone)'
)


def slurm_installed() -> bool:
    """Whether the ``[slurm]`` extra (Hydra's submitit launcher) can be imported."""
    return importlib.util.find_spec(SUBMITIT_PLUGIN) is not None


def _is_slurm(config: DictConfig) -> bool:
    return str(config.hydra.launcher.get("_target_", "")).startswith("hydra_plugins.shipmc_slurm.")


class SlurmCallback(Callback):
    """Before a multirun on ``hydra/launcher=slurm``: ``shipmc.slurm.prepare``."""

    def on_multirun_start(self, config: DictConfig, **kwargs) -> None:
        if not _is_slurm(config):
            return
        # imported here, not above: it needs the [slurm] extra, which a base install lacks
        from . import slurm

        slurm.prepare(config)


class AggregateCallback(Callback):
    """Aggregate the sweep folder when a multirun ends (and write its comparison recordings)."""

    def on_multirun_end(self, config: DictConfig, **kwargs) -> None:
        out = aggregation.aggregate(config.hydra.sweep.dir)
        n = out["replicates"]["job"].nunique()
        log.info("aggregated %d jobs into %s", n, config.hydra.sweep.dir)
        rc = config.get("record")
        if rc is not None and rc.get("compare") and rc.replicates:
            for path in compare_sweep(config.hydra.sweep.dir, rc.replicates[0]):
                log.info("comparison recording: rerun %s", path)


class ProgressCallback(Callback):
    """A multirun's overall progress: the swept keys for the jobs' labels, and a
    :class:`~shipmc.progress.SweepWatcher` (not under the Slurm launcher, which reports the
    array's states itself)."""

    def on_multirun_start(self, config: DictConfig, **kwargs) -> None:
        hc = config.hydra
        params = dict(hc.sweeper.get("params") or {})
        task = list(hc.overrides.task)
        swept = [
            line.split("=", 1)[0].lstrip("+~")
            for line in [f"{k}={v}" for k, v in params.items()] + task
            if "," in line.split("=", 1)[1] or "(" in line.split("=", 1)[1]
        ]
        os.environ[SWEPT_ENV] = ",".join(dict.fromkeys(swept))
        if not _is_slurm(config):
            _WATCHERS.append(SweepWatcher(hc.sweep.dir, n_jobs(params, task)))
            _WATCHERS[-1].start()

    def on_multirun_end(self, config: DictConfig, **kwargs) -> None:
        while _WATCHERS:
            _WATCHERS.pop().stop()


#: the running watcher, kept out of the callback: Hydra pickles its callbacks into the launcher's
#: workers, and a thread cannot be pickled
_WATCHERS: list[SweepWatcher] = []
