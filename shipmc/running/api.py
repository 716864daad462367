"""Python API: the CLI's jobs from a notebook or a script, with the same validation and errors.

Overrides are the CLI's (``"waves.Hs=5"``, ``"controller=pid"``); a bad value raises
:class:`~shipmc.base.errors.ConfigError` with the CLI's one-line message.  Nothing is written to disk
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
shipmc.base.errors.ConfigError: waves.Hs=-2.0 is out of range: allowed [0, 20] m (0 = calm sea)
"""

from __future__ import annotations

import itertools
import logging
import typing
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
import pandas as pd
from omegaconf import DictConfig, OmegaConf

from shipmc.assembly import build, montecarlo, validation
from shipmc.assembly.validation import refuse_renamed
from shipmc.base.batchmath import wrap
from shipmc.base.errors import ConfigError
from shipmc.base.ranges import range_of
from shipmc.control.wavefilter import KalmanWaveFilter, heading_response
from shipmc.environment import sea
from shipmc.environment.waves import encounter_frequency
from shipmc.manoeuvring import manoeuvres, mmgfit, openloop, trials
from shipmc.plants import osaka
from shipmc.reporting import comparison
from shipmc.reporting.outputs import JobOutputs
from shipmc.running import app, cli
from shipmc.simulation.tracing import Trace

log = logging.getLogger("shipmc")


def compose(overrides: Sequence[str] = ()) -> DictConfig:
    """The composed and validated config of ``overrides`` (recording off unless a ``record=``
    override turns it on)."""
    overrides = list(overrides)
    refuse_renamed(overrides)
    if not any(o.startswith("record=") for o in overrides):
        overrides.insert(0, "record=none")
    cfg = cli.compose_or_refuse(overrides)
    try:
        app.preflight(cfg)
    except Exception as e:
        err = app.input_error(e)
        if err is None:
            raise
        raise err from None  # the CLI's one-line message, not Hydra's wrapper
    return cfg


def _config(run: Sequence[str] | DictConfig) -> DictConfig:
    """A run given as overrides, or as the config :func:`compose` returned for them."""
    return run if isinstance(run, DictConfig) else compose(run)


def simulate(run: Sequence[str] | DictConfig = (), workers: int = 1) -> pd.DataFrame:
    """Per-replicate metrics of one configuration (the rows of a job's metrics.csv); ``run`` is
    its overrides or the config :func:`compose` made of them."""
    return montecarlo.run(_config(run), workers=workers, outputs=JobOutputs())  # a record=spawn|connect viewer


def candidates(gains: Sequence[Mapping[str, float]], overrides: Sequence[str] = ()) -> pd.DataFrame:
    """Per-replicate metrics of the configured controller with each gain set of ``gains``
    (``{parameter: value}``, replacing the config's values), all on the same ``mc.runs`` replicates
    of ``mc.seed`` (common random numbers) and integrated together: each replicate of the batch
    carries its candidate's gains, so that P candidates cost about one batch of P x runs, not P
    jobs.  A replicate's numbers are those of ``simulate`` with the candidate's overrides.  The rows
    are ``simulate``'s with a ``candidate`` column (the index into ``gains``) in front.  Different
    ESO bandwidths ``w0`` need ``sim.mode=sampled`` (the discrete ESO)."""
    cfg = compose(overrides)
    params = OmegaConf.to_container(cfg.controller, resolve=True)
    cls = build.plugin_class(cfg.controller, "controller")
    params.pop("_target_")
    params.pop("_convert_", None)
    hints = typing.get_type_hints(cls.__init__, include_extras=True)
    for g in gains:
        for k, v in g.items():
            if k not in params:
                raise ConfigError(f"controller.{k}: not a parameter of {cls.__name__} (allowed {', '.join(params)})")
            r = range_of(hints.get(k))
            if r is not None and not r.allows(v):
                raise ConfigError(f"controller.{k}={v!r} is out of range: allowed {r.text()}")
    if cfg.sim.mode != "sampled" and len({g.get("w0", params.get("w0")) for g in gains}) > 1:
        raise ConfigError("candidates with different controller.w0 need sim.mode=sampled (one ESO matrix otherwise)")
    R = cfg.mc.runs
    per_batch = max(1, cfg.mc.batch // R)  # candidates integrated together
    frames = []
    for c0 in range(0, len(gains), per_batch):
        part = gains[c0 : c0 + per_batch]
        arrays = {k: np.repeat([float(g.get(k, params[k])) for g in part], R) for k in set().union(*part)}
        kept = []
        df = montecarlo.run_batch(
            cfg, np.tile(np.arange(R), len(part)), controller=cls(**{**params, **arrays}), kept=kept
        )
        for j in range(len(part)):  # each candidate's split over its own replicates
            one = slice(j * R, (j + 1) * R)
            frames.append(montecarlo.with_xte_split([df.iloc[one]], [kept[0][:, one]]))
            frames[-1].insert(0, "candidate", c0 + j)
    return pd.concat(frames, ignore_index=True)


def trace(run: Sequence[str] | DictConfig = (), replicates: Sequence[int] = (0,), every: int = 1) -> pd.DataFrame:
    """Time series of the chosen replicates, long format: one row per replicate and sample instant,
    columns ``replicate``, ``t`` [s] and the signals of ``shipmc.simulation.tracing.SIGNALS`` (SI units, rad);
    ``run`` as in :func:`simulate`."""
    cfg = _config(run)
    tr = Trace(range(len(replicates)), every=every)
    montecarlo.run_batch(cfg, list(replicates), trace=tr)
    a = tr.arrays()
    t = a.pop("t")
    frames = [
        pd.DataFrame({"replicate": rep, "t": t, **{k: v[:, j] for k, v in a.items()}})
        for j, rep in enumerate(replicates)
    ]
    return pd.concat(frames, ignore_index=True)


def ensemble(run: Sequence[str] | DictConfig = (), every_s: float = 1.0) -> tuple[pd.DataFrame, dict]:
    """Every replicate's metrics (as :func:`simulate`) and its time series on a common grid of
    ``every_s`` [s] (the sample instants nearest to it): ``(metrics, {signal: array (n_t, mc.runs)})``
    with the signals of ``shipmc.simulation.tracing.SIGNALS``, simulated once, in this process, in chunks of
    ``mc.batch`` (the same numbers whatever the chunking)."""
    cfg = _config(run)
    step = cfg.sim.Ts if cfg.sim.mode == "sampled" else cfg.sim.dt
    frames, parts, kept = [], [], []
    for idx in montecarlo.chunks(cfg.mc.runs, cfg.mc.batch, 1):
        tr = Trace(range(len(idx)), every=max(1, round(every_s / step)))
        frames.append(montecarlo.run_batch(cfg, idx, trace=tr, kept=kept))
        parts.append(tr.arrays())
    # a chunk that stopped early (its replicates all diverged or done): NaN after it, not live
    t = max((p["t"] for p in parts), key=len)
    arrays = {k: montecarlo.stack_in_time([p[k] for p in parts]) for k in parts[0] if k != "t"}
    arrays["live"] = np.nan_to_num(arrays["live"])
    return montecarlo.with_xte_split(frames, kept), {"t": t, **arrays}


def wave_filter_response(run: Sequence[str] | DictConfig = (), omegas=(0.1, 3.0), relative: bool = False) -> np.ndarray:
    """|psi_hat / psi| of the configuration's Kalman wave filter on the track's initial course, at
    the frequencies ``omegas`` [rad/s] (multiples of the peak encounter frequency there if
    ``relative``): 1 passes a heading motion to the autopilot, 0 removes it
    (``shipmc.control.wavefilter.heading_response``)."""
    cfg = _config(run)
    loop = build.build_loop(cfg, [0])
    kf = loop.wave_filter
    if not isinstance(kf, KalmanWaveFilter):
        raise ConfigError(f"wave_filter.kind={cfg.wave_filter.kind}: a response needs wave_filter=kalman")
    beta = float(wrap(np.deg2rad(cfg.waves.chi_deg) - loop.x0[2][0]))
    design = 0 if kf.grid is None else int(kf.design_at(beta))
    omegas = np.asarray(omegas, float)
    if relative:
        omegas = omegas * abs(float(encounter_frequency(build.make_sea(cfg.waves).omega_p, loop.ship.U, beta)))
    return heading_response(kf, omegas, cfg.sim.Ts, design)


def eso_bandwidth_limit(run: Sequence[str] | DictConfig = ()) -> float | None:
    """The highest ESO bandwidth ``controller.w0`` [rad/s] that leaves the configuration's waves to
    its wave filter: a third of the physical sea's peak encounter frequency on the track's initial
    course (``shipmc.assembly.validation.eso_bandwidth_limit``); None on any other sea."""
    cfg = _config(run)
    return validation.eso_bandwidth_limit(cfg, build.initial_heading(cfg))


def expected_loads(run: Sequence[str] | DictConfig = (), chi_deg: float | None = None) -> dict:
    """What the configuration's sea does on average to its ship, waves at ``chi_deg`` [deg] to the
    heading (None: ``waves.chi_deg``), from the spectrum on a fine grid (no simulation,
    ``shipmc.environment.sea.HullSea.expected_loads``, so a sea through the hull of that plug-in): ``psi_w_std``
    [rad] of the WF yaw, mean yaw drift ``w`` [rad/s^2] and its share of the rudder's authority
    ``w_over_authority`` [-], mean sway drift ``v`` [m/s]."""
    cfg = _config(run)
    ship = build.make_ship(cfg.ship)
    beta = np.deg2rad(cfg.waves.chi_deg if chi_deg is None else chi_deg)
    model = build.make_sea_model(cfg.waves)
    if not isinstance(model, sea.HullSea):
        raise ConfigError("expected_loads: waves.sea is not the hull's sea (waves=physical, waves/sea=hull)")
    e = model.expected_loads(build.make_sea(cfg.waves), ship, float(beta))
    return {**e, "w_over_authority": e["w"] / (ship.b * ship.delta_max)}


def sweep(params: Mapping[str, Sequence], overrides: Sequence[str] = (), workers: int = 1) -> pd.DataFrame:
    """Every combination of ``params`` ({key: values}, e.g. ``{"controller": ["pid", "eso_bftsm"]}``)
    on common random numbers: the per-replicate metrics with one column per swept key, as in a
    sweep's replicates.csv.  ``shipmc.reporting.aggregation.cell_summary(df, list(params))`` summarises it."""
    keys = list(params)
    cells = list(itertools.product(*(params[k] for k in keys)))
    cfgs = [compose([*overrides, *(f"{k}={v}" for k, v in zip(keys, values, strict=True))]) for values in cells]
    frames = []
    for values, cfg in zip(cells, cfgs, strict=True):
        df = simulate(cfg, workers=workers)
        for k, v in reversed(list(zip(keys, values, strict=True))):
            df.insert(0, k, v)
        frames.append(df)
    out = pd.concat(frames, ignore_index=True)
    out.attrs["swept"] = keys
    return out


def compare(runs: Mapping[str, Sequence[str]], path, replicate: int = 0) -> Path:
    """One Rerun recording of replicate ``replicate`` of each run (``{key: overrides}``, e.g. one
    per controller, otherwise alike: common random numbers), written to ``path``
    (``shipmc.reporting.comparison``); returns the path."""
    return comparison.compare({k: compose(v) for k, v in runs.items()}, path, replicate=replicate)


def read_trial(path) -> trials.Trial:
    """A measured trial from a CSV in shipmc's trial format or FRT-DS-ESSO's (``shipmc.manoeuvring.trials``);
    a file that is neither raises :class:`ConfigError` naming the file and what is missing."""
    return trials.read(path)


def replay(
    trial, run: Sequence[str] | DictConfig = (), start: int | None = None, servo: bool = False, wind: bool = True
) -> pd.DataFrame:
    """The trial's measured rudder (and propeller rate, on a plant with a propeller) through the
    truth plant of ``run``'s ship (overrides such as ``["ship=esso_osaka", "ship.model=clarke"]``,
    or a composed config), open loop from the measured state at sample ``start`` (default 2 s
    before the execute), the rudder as it was (``servo``: as an order to the ship's servo); with
    ``wind`` and a record with wind, a 3-DOF plant feels the measured wind on the ship's windage
    (``ship.A_L``, ``A_F``, ``x_AL``, ``windage``: Blendermann's loads, ``shipmc.environment.windload``).
    ``trial``: a path or a :func:`read_trial` result.  Returns the simulated samples (t [s], x, y
    [m], psi [rad], r [rad/s], delta [rad], u, v [m/s]) with ``attrs["comparison"]``: measured
    against simulated (``shipmc.manoeuvring.openloop.compare``: RMS errors and the trial's indices), and
    ``attrs["filled_in"]``: what the replay took from the config, not the record (each also a
    warning on the ``shipmc`` logger; ``shipmc.manoeuvring.openloop.filled_in``)."""
    tr = trial if isinstance(trial, trials.Trial) else trials.read(trial)
    cfg = _config(run)
    i0 = openloop.replay_start(tr) if start is None else start
    windage = build.windage(cfg.ship) if wind else None
    truth = build.make_truth(cfg.ship)
    said = openloop.filled_in(truth, tr, i0)
    for line in said:
        log.warning("replay of %s: %s", tr.name, line)
    sim = openloop.replay(truth, tr, start=i0, servo=servo, windage=windage)
    out = pd.DataFrame({k: sim[k][:, 0] for k in ("t", "x", "y", "psi", "r", "delta", "u", "v")})
    out.attrs["comparison"] = openloop.compare(tr, sim, i0)
    out.attrs["filled_in"] = said
    return out


def fit_mmg(records, run: Sequence[str] | DictConfig = (), names=mmgfit.FREE, bounds=None, wind: bool = True) -> dict:
    """The MMG coefficients ``names`` of ``run``'s ship fitted to measured trials (``records``:
    paths or :func:`read_trial` results; ``shipmc.manoeuvring.mmgfit``: least squares on their open-loop
    replays' heading and drift angle), from the ship's set without its ``ship.mmg_fit``, within
    ``bounds`` ({name: (lo, hi)}; default: the authors' search bounds in its ``mmg_data`` files),
    each replay feeling the measured wind where ``wind``.  Returns ``mmgfit.fit``'s dict (the
    values, the objective before and after, ``at_bound``)."""
    recs = [r if isinstance(r, trials.Trial) else trials.read(r) for r in records]
    c = OmegaConf.create(OmegaConf.to_container(_config(run).ship) | {"model": "mmg", "mmg_fit": None})
    if bounds is None:
        folder = build.mmg_folder(c)
        if folder is None:
            msg = f"bounds: ship={c.name} has no mmg_data files to read them from; allowed: {{name: (lo, hi)}}"
            raise ConfigError(msg)
        bounds = osaka.bounds(folder, names)
    windage = build.windage(c) if wind else None
    return mmgfit.fit(build.make_ship(c), build.mmg_params(c), recs, dict(bounds), windage)


def identify(trial, length: float, cubic: bool = False, scheduled: bool = False, bounds=None) -> dict:
    """Nomoto's K, T (Norrbin's cubic too if ``cubic``) fitted to a trial's rudder, heading and yaw
    rate from 2 s before its execute (``shipmc.manoeuvring.manoeuvres.fit_nomoto``: unbounded in the damping,
    so that a course-unstable ship is found, ``at_bound`` naming any bound that holds); ``length``
    [m] the ship's L for the non-dimensional K' = K L/U, T' = T U/L (reported with the trial's mean
    speed U); ``scheduled``: the model scaled with the trial's measured speed at every step."""
    tr = trial if isinstance(trial, trials.Trial) else trials.read(trial)
    w = tr.window(openloop.replay_start(tr), tr.end)
    U = np.hypot(w.u, w.v)
    Um = float(U.mean())
    kw = {"U": U, "L": length} if scheduled else {}
    f = manoeuvres.fit_nomoto(w.t - w.t[0], w.delta, w.psi, w.r, 1.5 * Um / length, length / Um, cubic, bounds, **kw)
    return f | {"U": Um, "K_nd": f["K"] * length / Um, "T_nd": f["T"] * Um / length}
