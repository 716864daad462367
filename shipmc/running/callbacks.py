"""Hydra callbacks registered for every run (``conf/config.yaml``, ``hydra.callbacks``).

- :class:`SlurmCallback`: on ``hydra/launcher=slurm`` only, registers shipmc's Slurm launcher and
  checks the resource request (``shipmc.running.slurm``, which needs the ``[slurm]`` extra and is imported
  only then: a base install runs everything but the cluster);
- :class:`AggregateCallback`: aggregates a sweep folder when its multirun ends, and writes the
  comparison recordings when ``record.compare=true``;
- :class:`ProgressCallback`: the swept keys for the jobs' progress labels, and a sweep's
  finished-job count with its ETA.
"""

from __future__ import annotations

import atexit
import contextlib
import importlib.util
import logging
import os
import signal
import sys
import threading
import traceback
from pathlib import Path

from hydra.experimental.callback import Callback
from omegaconf import DictConfig

from shipmc.assembly.progress import SWEPT_ENV, SweepWatcher, n_jobs
from shipmc.base.errors import ConfigError, raise_interrupted
from shipmc.reporting import aggregation
from shipmc.reporting.comparison import compare_sweep
from shipmc.storage import manifest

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
    """Before a multirun on ``hydra/launcher=slurm``: ``shipmc.running.slurm.prepare``."""

    def on_multirun_start(self, config: DictConfig, **kwargs) -> None:
        if not _is_slurm(config):
            return
        # imported here, not above: it needs the [slurm] extra, which a base install lacks
        from shipmc.running import slurm

        slurm.prepare(config)


class LocalCallback(Callback):
    """Before a multirun on ``hydra/launcher=local`` (the default): register shipmc's local
    launcher with Hydra, whose plugin scan does not see an editable install."""

    def on_multirun_start(self, config: DictConfig, **kwargs) -> None:
        if str(config.hydra.launcher.get("_target_", "")).startswith("hydra_plugins.shipmc_local."):
            from hydra.core.plugins import Plugins

            from hydra_plugins.shipmc_local.launcher import LocalLauncher

            Plugins.instance().register(LocalLauncher)


class AggregateCallback(Callback):
    """Hold the sweep folder's lock for the whole multirun, and aggregate the folder when the
    multirun ends (and write its comparison recordings).

    The lock (``shipmc.storage.manifest.lock``, as a job holds on its own folder) refuses a second sweep
    into a folder while a first one writes there, in one line and exit 2, before Hydra writes
    anything into it. Hydra turns a callback's exception into a warning and exits 0: a failed aggregate is reported
    here instead, in one line with the command that finishes it, and exits 1 (130 or 143 when
    interrupted). The jobs' results are kept either way."""

    def on_multirun_start(self, config: DictConfig, **kwargs) -> None:
        held = contextlib.ExitStack()
        try:
            held.enter_context(manifest.lock(Path(config.hydra.sweep.dir)))
        except ConfigError as e:
            print(f"error: {e}", file=sys.stderr)
            raise SystemExit(2) from None
        atexit.register(held.close)  # also when the launcher ends the multirun with SystemExit
        _LOCKS.append(held)
        SWEEP_DIRS.append(str(config.hydra.sweep.dir))

    def on_multirun_end(self, config: DictConfig, **kwargs) -> None:
        try:
            self._aggregate(config)
        finally:
            while _LOCKS:
                _LOCKS.pop().close()

    def _aggregate(self, config: DictConfig) -> None:
        sweep_dir = config.hydra.sweep.dir
        finish = f"the jobs' results are kept; finish with: python -m pipelines.aggregate {sweep_dir}"
        if threading.current_thread() is threading.main_thread():
            signal.signal(signal.SIGTERM, raise_interrupted)  # a scheduler's stop, as during a job
        try:
            out = aggregation.aggregate(sweep_dir)
            log.info("aggregated %d jobs into %s", out["replicates"]["job"].nunique(), sweep_dir)
            rc = config.get("record")
            if rc is not None and rc.get("compare") and rc.replicates:
                for path in compare_sweep(sweep_dir, rc.replicates[0]):
                    log.info("comparison recording: rerun %s", path)
        except KeyboardInterrupt as e:
            signum = getattr(e, "signum", signal.SIGINT)
            print(
                f"interrupted ({signal.Signals(signum).name}) while aggregating {sweep_dir}: {finish}", file=sys.stderr
            )
            raise SystemExit(128 + signum) from None
        except FileNotFoundError as e:  # no job finished: each failed job said why
            print(f"error: {e}", file=sys.stderr)
            raise SystemExit(1) from None
        except OSError as e:
            where = e.filename or sweep_dir
            print(
                f"error: cannot write the sweep's tables into {sweep_dir}: {e.strerror or e} ({where}); {finish}",
                file=sys.stderr,
            )
            raise SystemExit(1) from None
        except Exception:
            traceback.print_exc()  # a bug: the whole traceback helps
            print(f"error: the aggregate of {sweep_dir} failed (traceback above); {finish}", file=sys.stderr)
            raise SystemExit(1) from None


class ProgressCallback(Callback):
    """A multirun's overall progress: the swept keys for the jobs' labels, and a
    :class:`~shipmc.assembly.progress.SweepWatcher` (not under the Slurm launcher, which reports the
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


#: the sweep folder's lock and the running watcher, kept out of the callbacks: Hydra pickles its
#: callbacks into the launcher's workers, and neither an open file nor a thread can be pickled
_LOCKS: list[contextlib.ExitStack] = []
#: the folder of each multirun this process started (the command line names it when interrupted)
SWEEP_DIRS: list[str] = []
_WATCHERS: list[SweepWatcher] = []
