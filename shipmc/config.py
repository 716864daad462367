"""Structured configs: the typed schema of every config group (units in the field names).

YAML options in ``conf/<group>/`` extend these schemas (``defaults: [<name>_schema, _self_]``), so
a misspelt key or a wrong type fails when the config is composed.  Groups whose options are
built by ``_target_`` (track, guidance, controller) have one schema per option.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, List, Optional

from hydra.core.config_store import ConfigStore
from omegaconf import MISSING, OmegaConf


@dataclass
class ShipConf:
    """Ship data at its reference speed ``U`` [m/s]; ``speed`` [m/s] overrides it (Nomoto scaling
    or the speed table)."""

    name: str = MISSING
    L: float = MISSING  # m
    B: float = MISSING  # m
    d: float = MISSING  # m
    Cb: float = MISSING
    U: float = MISSING  # m/s, speed of the K, T data
    K: float = MISSING  # 1/s
    T: float = MISSING  # s
    alpha: float = 0.0  # s^3, Norrbin cubic coefficient
    speed: Optional[float] = None  # m/s, None = U
    table_U: Optional[List[float]] = None  # m/s
    table_K: Optional[List[float]] = None  # 1/s
    table_T: Optional[List[float]] = None  # s
    table_n3: Optional[List[float]] = None  # s^2
    K_E: float = 1.0
    T_E: float = 2.5  # s, 0 = ideal servo
    delta_max_deg: float = 35.0
    rate_max_deg_s: float = 3.0
    A_L: Optional[float] = None  # m^2, lateral windage area (None: 0.1 L^2)
    model: Optional[Any] = None  # a user's plant model (_target_, see vessel.PlantModel); None: Norrbin
    source: str = ""


@dataclass
class SinusoidConf:
    _target_: str = "shipmc.tracks.Sinusoid"
    amplitude: float = 300.0  # m
    wavelength: float = 5000.0  # m
    length_x: float = float("inf")  # m, extent along x


@dataclass
class MultisineConf:
    _target_: str = "shipmc.tracks.Multisine"
    _convert_: str = "all"
    amplitudes: List[float] = field(default_factory=lambda: [300.0])  # m
    wavelengths: List[float] = field(default_factory=lambda: [5000.0])  # m
    phases: Optional[List[float]] = None  # rad
    length_x: float = float("inf")  # m


@dataclass
class CircleConf:
    _target_: str = "shipmc.tracks.Circle"
    radius: float = 2000.0  # m
    direction: int = 1  # +1 starboard (clockwise), -1 port
    laps: float = 1.0


@dataclass
class FigureEightConf:
    _target_: str = "shipmc.tracks.FigureEight"
    size: float = 3000.0  # m, half-width a of the lemniscate
    laps: float = 1.0


@dataclass
class WaypointRouteConf:
    _target_: str = "shipmc.tracks.WaypointRoute"
    _convert_: str = "all"
    waypoints: List[Any] = MISSING  # [[x, y], ...] m (checked by the track)
    turn_radius: float = 500.0  # m
    window: float = 1000.0  # m


@dataclass
class CsvRouteConf:
    _target_: str = "shipmc.tracks.CsvRoute"
    path: str = MISSING  # CSV with columns x_m, y_m
    turn_radius: float = 500.0  # m
    window: float = 1000.0  # m


@dataclass
class TanhGuidanceConf:
    _target_: str = "shipmc.guidance.TanhGuidance"
    l0: float = 0.003  # 1/m
    l1: float = 3.0  # m/s
    l2: float = 0.008  # rad/s


@dataclass
class LOSGuidanceConf:
    _target_: str = "shipmc.guidance.LOSGuidance"
    lookahead: float = 500.0  # m


@dataclass
class EsoBftsmConf:
    _target_: str = "shipmc.controllers.EsoBftsm"
    c1: float = 1.0
    tau: float = 3.0
    gamma: float = 1.4
    lam: float = 9 / 7
    alpha: float = 1.0
    beta: float = 125.0
    m_over_n: float = 53 / 55
    mu: float = 1.0
    eta: float = 0.01
    anti_windup: bool = False
    use_r_hat: bool = False
    w0: float = 100.0  # rad/s, ESO bandwidth


@dataclass
class EsoBntsmConf:
    _target_: str = "shipmc.controllers.EsoBntsm"
    c1: float = 1.0
    tau: float = 3.0
    beta: float = 1 / 125
    p_over_q: float = 9 / 7
    k: float = 1e-3  # rad/s^2
    phi: float = 1e-3  # rad, boundary layer
    anti_windup: bool = False
    use_r_hat: bool = False
    w0: float = 100.0


@dataclass
class BacksteppingConf:
    _target_: str = "shipmc.controllers.Backstepping"
    c1: float = 0.05  # 1/s
    c2: float = 0.2  # 1/s
    k1: float = 0.01  # 1/s^2, weight of e1 in V (textbook: 1)
    tau: float = 3.0  # s
    use_eso: bool = True
    use_r_hat: bool = False
    w0: float = 100.0


@dataclass
class PIDConf:
    _target_: str = "shipmc.controllers.PID"
    wn: float = 0.05  # rad/s, closed-loop natural frequency
    zeta: float = 1.0


@dataclass
class WavesConf:
    Hs: float = 3.0  # m, significant wave height (0 = calm)
    chi_deg: float = 45.0  # deg, encounter angle (0 following, 180 head seas)
    spectrum: Any = MISSING  # group waves/spectrum: pm | jonswap | ittc (a _target_ node)
    n_components: int = 64
    f_lo: float = 0.5  # x omega_p
    f_hi: float = 5.0  # x omega_p
    # equivalent_rudder | froude_krylov | mean_drift | none, or a _target_ node (waves.yaw_forcing)
    yaw_model: Any = "equivalent_rudder"
    rudder_deg_per_m: float = 6.0  # deg of equivalent rudder per m of elevation
    ramp_s: float = 60.0  # s, smooth build-up of the sea from rest


@dataclass
class PMConf:
    _target_: str = "shipmc.waves.PiersonMoskowitz"
    Hs: float = "${..Hs}"  # type: ignore[assignment]


@dataclass
class JonswapConf:
    _target_: str = "shipmc.waves.Jonswap"
    Hs: float = "${..Hs}"  # type: ignore[assignment]
    Tp: Optional[float] = None  # s, None: the PM peak period of Hs
    gamma: float = 3.3


@dataclass
class ITTCConf:
    _target_: str = "shipmc.waves.ITTC"
    Hs: float = "${..Hs}"  # type: ignore[assignment]
    T1: Optional[float] = None  # s, mean period; None: 0.772 x the PM peak period


@dataclass
class WindConf:
    speed_m_s: float = 0.0  # mean true wind speed (0 = no wind)
    gamma_deg: float = 90.0  # direction the wind blows towards, relative to the course
    gusts: bool = True  # Harris-spectrum gusts
    n_components: int = 32
    c_N: float = 0.1  # yaw-moment coefficient amplitude


@dataclass
class CurrentConf:
    speed_m_s: float = 0.0
    direction_deg: float = 90.0  # direction the water flows towards, from north (NED)


@dataclass
class InitConf:
    """Initial pose relative to the track start: lateral offset, heading error, yaw rate."""

    sigma0: float = 0.0  # track parameter of the start point
    dy_m: float = 0.0  # m, to starboard of the path
    dpsi_deg: float = 0.0  # deg, relative to the path tangent
    r_deg_s: float = 0.0  # deg/s


@dataclass
class SimConf:
    duration_s: float = 600.0
    dt_s: float = 0.1  # integration step; ETD-RK4 is within 0.1 % of RK4 at 0.01 s here
    mode: str = "continuous"  # continuous | sampled
    scheme: str = "etdrk4"  # continuous mode: etdrk4 (ESO linear part exact) | rk4
    Ts_s: float = 0.1  # autopilot sample time (sampled mode)
    diverge_xte_m: float = 1000.0
    diverge_r_deg_s: float = 30.0
    init: InitConf = field(default_factory=InitConf)


@dataclass
class PerturbConf:
    """Per-replicate model uncertainty: uniform relative factors 1 +- pct/100."""

    K_pct: float = 0.0
    T_pct: float = 0.0
    alpha_pct: float = 0.0


@dataclass
class MCConf:
    runs: int = 64
    seed: int = 0
    batch: int = 1024  # replicates integrated together
    workers: int = 0  # processes inside a job; 0 = all cores in a single run, 1 in a multirun
    perturb: PerturbConf = field(default_factory=PerturbConf)
    init_dy_std_m: float = 0.0  # Gaussian spread of the initial lateral offset
    init_dpsi_std_deg: float = 0.0  # Gaussian spread of the initial heading error


@dataclass
class MetricsConf:
    xte_band_m: float = 10.0
    s_band: float = 1e-3
    steady_after_s: float = 300.0
    reversal_deadband_deg: float = 0.1


@dataclass
class RecordConf:
    """Which replicates of each job stream to Rerun, and where."""

    sink: str = "save"  # save (an .rrd beside metrics.csv) | spawn (a viewer) | connect | none
    replicates: List[int] = field(default_factory=lambda: [0])
    every: int = 1  # keep every n-th sample instant
    chunk: int = 1000  # sample instants per columnar send
    url: str = "rerun+http://127.0.0.1:9876/proxy"  # connect: a running viewer's gRPC address


@dataclass
class Config:
    ship: ShipConf = MISSING
    track: Any = MISSING
    guidance: Any = MISSING
    controller: Any = MISSING
    waves: WavesConf = MISSING
    wind: WindConf = MISSING
    current: CurrentConf = MISSING
    sim: SimConf = field(default_factory=SimConf)
    mc: MCConf = field(default_factory=MCConf)
    metrics: MetricsConf = field(default_factory=MetricsConf)
    record: RecordConf = MISSING
    sweep_name: str = "adhoc"
    resume: bool = False  # skip jobs whose folder already holds their results


SCHEMAS = {
    ("ship", "ship_schema"): ShipConf,
    ("track", "sinusoid_schema"): SinusoidConf,
    ("track", "multisine_schema"): MultisineConf,
    ("track", "circle_schema"): CircleConf,
    ("track", "figure_eight_schema"): FigureEightConf,
    ("track", "route_schema"): WaypointRouteConf,
    ("track", "route_csv_schema"): CsvRouteConf,
    ("guidance", "tanh_schema"): TanhGuidanceConf,
    ("guidance", "los_schema"): LOSGuidanceConf,
    ("controller", "eso_bftsm_schema"): EsoBftsmConf,
    ("controller", "eso_bntsm_schema"): EsoBntsmConf,
    ("controller", "backstepping_schema"): BacksteppingConf,
    ("controller", "pid_schema"): PIDConf,
    ("waves", "waves_schema"): WavesConf,
    ("waves/spectrum", "pm_schema"): PMConf,
    ("waves/spectrum", "jonswap_schema"): JonswapConf,
    ("waves/spectrum", "ittc_schema"): ITTCConf,
    ("wind", "wind_schema"): WindConf,
    ("current", "current_schema"): CurrentConf,
    ("record", "record_schema"): RecordConf,
}


CONF_DIR = str(Path(__file__).resolve().parent.parent / "conf")


def register() -> None:
    if not OmegaConf.has_resolver("shipmc_conf"):
        # ${shipmc_conf:} is the conf/ folder, for data files shipped beside the configs
        OmegaConf.register_new_resolver("shipmc_conf", lambda: CONF_DIR)
    cs = ConfigStore.instance()
    cs.store(name="config_schema", node=Config)
    # under schema/<group>, so they do not show up among a group's options
    for (group, name), node in SCHEMAS.items():
        cs.store(group=f"schema/{group}", name=name, node=node)
