"""Python API: the CLI's jobs from a notebook or a script, with the same validation and errors.

Overrides are the CLI's (``"waves.Hs=5"``, ``"controller=pid"``); a bad value raises
:class:`~shipmc.errors.ConfigError` with the CLI's one-line message.  Nothing is written to disk
and nothing is recorded unless asked.

>>> import shipmc
>>> df = shipmc.simulate(["mc.runs=4", "sim.duration=60"])
>>> len(df), sorted(set(df.status))
(4, ['ok'])
>>> tr = shipmc.trace(["sim.duration=20"], replicates=[0, 1])
>>> tr.columns[:5].tolist()
['replicate', 't', 'x', 'y', 'psi']
>>> sw = shipmc.sweep({"waves.Hs": [1, 3]}, ["mc.runs=2", "sim.duration=20"])
>>> sw.groupby("waves.Hs").size().to_dict()
{1: 2, 3: 2}
>>> shipmc.simulate(["waves.Hs=-2"])
Traceback (most recent call last):
...
shipmc.errors.ConfigError: waves.Hs=-2.0 is out of range: allowed a finite value >= 0 m (0 = calm sea)
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping, Sequence
from pathlib import Path

import pandas as pd
from omegaconf import DictConfig

from . import app, cli, comparison, montecarlo
from .trace import Trace
from .validation import refuse_renamed


def compose(overrides: Sequence[str] = ()) -> DictConfig:
    """The composed and validated config of ``overrides`` (recording off unless a ``record=``
    override turns it on)."""
    overrides = list(overrides)
    refuse_renamed(overrides)
    if not any(o.startswith("record=") for o in overrides):
        overrides.insert(0, "record=none")
    cfg = cli.compose(overrides)
    try:
        app.preflight(cfg)
    except Exception as e:
        err = app.input_error(e)
        if err is None:
            raise
        raise err from None  # the CLI's one-line message, not Hydra's wrapper
    return cfg


def simulate(overrides: Sequence[str] = (), workers: int = 1) -> pd.DataFrame:
    """Per-replicate metrics of one configuration (the rows of a job's metrics.csv)."""
    return montecarlo.run(compose(overrides), workers=workers)


def trace(overrides: Sequence[str] = (), replicates: Sequence[int] = (0,), every: int = 1) -> pd.DataFrame:
    """Time series of the chosen replicates, long format: one row per replicate and sample instant,
    columns ``replicate``, ``t`` [s] and the signals of ``shipmc.trace.SIGNALS`` (SI units, rad)."""
    cfg = compose(overrides)
    tr = Trace(range(len(replicates)), every=every)
    montecarlo.run_batch(cfg, list(replicates), trace=tr)
    a = tr.arrays()
    t = a.pop("t")
    frames = [
        pd.DataFrame({"replicate": rep, "t": t, **{k: v[:, j] for k, v in a.items()}})
        for j, rep in enumerate(replicates)
    ]
    return pd.concat(frames, ignore_index=True)


def sweep(params: Mapping[str, Sequence], overrides: Sequence[str] = (), workers: int = 1) -> pd.DataFrame:
    """Every combination of ``params`` ({key: values}, e.g. ``{"controller": ["pid", "eso_bftsm"]}``)
    on common random numbers: the per-replicate metrics with one column per swept key, as in a
    sweep's replicates.csv.  ``shipmc.aggregation.cell_summary(df, list(params))`` summarises it."""
    keys = list(params)
    cells = list(itertools.product(*(params[k] for k in keys)))
    cfgs = [compose([*overrides, *(f"{k}={v}" for k, v in zip(keys, values, strict=True))]) for values in cells]
    frames = []
    for values, cfg in zip(cells, cfgs, strict=True):
        df = montecarlo.run(cfg, workers=workers)
        for k, v in reversed(list(zip(keys, values, strict=True))):
            df.insert(0, k, v)
        frames.append(df)
    out = pd.concat(frames, ignore_index=True)
    out.attrs["swept"] = keys
    return out


def compare(runs: Mapping[str, Sequence[str]], path, replicate: int = 0) -> Path:
    """One Rerun recording of replicate ``replicate`` of each run (``{key: overrides}``, e.g. one
    per controller, otherwise alike: common random numbers), written to ``path``
    (``shipmc.comparison``); returns the path."""
    return comparison.compare({k: compose(v) for k, v in runs.items()}, path, replicate=replicate)
