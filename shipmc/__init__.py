"""shipmc: batch Monte-Carlo simulation of ship trajectory-tracking control.

The Python API (``shipmc.api``): :func:`simulate`, :func:`trace`, :func:`sweep`, :func:`compare`,
:func:`compose`;
input errors raise :class:`ConfigError`.  The command line: ``shipmc`` or ``python -m shipmc``.
"""

from .api import compare, compose, simulate, sweep, trace
from .errors import ConfigError

__version__ = "0.2.0"
__all__ = ["ConfigError", "compare", "compose", "simulate", "sweep", "trace"]
