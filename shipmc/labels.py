"""Names and colours shown to people: one label and one colour per controller, readable headers of
swept keys.  Tables (``aggregation``), figures (``pipelines``) and comparison recordings
(``comparison``) take them from here, so a controller looks the same everywhere.
"""

from __future__ import annotations

#: readable names of the controllers (tables, figures, findings, recordings)
LABELS = {
    "eso_bftsm": "ESO-BFTSM",
    "eso_bntsm": "ESO-BNTSM",
    "backstepping": "ESO-backstepping",
    "eso_bftsm_robust": "ESO-BFTSM (robust)",
    "backstepping_noeso": "backstepping",
    "pid": "PID",
}
#: one colour per controller (matplotlib's tab10, as hex), for figures and comparison recordings
COLOURS = {
    "eso_bftsm": "#1f77b4",
    "eso_bftsm_robust": "#ff7f0e",
    "eso_bntsm": "#2ca02c",
    "backstepping": "#d62728",
    "backstepping_noeso": "#9467bd",
    "pid": "#8c564b",
}
#: colours for anything else compared (other controllers, other factors), in turn
OTHER_COLOURS = ("#e377c2", "#7f7f7f", "#bcbd22", "#17becf")


def colour(key: str, i: int = 0) -> str:
    """The colour of controller ``key``, or the i-th of the others."""
    return COLOURS.get(key, OTHER_COLOURS[i % len(OTHER_COLOURS)])


#: readable headers, with units, of the usual swept keys
KEY_LABELS = {
    "waves.Hs": "Hs [m]",
    "waves.chi_deg": "wave direction [deg]",
    "ship.speed": "speed [m/s]",
    "ship.rate_max_deg_s": "rudder rate limit [deg/s]",
    "ship.model": "truth plant",
    "sim.dt": "dt [s]",
    "sim.Ts": "Ts [s]",
    "mc.runs": "replicates",
}
