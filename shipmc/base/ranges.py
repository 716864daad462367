"""Ranges: the allowed values of every numeric setting, declared where the setting is declared.

A schema field or a plug-in's constructor parameter carries its range in its annotation::

    Hs: Annotated[float, nonneg("m", "0 = calm sea")] = 3.0
    c1: Annotated[float, positive("1/s")] = 1.0

``OmegaConf`` reads the plain type (``float``) from it, so a wrong type still fails at composition;
:func:`shipmc.assembly.validation.validate` reads the range and refuses a value outside it, naming the key,
the value and the range.  Every numeric field must declare one (a test walks every schema), so a
new setting cannot be added without its constraint.  NaN is outside every range; infinity is
inside only a range that says so (``inf_ok``).  Checks that relate fields (dt <= duration, Ts a
multiple of dt) stay in :mod:`shipmc.assembly.validation`.
"""

from __future__ import annotations

import math
import typing
from dataclasses import dataclass


@dataclass(frozen=True)
class Range:
    """lo < v (or lo <= v), v < hi (or v <= hi); None: unbounded on that side."""

    lo: float | None = None
    hi: float | None = None
    lo_open: bool = False
    hi_open: bool = False
    unit: str = ""
    note: str = ""
    inf_ok: bool = False  #: +inf allowed (an unbounded track)

    def allows(self, v) -> bool:
        if isinstance(v, bool) or not isinstance(v, int | float) or math.isnan(v):
            return False
        if math.isinf(v) and not (self.inf_ok and v > 0):
            return False
        if self.lo is not None and (v <= self.lo if self.lo_open else v < self.lo):
            return False
        return not (self.hi is not None and (v >= self.hi if self.hi_open else v > self.hi))

    def text(self) -> str:
        u = f" {self.unit}" if self.unit else ""
        if self.lo is not None and self.hi is not None:
            s = f"{'(' if self.lo_open else '['}{self.lo:g}, {self.hi:g}{')' if self.hi_open else ']'}{u}"
        elif self.lo is not None:
            s = f"a finite value {'>' if self.lo_open else '>='} {self.lo:g}{u}"
        elif self.hi is not None:
            s = f"a finite value {'<' if self.hi_open else '<='} {self.hi:g}{u}"
        else:
            s = f"a finite number{u}"
        if self.inf_ok:
            s += " or inf"
        return s + (f" ({self.note})" if self.note else "")


def positive(unit: str = "", note: str = "", inf_ok: bool = False) -> Range:
    return Range(lo=0.0, lo_open=True, unit=unit, note=note, inf_ok=inf_ok)


def nonneg(unit: str = "", note: str = "") -> Range:
    return Range(lo=0.0, unit=unit, note=note)


def finite(unit: str = "", note: str = "") -> Range:
    return Range(unit=unit, note=note)


def between(lo, hi, unit: str = "", note: str = "", lo_open: bool = False, hi_open: bool = False) -> Range:
    return Range(lo=lo, hi=hi, lo_open=lo_open, hi_open=hi_open, unit=unit, note=note)


def at_least(lo, unit: str = "", note: str = "") -> Range:
    return Range(lo=lo, unit=unit, note=note)


def range_of(hint) -> Range | None:
    """The Range in an ``Annotated[...]`` hint (also inside ``Optional`` / ``X | None``)."""
    if typing.get_origin(hint) is typing.Annotated:
        return next((m for m in hint.__metadata__ if isinstance(m, Range)), None)
    for arg in typing.get_args(hint):
        r = range_of(arg)
        if r is not None:
            return r
    return None


def is_numeric(hint) -> bool:
    """Whether a field of this type holds numbers (float, int, optional or in a list)."""
    if typing.get_origin(hint) is typing.Annotated:
        hint = typing.get_args(hint)[0]
    if hint in (float, int):
        return True
    return any(is_numeric(a) for a in typing.get_args(hint) if a is not type(None))
