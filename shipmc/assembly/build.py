"""Building a batch of replicates from a config: the ship, its truth plant, the sea, the track,
guidance, controller, sensors and wave filter, and the initial states.

Common random numbers: replicate i draws from its own generators seeded by
SeedSequence([seed, i, stream]) with one stream per purpose (waves, model perturbation, initial
offsets, wind, sensors).  Replicate i therefore sees the same sea, the same perturbed ship and the
same start whatever the controller, the number of runs, the chunking or the number of workers, and
adding a new random feature (a new stream) changes none of the existing draws.
"""

from __future__ import annotations

import importlib
import inspect
from dataclasses import replace
from pathlib import Path

import numpy as np
from hydra.errors import InstantiationException
from hydra.utils import instantiate
from omegaconf import DictConfig, ListConfig, OmegaConf

from shipmc.base import contracts
from shipmc.base.batchmath import wrap
from shipmc.base.errors import ConfigError
from shipmc.control.navigation import PositionFilter, VelocityAidedFilter
from shipmc.control.sensors import Sensors, SensorSpec
from shipmc.control.wavefilter import KalmanWaveFilter, NotchWaveFilter
from shipmc.environment import windload
from shipmc.environment.waves import (
    ITTC,
    Jonswap,
    PiersonMoskowitz,
    Realisation,
    SeaState,
    YawForcing,
    encounter_frequency,
    realise,
    yaw_forcing,
)
from shipmc.environment.wind import Wind, combine, gusts, wind_forcing
from shipmc.manoeuvring.trials import data_dir
from shipmc.plants import osaka
from shipmc.plants.clarke import ClarkeLinear, DriftSway
from shipmc.plants.mmg import MMG, MMGParams
from shipmc.plants.propulsion import Propulsion
from shipmc.plants.vessel import Ship, Truth, ship_from_table
from shipmc.simulation.integrator import Settings
from shipmc.simulation.loop import ClosedLoop, Loop
from shipmc.simulation.metrics import MetricSettings, run_in, steady_after

SPECTRA = {"pm": PiersonMoskowitz, "jonswap": Jonswap, "ittc": ITTC}
SCHEDULE_POINTS = 24  #: relative wave directions of the scheduled wave filter's designs (15 deg apart)

STREAM_WAVES, STREAM_PLANT, STREAM_INIT, STREAM_WIND, STREAM_SENSORS, STREAM_GNSS = 0, 1, 2, 3, 4, 5
STREAM_GNSS_VELOCITY, STREAM_HEADING = 6, 7


def rngs(seed: int, indices, stream: int):
    """One Generator per replicate: the same streams as np.random.default_rng([seed, i, stream]),
    built directly (10 us each instead of default_rng's 16 us, its argument checks)."""
    ss, gen, pcg = np.random.SeedSequence, np.random.Generator, np.random.PCG64
    return [gen(pcg(ss([seed, int(i), stream]))) for i in indices]


def locate(path: str):
    """The object a dotted ``_target_`` names, by importing its module (no call)."""
    parts = str(path).split(".")
    for i in range(len(parts) - 1, 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:i]))
        except ImportError:
            continue
        for name in parts[i:]:
            obj = getattr(obj, name, None)
        if obj is not None:
            return obj
    return None


def plugin_class(c, kind: str):
    """The class the plug-in node ``c`` of ``kind`` (a ``contracts.KINDS`` key) names, checked before anything
    is called: its ``_target_`` is a class (a function such as ``builtins.open`` is refused) that defines the
    methods of its kind's Protocol, and no ``_target_`` is nested in its parameters (never called)."""
    target = c.get("_target_") if isinstance(c, DictConfig | dict) else None
    cls = locate(target) if target else None
    if not inspect.isclass(cls):
        what = "no _target_" if not target else f"_target_={target} is not an importable class"
        raise ConfigError(
            f"{kind}: {what}; allowed: a class meeting the shipmc.base.contracts "
            f"{contracts.KINDS[kind].__name__} contract"
        )
    proto = contracts.protocol_of(cls, kind)
    missing = sorted(m for m in contracts.methods(proto) if not callable(getattr(cls, m, None)))
    if missing:
        raise ConfigError(
            f"{kind} {target}: missing {', '.join(missing)} (the {proto.__name__} contract in shipmc.base.contracts)"
        )
    nested = [k for k, v in c.items() if k != "_target_" and _has_target(v)]
    if nested:
        raise ConfigError(f"{kind}.{nested[0]}: a _target_ inside a plug-in's parameters; allowed: plain values")
    return cls


def _has_target(v) -> bool:
    if isinstance(v, DictConfig | dict):
        return "_target_" in v or any(_has_target(x) for x in v.values())
    if isinstance(v, ListConfig | list | tuple):
        return any(_has_target(x) for x in v)
    return False


def plugin(c, kind: str):
    """The plug-in of node ``c`` (:func:`plugin_class` first), built and checked against its contract."""
    plugin_class(c, kind)
    return contracts.check(_instantiate(c), kind)


def _instantiate(c):
    """``instantiate(c)``, an input error inside the constructor (a bad route file, a hull database
    that is not there) as the :class:`ConfigError` it is, not wrapped in Hydra's instantiation error."""
    try:
        return instantiate(c)
    except InstantiationException as e:
        cause = e.__cause__
        while cause is not None and not isinstance(cause, ConfigError):
            cause = cause.__cause__
        if cause is None:
            raise
        raise cause from None


def make_track(c):
    """The track of config group ``track``."""
    return plugin(c, "track")


def make_sea_model(c):
    """The ``waves.sea`` plug-in (``contracts.SeaModel``) of the ``waves`` config ``c``, or None: a calibrated sea."""
    return None if c.get("sea") is None else plugin(c.sea, "waves.sea")


def make_ship(c) -> Ship:
    servo = dict(
        K_E=c.K_E,
        T_E=c.T_E,
        delta_max=np.deg2rad(c.delta_max_deg),
        rate_max=np.deg2rad(c.rate_max_deg_s),
        beta=c.norrbin_beta,
    )
    hull = dict(L=c.L, B=c.B, d=c.d, Cb=c.Cb, hydro=c.hydro)
    speed = c.U if c.speed is None else c.speed
    if c.table_U:
        return ship_from_table(c.name, speed, c.table_U, c.table_K, c.table_T, c.table_n3, **hull, **servo)
    return Ship(name=c.name, U=c.U, K=c.K, T=c.T, alpha=c.alpha, **hull, **servo).at_speed(speed)


PLANTS = ("norrbin", "clarke", "clarke_fin", "mmg")


def mmg_folder(c) -> Path | None:
    """The ship config's ``mmg_data`` folder (relative to the measured data unless absolute), or None."""
    if not c.get("mmg_data"):
        return None
    folder = Path(c.mmg_data)
    return folder if folder.is_absolute() else data_dir() / folder


def mmg_params(c) -> MMGParams | None:
    """The ship config's MMG parameters: its ``mmg`` block, or the files of its ``mmg_data``
    folder, with the coefficients of its ``mmg_fit`` in place of theirs."""
    if c.get("mmg") is not None:
        p = MMGParams(**OmegaConf.to_container(c.mmg, resolve=True))
    else:
        folder = mmg_folder(c)
        p = None if folder is None else MMGParams(**osaka.read(folder, c.L, c.d))
    fit = c.get("mmg_fit")
    return p if p is None or not fit else replace(p, **OmegaConf.to_container(fit))


def windage(c) -> dict:
    """Blendermann's inputs (``shipmc.environment.windload``) for the ship config ``c``: the ship type and the
    areas and centroid from the config, else from its ``mmg_data`` files, else the defaults
    (A_L = 0.1 L^2, A_F = A_L B / L, x_AL = 0)."""
    folder = mmg_folder(c)
    files = osaka.windage(folder, c.L, c.d) if folder is not None else {}
    A_L = c.A_L if c.A_L is not None else files.get("A_L", 0.1 * c.L**2)
    A_F = c.A_F if c.A_F is not None else files.get("A_F", A_L * c.B / c.L)
    x_AL = c.x_AL if c.x_AL is not None else files.get("x_AL", 0.0)
    return {"kind": c.windage, "A_F": float(A_F), "A_L": float(A_L), "x_L": float(x_AL), "L": float(c.L)}


def norrbin_truth(c) -> bool:
    """Whether the ship config's truth plant is the Norrbin design model itself, the one plant
    ``mc.perturb`` acts on (every other truth is its own model)."""
    return c.model is None or c.model == "norrbin"


def make_plant(c, batch):
    """The truth plant ``ship.model`` names, bound to the per-replicate Norrbin data ``batch``
    (``norrbin``: the batch itself, the controllers' design model with ``mc.perturb`` applied)."""
    m = c.model
    if norrbin_truth(c):
        return batch
    if m in ("clarke", "clarke_fin"):
        plant = ClarkeLinear(fin=m == "clarke_fin")
    elif m == "mmg":
        plant = MMG(mmg_params(c))
    elif isinstance(m, str):
        raise ConfigError(f"ship.model={m!r}: allowed {', '.join(PLANTS)} or a node with a _target_")
    else:
        plant = plugin(m, "ship.model")
    return contracts.check(plant, "ship.model").bind(batch)


def make_truth(c, N: int = 1) -> Truth:
    """The truth plant of the ship config ``c`` (servo, dynamics, kinematics) for N replicates,
    unperturbed and without current: what ``pipelines.manoeuvres`` trials."""
    ship = make_ship(c)
    ones = np.ones(N)
    return Truth(ship, make_plant(c, ship.perturbed(ones, ones, ones)))


def sways(loop) -> bool:
    """Whether the loop's truth plant has a sway state (a 3-DOF plant)."""
    return getattr(loop.plant, "n_states", 0) > 0


def make_spectrum(c):
    """waves.spectrum: a name (pm, jonswap, ittc: that spectrum with its defaults) or a node with
    a _target_ (the waves/spectrum group, or a user's own class)."""
    if isinstance(c.spectrum, str):
        if c.spectrum not in SPECTRA:
            raise ConfigError(f"waves.spectrum={c.spectrum!r}: allowed {', '.join(SPECTRA)} or a node with a _target_")
        return SPECTRA[c.spectrum](c.Hs)
    return plugin(c.spectrum, "waves.spectrum")


def make_sea(c) -> SeaState:
    return SeaState(
        spectrum=make_spectrum(c), chi=np.deg2rad(c.chi_deg), n_components=c.n_components, f_lo=c.f_lo, f_hi=c.f_hi
    )


def settings(cfg) -> Settings:
    s = cfg.sim
    return Settings(duration=s.duration, dt=s.dt, mode=s.mode, scheme=s.scheme, Ts=s.Ts, ramp=cfg.waves.ramp)


def metric_settings(cfg) -> MetricSettings:
    m, s = cfg.metrics, cfg.sim
    return MetricSettings(
        xte_band=m.xte_band,
        s_band=m.s_band,
        steady_after=steady_after(m.steady_after, s.duration),
        run_in=run_in(m.run_in, s.duration),
        reversal_deadband=np.deg2rad(m.reversal_deadband_deg),
        diverge_xte=s.diverge_xte,
        diverge_r=np.deg2rad(s.diverge_r_deg_s),
    )


def build_loop(cfg: DictConfig, indices, controller=None) -> Loop:
    """The closed loop of the replicates ``indices`` (global replicate numbers); ``controller``
    replaces the configured one (candidate gains, one per replicate: ``shipmc.running.api.candidates``)."""
    indices = np.asarray(indices)
    N, seed = len(indices), cfg.mc.seed
    ship = make_ship(cfg.ship)
    track = make_track(cfg.track)
    guidance = plugin(cfg.guidance, "guidance")
    controller = plugin(cfg.controller, "controller") if controller is None else controller
    # model uncertainty: uniform factors, fixed draw order within the stream
    p = cfg.mc.perturb
    u = np.stack([g.uniform(-1, 1, 3) for g in rngs(seed, indices, STREAM_PLANT)]).T
    plant = ship.perturbed(1 + p.K_pct / 100 * u[0], 1 + p.T_pct / 100 * u[1], 1 + p.alpha_pct / 100 * u[2])
    sea = make_sea(cfg.waves)
    real = realise(sea, ship.U, rngs(seed, indices, STREAM_WAVES))
    model = make_sea_model(cfg.waves)
    if model is not None:  # the sea acts through the hull (its batch, below), not as a calibrated yaw forcing
        empty = np.zeros((N, 0))
        forcing = YawForcing(np.zeros(N), empty, Realisation(empty, empty, empty, empty))
    else:
        ym = cfg.waves.yaw_model
        ym = ym if isinstance(ym, str) else plugin(ym, "waves.yaw_model")
        forcing = yaw_forcing(ym, real, sea, ship, plant.b, cfg.waves.rudder_deg_per_m)
    plant = make_plant(cfg.ship, plant)
    ini = cfg.sim.init
    px, py, psi_p = start_frame(track, ini.sigma0)  # the track point and tangent the start is set from
    if model is not None and model.sway_inertia and not getattr(plant, "n_states", 0):
        surge = ()  # with speed_loss: a fixed propeller setting, from the settled speed at the nominal start
        if getattr(model, "speed_loss", False):
            pr = Propulsion.of(ship, cfg.ship.R0, cfg.ship.U)
            surge = pr, model.settled(sea, ship, wrap(np.deg2rad(cfg.waves.chi_deg - ini.dpsi_deg) - psi_p), pr)[0]
        plant = DriftSway(*surge).bind(plant, ship)  # a yaw-only plant: moved by the drift, slowed by waves
    cur = cfg.current
    current = (cur.speed * np.cos(np.deg2rad(cur.direction_deg)), cur.speed * np.sin(np.deg2rad(cur.direction_deg)))
    # initial pose: offset from the track point sigma0 along its normal, heading off its tangent
    z = np.stack([g.standard_normal(2) for g in rngs(seed, indices, STREAM_INIT)]).T
    dy = ini.dy + cfg.mc.init_dy_std * z[0]
    dpsi = np.deg2rad(ini.dpsi_deg + cfg.mc.init_dpsi_std_deg * z[1])
    x0 = np.zeros((5, N))
    x0[0] = px - dy * np.sin(psi_p)
    x0[1] = py + dy * np.cos(psi_p)
    x0[2] = psi_p + dpsi
    x0[3] = np.deg2rad(ini.r_deg_s)
    wc, hull_wind = cfg.wind, None
    if wc.speed > 0 and getattr(plant, "n_states", 0) and not isinstance(plant, DriftSway):
        # a 3-DOF plant: the wind's loads on its hull, from its own motion (windload.HullWind)
        n = wc.n_components if wc.gusts else 0
        g = gusts(wc.speed, n, rngs(seed, indices, STREAM_WIND)) if n else (np.zeros((N, 0)),) * 3
        hull_wind = windload.HullWind(wc.speed, psi_p + np.deg2rad(wc.gamma_deg), g, windage(cfg.ship))
    elif wc.speed > 0:
        wind = Wind(
            speed=wc.speed, gamma=np.deg2rad(wc.gamma_deg), gusts=wc.gusts, n_components=wc.n_components, c_N=wc.c_N
        )
        A_L = cfg.ship.A_L if cfg.ship.A_L is not None else 0.1 * ship.L**2
        forcing = combine(forcing, wind_forcing(wind, ship, A_L, rngs(seed, indices, STREAM_WIND)))
    ocean = None
    if model is not None:
        ocean = contracts.check(model.bind(real, ship, np.deg2rad(cfg.waves.chi_deg), cfg.sim.dt), "waves.sea (bound)")
    sensors, wave_filter = autopilot_inputs(cfg, ship, sea, model, psi_p, seed, indices)
    navigation, spec = None, sensor_spec(cfg)
    dt_p = spec.position_every * cfg.sim.Ts
    if cfg.sensors.position_filter_wn > 0 and spec.velocity:
        sigma = (np.hypot(spec.position_std, spec.position_gm_std), np.hypot(spec.velocity_std, spec.velocity_gm_std))
        navigation = VelocityAidedFilter(ship.U, cfg.sim.Ts, dt_p, *map(float, sigma))
    elif cfg.sensors.position_filter_wn > 0:
        navigation = PositionFilter(ship.U, cfg.sim.Ts, dt_p, cfg.sensors.position_filter_wn)
    loop = Loop(
        ship=ship,
        plant=plant,
        track=track,
        guidance=guidance,
        controller=controller,
        forcing=forcing,
        x0=x0,
        current=current,
        sea=ocean,
        sensors=sensors,
        wave_filter=wave_filter,
        navigation=navigation,
        yaw_deadband=np.deg2rad(cfg.autopilot.yaw_deadband_deg),
        rudder_deadband=np.deg2rad(cfg.autopilot.rudder_deadband_deg),
        rudder_backlash=cfg.autopilot.rudder_deadband_kind == "backlash",
        speed_schedule=cfg.autopilot.speed_schedule,
        hull_wind=hull_wind,
    )
    # the plug-ins' states at t = 0 checked against their contracts (contracts.check_states) here,
    # before a batch opens its recording: a loop is returned only if it can start
    ClosedLoop(loop).initial_state()
    return loop


def start_frame(track, sigma0: float) -> tuple[float, float, float]:
    """The track's point x, y [m] and tangent heading psi_p [rad] at arc parameter ``sigma0``."""
    px, py, dxs, dys = (float(v[0]) for v in track.curve(np.array([float(sigma0)]))[:4])
    return px, py, np.arctan2(dys, dxs)


def initial_heading(cfg: DictConfig) -> float:
    """The nominal initial heading [rad]: the track's tangent at ``sim.init.sigma0`` plus
    ``sim.init.dpsi_deg`` (the replicates spread about it by ``mc.init_dpsi_std_deg``)."""
    ini = cfg.sim.init
    return float(start_frame(make_track(cfg.track), ini.sigma0)[2] + np.deg2rad(ini.dpsi_deg))


def sensor_spec(c) -> SensorSpec:
    s = c.sensors
    every = max(1, round(s.position_period / c.sim.Ts)) if s.position_period > 0 else 1
    return SensorSpec(
        heading_std=np.deg2rad(s.heading_std_deg),
        rate_std=np.deg2rad(s.rate_std_deg_s),
        position_std=s.position_std,
        heading_bias_std=np.deg2rad(s.heading_bias_std_deg),
        position_every=every,
        position_gm_std=s.position_gm_std,
        position_gm_phi=float(np.exp(-every * c.sim.Ts / s.position_gm_tau)),
        velocity=s.velocity,
        velocity_std=s.velocity_std,
        velocity_gm_std=s.velocity_gm_std,
        velocity_gm_phi=float(np.exp(-every * c.sim.Ts / s.velocity_gm_tau)),
        heading_gm_std=np.deg2rad(s.heading_gm_std_deg),
        heading_gm_phi=float(np.exp(-c.sim.Ts / s.heading_gm_tau)),
    )


def autopilot_inputs(cfg, ship, sea: SeaState, model, psi_course, seed, indices):
    """(Sensors or None, wave filter or None) of the ``sensors`` and ``wave_filter`` groups.  The
    wave filter is tuned to the sea on the course psi_course [rad] (the track's start tangent):
    its peak encounter frequency and, on a sea acting through the hull (``model``, a
    ``contracts.SeaModel``), its WF yaw variance."""
    spec = sensor_spec(cfg)
    sensors = None
    if spec.noisy:
        gm = rngs(seed, indices, STREAM_GNSS) if spec.position_gm_std > 0 else None
        vel = rngs(seed, indices, STREAM_GNSS_VELOCITY) if spec.velocity else None
        psi_gm = rngs(seed, indices, STREAM_HEADING) if spec.heading_gm_std > 0 else None
        sensors = Sensors(spec, rngs(seed, indices, STREAM_SENSORS), gm, vel, psi_gm)
    kind = cfg.wave_filter.kind
    if kind == "none":
        return sensors, None
    beta = float(wrap(np.deg2rad(cfg.waves.chi_deg) - psi_course))
    wp = sea.omega_p if sea.omega_p > 0 else 1.0
    omega_e = max(abs(float(encounter_frequency(wp, ship.U, beta))), 0.1)
    if kind == "notch":
        return sensors, NotchWaveFilter(omega_e, cfg.sim.Ts)
    # the design's compass noise is the heading's whole error: the slow part too is not the WF yaw
    noise = (cfg.sim.Ts, float(np.hypot(spec.heading_std, spec.heading_gm_std)), spec.rate_std)
    f = cfg.wave_filter
    design = dict(lam=f.damping, s_r=f.rate_noise, s_b=f.bias_noise, s_psi=f.heading_noise)
    if f.model == "lowpass":
        psi_w_std = float(model.wf_yaw_std(sea, ship, [beta])[0]) if model is not None else 0.0
        return sensors, KalmanWaveFilter(ship.K, ship.T, omega_e, psi_w_std, *noise, **design)
    # gain-scheduled over the relative wave direction, the design nearest to each replicate's
    betas = np.linspace(-np.pi, np.pi, SCHEDULE_POINTS, endpoint=False)
    omega_es = np.maximum(np.abs(encounter_frequency(wp, ship.U, betas)), 0.1)
    stds = model.wf_yaw_std(sea, ship, betas) if model is not None else np.zeros_like(betas)
    theta_w = np.deg2rad(cfg.waves.chi_deg)
    kf = KalmanWaveFilter(ship.K, ship.T, omega_es, stds, *noise, "bandpass", betas, theta_w, **design)
    return sensors, kf
