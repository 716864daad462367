"""Names, colours and the order shown to people: one label, one colour and one place in the order
per controller, readable headers of swept keys.  Tables (``aggregation``), figures (``pipelines``),
the job's summary line and comparison recordings (``comparison``) take them from here, so a
controller looks the same, and comes in the same place, everywhere.

A controller of your own (``docs/extending.md``) declares its label and colour as class
attributes ``label`` and ``colour`` (hex); without them it is shown under its config key.
"""

from __future__ import annotations

import importlib

#: the built-in controllers, key (config option, CSV value) -> (label, colour), in the order of the
#: comparison preset (conf/sweep/controllers.yaml), which tables, figures and recordings follow.
#: A label names its own key's controller only: ``backstepping`` has the ESO, ``backstepping_noeso``
#: does not, and no label is another controller's key.  Colours: matplotlib's tab10, as hex.
CONTROLLERS = {
    "eso_bftsm": ("ESO-BFTSM", "#1f77b4"),
    "eso_bntsm": ("ESO-BNTSM", "#2ca02c"),
    "backstepping": ("ESO-backstepping", "#d62728"),
    "backstepping_noeso": ("backstepping (no ESO)", "#9467bd"),
    "pid": ("PID", "#8c564b"),
    "eso_bftsm_robust": ("ESO-BFTSM (robust)", "#ff7f0e"),
}
LABELS = {k: v[0] for k, v in CONTROLLERS.items()}
COLOURS = {k: v[1] for k, v in CONTROLLERS.items()}
#: colours for anything else compared (other controllers, other factors), in turn
OTHER_COLOURS = ("#e377c2", "#7f7f7f", "#bcbd22", "#17becf")
#: the truth plants built in by name (``ship.model``), as tables and captions name them
PLANTS = {"norrbin": "Norrbin", "clarke": "Clarke", "clarke_fin": "Clarke with fin damping", "mmg": "MMG"}
#: the ships of conf/ship by their ``ship.name``, as tables, captions and figures name them
SHIPS = {
    "yulong": "YULONG",
    "kvlcc2": "KVLCC2",
    "kvlcc2_simman": "KVLCC2 (SIMMAN fit)",
    "esso_osaka": "Esso Osaka",
    "esso_osaka_full": "Esso Osaka (trial fit, full scale)",
    "s175": "S175",
    "mariner": "Mariner",
    "frigate": "frigate",
}


def ship(name) -> str:
    """The ship's display name: a built-in's, else its ``ship.name`` as given."""
    return SHIPS.get(str(name), str(name))


def plant(name) -> str:
    """The truth plant's display name (``ship.model``; None: the Norrbin design model)."""
    return PLANTS.get(str(name or "norrbin"), str(name))


def plugin_class(target: str | None):
    """The class named by a ``_target_`` (None if there is none or it cannot be imported)."""
    module, _, name = str(target or "").rpartition(".")
    try:
        return getattr(importlib.import_module(module), name) if module else None
    except (ImportError, AttributeError):
        return None


def label(key: str, target: str | None = None) -> str:
    """The controller's label: the built-in's, else its class's ``label`` attribute, else the key."""
    if key in LABELS:
        return LABELS[key]
    return str(getattr(plugin_class(target), "label", "") or key)


def colour(key: str, i: int = 0, target: str | None = None) -> str:
    """The controller's colour: the built-in's, else its class's ``colour``, else the i-th other."""
    if key in COLOURS:
        return COLOURS[key]
    return str(getattr(plugin_class(target), "colour", "") or OTHER_COLOURS[i % len(OTHER_COLOURS)])


def register(key: str, cls) -> None:
    """A plug-in controller ``key`` of class ``cls`` into :data:`LABELS` and :data:`COLOURS` (its
    class's ``label`` and ``colour``, else the key and the next free colour), so that the pipelines'
    tables and figures that read them name it as the job's summary does."""
    if key not in LABELS:
        LABELS[key] = str(getattr(cls, "label", "") or key)
        COLOURS[key] = str(getattr(cls, "colour", "") or OTHER_COLOURS[len(COLOURS) % len(OTHER_COLOURS)])


def colours(keys, targets=None) -> dict:
    """{key: colour} of the controllers ``keys`` (``targets``: {key: _target_}, for a plug-in's own
    colour): the built-ins' and the plug-ins' own, the others the next of OTHER_COLOURS in turn."""
    keys, targets = order(keys), targets or {}
    others = [k for k in keys if k not in COLOURS]
    return {k: colour(k, others.index(k) if k in others else 0, targets.get(k)) for k in keys}


def order(keys) -> list:
    """``keys`` (controller keys, any iterable) without repeats in the one order: the built-ins as
    in :data:`CONTROLLERS`, then the others as they first come."""
    keys = list(dict.fromkeys(keys))
    known = list(CONTROLLERS)
    return sorted(keys, key=lambda k: (known.index(k) if k in known else len(known), keys.index(k)))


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
