"""shipmc: batch Monte-Carlo simulation of ship trajectory-tracking control.

The Python API (``shipmc.running.api``): :func:`simulate`, :func:`trace`, :func:`sweep`, :func:`compare`,
:func:`compose`; measured trials: :func:`read_trial`, :func:`replay`, :func:`identify`, :func:`fit_mmg`;
input errors raise :class:`ConfigError`.  The command line: ``shipmc`` or ``python -m shipmc``.
"""

from shipmc.base.errors import ConfigError

__version__ = "0.2.0"
__all__ = [
    "ConfigError",
    "compare",
    "compose",
    "fit_mmg",
    "identify",
    "read_trial",
    "replay",
    "simulate",
    "sweep",
    "trace",
]


def __getattr__(name):
    # the API on first use: importing the package stays light, so that the command line
    # (shipmc.__main__) sets its signals before numpy, pandas and Hydra load
    if name in __all__:
        from shipmc.running import api

        globals().update({n: getattr(api, n) for n in __all__ if n != "ConfigError"})
        return globals()[name]
    raise AttributeError(f"module 'shipmc' has no attribute {name!r}")
