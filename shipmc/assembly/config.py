"""Structured configs: the typed schema of every config group, and where the YAML lives.

One source of defaults: a plug-in's schema is generated from its constructor (:func:`builds`:
parameters, annotations and defaults), the other groups' schemas are the dataclasses below, and
the YAML options in ``conf/<group>/`` hold only what a preset changes.  A misspelt key or a wrong
type fails when the config is composed.

Units in key names, one rule: SI units are implicit (m, s, m/s, rad/s, kg); a key in any other
unit names it as a suffix (``_deg``, ``_deg_s``, ``_pct``).  Keys renamed by that rule are refused
with their new name (:data:`RENAMED`).

The configs ship inside the package as ``shipmc.conf`` (``pyproject.toml`` maps the top-level
``conf/`` folder there), so an installed wheel finds them as Hydra's ``pkg://shipmc.conf``.
"""

from __future__ import annotations

import inspect
import typing
from dataclasses import dataclass, field, make_dataclass
from enum import StrEnum
from importlib import resources
from typing import Annotated as A
from typing import Any

from hydra.core.config_store import ConfigStore
from omegaconf import MISSING, OmegaConf

from shipmc.base.ranges import at_least, between, finite, nonneg, positive
from shipmc.control import controllers, guidance, tracks
from shipmc.control.wavefilter import KalmanWaveFilter
from shipmc.environment import sea, waves
from shipmc.plants.mmg import MMGParams

CONF_MODULE = "shipmc.conf"


# The choices of a setting, as types of the schema: a value not among them fails at composition
# (one check), and a StrEnum member compares, formats and serialises as its string.
class SimMode(StrEnum):
    continuous = "continuous"
    sampled = "sampled"  # a digital autopilot: zero-order hold at sim.Ts


class Scheme(StrEnum):
    etdrk4 = "etdrk4"  # the ESO's stiff linear part integrated exactly
    rk4 = "rk4"


class WaveFilterKind(StrEnum):  # shipmc/control/wavefilter.py
    none = "none"
    kalman = "kalman"
    notch = "notch"


class RudderDeadband(StrEnum):  # how the order to the gear meets the rudder deadband (shipmc/simulation/integrator.py)
    hold = "hold"  # held until the command is more than the deadband away, then the command
    backlash = "backlash"  # moved only as far as keeps it within the deadband of the command


class WaveModel(StrEnum):  # the Kalman wave filter's WF yaw model (shipmc/control/wavefilter.py)
    lowpass = "lowpass"  # psi_w in low-pass form, one design at the initial course
    bandpass = "bandpass"  # Fossen's band-pass form, gain-scheduled with the heading


class Sink(StrEnum):
    save = "save"  # an .rrd beside metrics.csv
    spawn = "spawn"  # a viewer
    connect = "connect"  # a running viewer (record.url)
    none = "none"


def conf_dir() -> str:
    """The folder of the shipped configs (for data files beside them, ``${shipmc_conf:}``)."""
    return str(resources.files(CONF_MODULE))


def builds(cls, **defaults):
    """A structured-config dataclass for ``cls``: ``_target_`` plus one typed field per
    constructor parameter with the constructor's default (``defaults`` replace some, e.g. an
    interpolation); a parameter without a default is required (MISSING)."""
    hints = typing.get_type_hints(cls.__init__, include_extras=True)  # with the declared ranges
    fields = [
        ("_target_", str, field(default=f"{cls.__module__}.{cls.__qualname__}")),
        ("_convert_", str, field(default="all")),
    ]  # plain lists, not ListConfig
    for name, p in inspect.signature(cls.__init__).parameters.items():
        if name == "self":
            continue
        d = defaults.get(name, p.default)
        if d is inspect.Parameter.empty:
            f = field(default=MISSING)
        elif isinstance(d, (list, tuple)):
            f = field(default_factory=lambda d=d: list(d))
        else:
            f = field(default=d)
        fields.append((name, hints.get(name, Any), f))
    return make_dataclass(f"{cls.__name__}Conf", fields)


@dataclass
class ShipConf:
    """Ship data at its reference speed ``U`` [m/s]; ``speed`` [m/s] overrides it (Nomoto
    scaling, or the speed table where one is given)."""

    name: str = MISSING
    # length between perpendiculars: model ships to the longest ever built (458 m)
    L: A[float, between(1, 500, "m")] = MISSING
    B: A[float, positive("m")] = MISSING  # beam
    d: A[float, positive("m")] = MISSING  # draught
    # block coefficient: displacement hulls (the sea's waterplane coefficient (1 + 2 Cb)/3 needs Cb < 1)
    Cb: A[float, between(0.3, 0.95)] = MISSING
    # speed of the K, T data; 0.1 m/s (below, no steerage: the Nomoto scaling divides by U) to 30 (58 kn)
    U: A[float, between(0.1, 30, "m/s")] = MISSING
    # Nomoto K, T: model boats to VLCCs with margin (beyond, the wave filter's design has no solution)
    K: A[float, between(1e-4, 10, "1/s")] = MISSING
    T: A[float, between(0.1, 1e4, "s")] = MISSING
    alpha: A[float, between(0, 1e7, "s^3")] = 0.0  # Norrbin cubic coefficient (YULONG's n3' = 30: 19,221)
    # Norrbin's linear coefficient; None: 1/K, so a1 = 1/T (docs/model.md)
    norrbin_beta: A[float | None, between(0.1, 1e4, note="or null: 1/K, a1 = 1/T")] = None
    speed: A[float | None, between(0.1, 30, "m/s", "or null: U")] = None
    table_U: A[list[float] | None, between(0.1, 30, "m/s")] = None
    table_K: A[list[float] | None, between(1e-4, 10, "1/s")] = None
    table_T: A[list[float] | None, between(0.1, 1e4, "s")] = None
    table_n3: A[list[float] | None, between(0, 1e7, "s^2")] = None
    K_E: A[float, positive(note="servo gain")] = 1.0
    T_E: A[float, nonneg("s", "0 = ideal servo")] = 2.5  # servo time constant
    delta_max_deg: A[float, between(0, 90, "deg", lo_open=True)] = 35.0
    rate_max_deg_s: A[float, positive("deg/s")] = 3.0
    A_L: A[float | None, positive("m^2", "or null: 0.1 L^2")] = None  # lateral windage area
    # the wind loads of a replay (shipmc/environment/windload.py, Blendermann): frontal area (null: A_L B / L), the
    # lateral area's centroid forward of midship, the ship type of his table; a ship with mmg_data
    # takes the areas and centroid its files give where these are null
    A_F: A[float | None, positive("m^2", "or null: A_L B / L")] = None
    x_AL: A[float | None, between(-250, 250, "m", "or null: 0")] = None
    windage: str = "cargo_loaded"
    # truth plant: norrbin (the design model itself) | clarke (linear sway-yaw from L, B, d, Cb) |
    # clarke_fin (the same with the rudder's fin damping, for full-form hulls) | mmg
    # (the ship's mmg parameters), or a node with a _target_ (contracts.PlantModel, ManoeuvringModel)
    model: Any = "norrbin"
    mmg: MMGParams | None = None  # MMG standard-method parameters (shipmc/plants/mmg.py; ship=kvlcc2)
    # or the MMG coefficients in Osaka University's files (shipmc/plants/osaka.py): a folder, relative to
    # the measured data (SHIPMC_DATA, default ../shared/data) unless absolute; read, not shipped
    mmg_data: str | None = None
    # MMG coefficients that replace the set's (ship.mmg or mmg_data): a fit to measured trials
    # (manoeuvring/mmgfit.py, python -m pipelines.trials --fit-mmg), {field of plants.mmg.MMGParams: value}
    mmg_fit: A[dict[str, float] | None, finite(note="each within its shipmc.plants.mmg.MMGParams field's range")] = None
    # the ship's own hydrodynamic database (s175 or an MSS vessel .mat file; None: ship means the S175)
    hydro: str | None = None
    # calm-water resistance at U, for the surge of waves.sea.speed_loss (shipmc/plants/propulsion.py)
    R0: A[float | None, between(1, 1e8, "N", "or null: the viscous estimate of shipmc/plants/propulsion.py")] = None
    source: str = ""  # where the data come from (a citation): provenance kept in every job's config.yaml


@dataclass
class WavesConf:
    # significant wave height; 20 m: beyond the highest measured (about 19 m)
    Hs: A[float, between(0, 20, "m", "0 = calm sea")] = 3.0
    chi_deg: A[float, finite("deg")] = 45.0  # encounter angle (0 following, 180 head seas)
    spectrum: Any = MISSING  # group waves/spectrum: pm | jonswap | ittc (a _target_ node), or a name
    n_components: A[int, between(0, 4096)] = 64  # 4096: about 100 MB per 1024 replicates
    # the components' band in multiples of the peak frequency: a spectrum of the forms here holds
    # under 1e-4 of its energy below 0.5 omega_p and beyond 20 omega_p there is none a ship answers to
    f_lo: A[float, between(0.05, 1, "x omega_p", hi_open=True)] = 0.5
    f_hi: A[float, between(1, 20, "x omega_p", lo_open=True)] = 5.0
    # a calibrated sea, the waves acting as a yaw forcing: equivalent_rudder | froude_krylov |
    # mean_drift | none, or a _target_ node (contracts.YawModel); none where waves.sea is set
    yaw_model: Any = "equivalent_rudder"
    rudder_deg_per_m: A[float, nonneg("deg/m")] = 6.0  # equivalent rudder per m of elevation
    ramp: A[float, nonneg("s")] = 60.0  # smooth build-up of the sea from rest
    # the sea acting through the hull: group waves/sea (hull: sea.HullSea, what waves=physical runs),
    # or a _target_ node of a contracts.SeaModel; None: a calibrated sea (yaw_model)
    sea: Any = None


@dataclass
class SensorsConf:
    """Noise (1 sigma) of the autopilot's sensors: white, plus a slow GNSS error; all 0: the true
    total motion."""

    # beyond these a sensor measures nothing (and the wave filter's design has no solution)
    heading_std_deg: A[float, between(0, 30, "deg")] = 0.0  # gyrocompass
    rate_std_deg_s: A[float, between(0, 10, "deg/s")] = 0.0  # rate gyro
    position_std: A[float, between(0, 1e4, "m")] = 0.0  # GNSS, per axis; beyond 10 km a fix says nothing
    heading_bias_std_deg: A[float, nonneg("deg")] = 0.0  # spread of a constant compass bias per replicate
    # the compass's slow error: a Gauss-Markov process at every autopilot sample (shipmc/control/sensors.py)
    heading_gm_std_deg: A[float, between(0, 30, "deg")] = 0.0
    heading_gm_tau: A[float, positive("s")] = 600.0  # its correlation time
    position_period: A[float, between(0, 3600, "s", "0: every autopilot sample")] = 0.0  # GNSS update period
    # the slow GNSS error: a first-order Gauss-Markov process per axis (shipmc/control/sensors.py)
    position_gm_std: A[float, between(0, 1e4, "m")] = 0.0
    position_gm_tau: A[float, positive("s")] = 300.0  # its correlation time
    # whether the receiver outputs its Doppler ground velocity (speed and course over ground), and
    # its white and slow errors per axis (shipmc/control/sensors.py; both 0: an exact velocity)
    velocity: bool = False
    velocity_std: A[float, between(0, 10, "m/s")] = 0.0
    velocity_gm_std: A[float, between(0, 10, "m/s")] = 0.0
    velocity_gm_tau: A[float, positive("s")] = 60.0
    # the autopilot's position filter (shipmc/control/navigation.py): its bandwidth without the velocity (with
    # it, the Kalman gain); 0: none (the guidance takes the fix as it is and the true ground velocity)
    position_filter_wn: A[float, between(0, 1, "rad/s", "0: no filter")] = 0.0


@dataclass
class WaveFilterConf:
    kind: WaveFilterKind = WaveFilterKind.none  # each wave_filter option sets it; conf/config.yaml takes kalman
    model: WaveModel = WaveModel.bandpass  # kind=kalman
    # kind=kalman, the design's noise model (shipmc/control/wavefilter.py): relative damping lam of the WF
    # yaw model, intensity s_r of the yaw-rate noise, s_b of the rudder bias (null: the model's own),
    # s_psi of a heading random walk beside the Nomoto model (0: none)
    damping: A[float, between(0.01, 2)] = KalmanWaveFilter.lam
    rate_noise: A[float, between(0, 1, "rad/s^2/sqrt(Hz)", lo_open=True)] = KalmanWaveFilter.s_r
    bias_noise: A[float | None, between(0, 1, "rad/sqrt(s)", "or null: the model's", lo_open=True)] = None
    heading_noise: A[float, between(0, 1, "rad/sqrt(s)")] = KalmanWaveFilter.s_psi


@dataclass
class WindConf:
    # mean true wind speed, to beyond the strongest measured gust (113 m/s)
    speed: A[float, between(0, 120, "m/s", "0 = no wind")] = 0.0
    gamma_deg: A[float, finite("deg")] = 90.0  # direction the wind blows towards, relative to the course
    gusts: bool = True  # Harris-spectrum gusts
    n_components: A[int, at_least(1)] = 32
    c_N: A[float, nonneg()] = 0.1  # yaw-moment coefficient amplitude


@dataclass
class CurrentConf:
    speed: A[float, between(0, 10, "m/s")] = 0.0  # the fastest tidal races run at about 8 m/s
    direction_deg: A[float, finite("deg")] = 90.0  # direction the water flows towards, from north (NED)


@dataclass
class InitConf:
    """Initial pose relative to the track point sigma0: lateral offset, heading error, yaw rate."""

    sigma0: A[float, between(-1e7, 1e7)] = 0.0  # track parameter of the start point
    dy: A[float, finite("m")] = 0.0  # to starboard of the path
    dpsi_deg: A[float, finite("deg")] = 0.0  # relative to the path tangent
    r_deg_s: A[float, finite("deg/s")] = 0.0


@dataclass
class SimConf:
    duration: A[float, positive("s")] = 600.0
    dt: A[float, positive("s")] = 0.1  # integration step
    mode: SimMode = SimMode.sampled  # the 10 Hz digital autopilot; scenario=paper: continuous
    scheme: Scheme = Scheme.etdrk4  # continuous mode
    Ts: A[float, positive("s")] = 0.1  # autopilot sample time (sampled mode)
    # below these limits every replicate would count as diverged at its first step
    diverge_xte: A[float, at_least(1, "m")] = 1000.0
    diverge_r_deg_s: A[float, at_least(0.1, "deg/s")] = 30.0
    init: InitConf = field(default_factory=InitConf)


#: a factor 1 +- pct/100 must stay positive
_PCT = between(0, 100, "%", "a factor 1 +- pct/100 must stay positive", hi_open=True)


@dataclass
class AutopilotConf:
    """The digital autopilot's deadbands (sim.mode=sampled; 0: off), for every controller: how it keeps
    the gear from answering normal yaw (IMO MSC.64(67) Annex 3), and its speed schedule."""

    # heading-error deadzone: the controller sees e1 - clip(e1, -db, db) (a weather setting)
    yaw_deadband_deg: A[float, between(0, 10, "deg")] = 0.0
    # order hysteresis: the order changes only when the controller's differs from it by more than this
    rudder_deadband_deg: A[float, between(0, 5, "deg")] = 0.0
    # backlash: the order follows the command at this distance; hold: it then jumps to the command
    rudder_deadband_kind: RudderDeadband = RudderDeadband.backlash
    # the design model's rudder effectiveness at the measured speed (shipmc/simulation/autopilot.py)
    speed_schedule: bool = False


@dataclass
class PerturbConf:
    """Per-replicate model uncertainty: uniform relative factors 1 +- pct/100."""

    K_pct: A[float, _PCT] = 0.0
    T_pct: A[float, _PCT] = 0.0
    alpha_pct: A[float, _PCT] = 0.0


@dataclass
class MCConf:
    runs: A[int, at_least(1)] = 64
    seed: A[int, nonneg(note="numpy seeds are non-negative")] = 0
    # replicates integrated together: 4096 is the fastest on this machine (python -m pipelines.bench
    # --batches: 1024 runs 24 % slower; the physical preset slows down again above 4096)
    batch: A[int, at_least(1)] = 4096
    # processes inside a job; 0 = all cores in a single run, 1 in a multirun
    workers: A[int, nonneg(note="0 = automatic")] = 0
    perturb: PerturbConf = field(default_factory=PerturbConf)
    init_dy_std: A[float, nonneg("m")] = 0.0  # Gaussian spread of the initial lateral offset
    init_dpsi_std_deg: A[float, nonneg("deg")] = 0.0  # Gaussian spread of the initial heading error


@dataclass
class MetricsConf:
    xte_band: A[float, positive("m")] = 10.0  # settling band
    s_band: A[float, positive("rad")] = 1e-3  # sliding-variable band
    # start of the steady-state window; null: 300 s, or half the run if that is shorter
    # (build.steady_after); a set value must leave the last tenth of the run at least
    steady_after: A[float | None, nonneg("s", "or null: min(300 s, sim.duration / 2)")] = None
    reversal_deadband_deg: A[float, nonneg("deg")] = 0.1
    # time not scored at the start (the sea's build-up, the start-up; shipmc/simulation/metrics.py)
    run_in: A[float | None, nonneg("s", "or null: min(150 s, sim.duration / 4)")] = None


@dataclass
class RecordConf:
    """Which replicates of each job stream to Rerun, and where."""

    sink: Sink = Sink.save
    replicates: A[list[int], nonneg()] = field(default_factory=lambda: [0])
    every: A[int, at_least(1)] = 1  # keep every n-th sample instant
    chunk: A[int, at_least(1)] = 1000  # sample instants per columnar send
    url: str = "rerun+http://127.0.0.1:9876/proxy"  # connect: a running viewer's gRPC address
    # a sweep: one recording (compare*.rrd in the sweep folder) of replicates[0] of every controller,
    # on the same sea, on one map and one set of plots
    compare: bool = False
    quicklook: bool = True  # the job's figure, quicklook.png, from what it integrated (shipmc/reporting/quicklook.py)


@dataclass
class Config:
    ship: ShipConf = MISSING
    track: Any = MISSING
    guidance: Any = MISSING
    controller: Any = MISSING
    waves: WavesConf = MISSING
    wind: WindConf = MISSING
    current: CurrentConf = MISSING
    sensors: SensorsConf = MISSING
    wave_filter: WaveFilterConf = MISSING
    sim: SimConf = field(default_factory=SimConf)
    autopilot: AutopilotConf = field(default_factory=AutopilotConf)
    mc: MCConf = field(default_factory=MCConf)
    metrics: MetricsConf = field(default_factory=MetricsConf)
    record: RecordConf = MISSING
    sweep_name: str = "adhoc"
    resume: bool = False  # skip jobs whose folder already holds their results


#: input keys renamed by the unit rule: old -> new
RENAMED = {
    "sim.duration_s": "sim.duration",
    "sim.dt_s": "sim.dt",
    "sim.Ts_s": "sim.Ts",
    "sim.diverge_xte_m": "sim.diverge_xte",
    "sim.init.dy_m": "sim.init.dy",
    "waves.ramp_s": "waves.ramp",
    "wind.speed_m_s": "wind.speed",
    "current.speed_m_s": "current.speed",
    "mc.init_dy_std_m": "mc.init_dy_std",
    "metrics.xte_band_m": "metrics.xte_band",
    "metrics.steady_after_s": "metrics.steady_after",
}

#: input keys moved into a plug-in's own node: old -> new
MOVED = {
    "waves.hydro": "waves.sea.hydro",
    "waves.transfer_update": "waves.sea.transfer_update",
    "waves.sway_inertia": "waves.sea.sway_inertia",
    "waves.omega_e_min": "waves.sea.omega_e_min",
}

_HS = "${..Hs}"  # a spectrum's Hs follows waves.Hs

SCHEMAS = {
    ("ship", "ship_schema"): ShipConf,
    ("track", "sinusoid_schema"): builds(tracks.Sinusoid),
    ("track", "multisine_schema"): builds(tracks.Multisine),
    ("track", "circle_schema"): builds(tracks.Circle),
    ("track", "figure_eight_schema"): builds(tracks.FigureEight),
    ("track", "route_schema"): builds(tracks.WaypointRoute),
    ("track", "route_csv_schema"): builds(tracks.CsvRoute),
    ("guidance", "tanh_schema"): builds(guidance.TanhGuidance),
    ("guidance", "los_schema"): builds(guidance.LOSGuidance),
    ("controller", "eso_bftsm_schema"): builds(controllers.EsoBftsm),
    ("controller", "eso_bntsm_schema"): builds(controllers.EsoBntsm),
    ("controller", "backstepping_schema"): builds(controllers.Backstepping),
    ("controller", "pid_schema"): builds(controllers.PID),
    ("waves", "waves_schema"): WavesConf,
    ("waves/spectrum", "pm_schema"): builds(waves.PiersonMoskowitz, Hs=_HS),
    ("waves/spectrum", "jonswap_schema"): builds(waves.Jonswap, Hs=_HS),
    ("waves/spectrum", "ittc_schema"): builds(waves.ITTC, Hs=_HS),
    ("waves/sea", "hull_schema"): builds(sea.HullSea),
    ("wind", "wind_schema"): WindConf,
    ("current", "current_schema"): CurrentConf,
    ("sensors", "sensors_schema"): SensorsConf,
    ("wave_filter", "wave_filter_schema"): WaveFilterConf,
    ("record", "record_schema"): RecordConf,
}


#: bytes in one file or folder name on Linux file systems (ext4, xfs, tmpfs, NFS)
NAME_MAX = 255


def job_dir_name(num, dirname: str) -> str:
    """A sweep job's folder (``hydra.sweep.subdir``): its number, then its settings as Hydra's
    ``override_dirname`` gives them (the command line leaves out what every job shares:
    ``shipmc.running.cli``), a ``/`` (a config group, a path) as ``-``; the number alone where there is
    nothing to say or the name would pass the file system's 255 bytes."""
    name = f"{num}_{dirname.replace('/', '-')}" if dirname else str(num)
    return name if len(name.encode()) <= NAME_MAX else str(num)


def register() -> None:
    if not OmegaConf.has_resolver("shipmc_conf"):
        # ${shipmc_conf:} is the conf folder, for data files shipped beside the configs
        OmegaConf.register_new_resolver("shipmc_conf", conf_dir)
    if not OmegaConf.has_resolver("shipmc_job_dir"):
        OmegaConf.register_new_resolver("shipmc_job_dir", job_dir_name)
    cs = ConfigStore.instance()
    cs.store(name="config_schema", node=Config)
    # under schema/<group>, so they do not show up among a group's options
    for (group, name), node in SCHEMAS.items():
        cs.store(group=f"schema/{group}", name=name, node=node)
