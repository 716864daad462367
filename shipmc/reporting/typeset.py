r"""The paper tables typeset: LaTeX a two-column page takes as it is, and Markdown; a cell is
its text, ``mean [lo, hi]`` with an optional mark and ``(k/n note)``, bold where wrapped in
:data:`BEST`.

LaTeX layout, for IEEEtran's two-column page (\columnwidth = 252 pt = 3.5 in, \textwidth = 516 pt =
7.16 in) at ``\footnotesize``, booktabs rules, ``\centering``:

==============================  ==============================================================
estimated width                 environment
==============================  ==============================================================
<= 252 pt                       ``table`` (one column)
<= 516 pt                       ``table*`` (both columns)
wider                           ``table*`` with the data columns split over several tabulars,
                                each repeating the row labels
==============================  ==============================================================

The width is counted, not typeset: 4.6 pt per character (Computer Modern at 8 pt: digits 4.25 pt,
lower case 2.4-6.8 pt, mean about 4.3 pt), notes at ``\scriptsize`` 0.8 of that, plus
2 \tabcolsep = 12 pt per column.  ``tests/test_tables.py`` typesets the tables with LaTeX where
it is installed and checks that no line is overfull.  A cell's failure note (``3/8 failed``) goes
on a second line of the cell, a long header over two lines.
"""

from __future__ import annotations

import re

import pandas as pd

COLUMN_PT = 252.0  #: IEEEtran \columnwidth [pt]
PAGE_PT = 516.0  #: IEEEtran \textwidth [pt]
CHAR_PT = 4.6  #: a character at \footnotesize, counted generously [pt]
NOTE_SCALE = 0.8  #: \scriptsize against \footnotesize
COLSEP_PT = 12.0  #: 2 \tabcolsep [pt]
#: the bold of a cell, as Markdown writes it (``**7.2 [6.6, 7.7]**``): ``\textbf`` in LaTeX
BEST = "**"

_ESCAPE = {c: "\\" + c for c in "&%$#_{}"} | {"~": r"\textasciitilde{}", "^": r"\textasciicircum{}"}
_ESCAPE |= {"\\": r"\textbackslash{}", "—": "---", "≥": r"$\geq$", "±": r"$\pm$", "|": r"\textbar{}"}
_ESCAPE |= {"<": r"$<$", ">": r"$>$", "²": r"$^2$"}  # not in OT1: "<" prints as an inverted "!"


def esc(text) -> str:
    """``text`` with LaTeX's special characters escaped."""
    return "".join(_ESCAPE.get(c, c) for c in str(text))


def _unbold(text: str) -> tuple[str, bool]:
    """(text without the bold marks, whether it had them)."""
    n = len(BEST)
    bold = len(text) > 2 * n and text.startswith(BEST) and text.endswith(BEST)
    return (text[n:-n] if bold else text), bold


def split_note(cell) -> tuple[str, str]:
    """(value, note) of a cell's text: ``9.7 [9.0, 10.5] (1/8 failed)`` -> the value and ``1/8 failed``."""
    m = re.fullmatch(r"(.*?) \((\d+/\d+ .*)\)", str(cell))
    return (m[1], m[2]) if m else (str(cell), "")


def _cell_lines(cell, compact: bool) -> tuple[list[str], str]:
    """(lines, note) of a cell: ``9.7 [9.0, 10.5] (1/8 failed)`` -> ``["9.7 [9.0, 10.5]"]``,
    ``1/8 failed``; compact: the CI under the mean, ``["9.7", "[9.0, 10.5]"]``; a bold cell
    (:data:`BEST`) bold on each line (its width counted with the marks: bold is wider)."""
    value, note = split_note(cell)
    value, bold = _unbold(value)
    ci = re.fullmatch(r"(\S+) (\[.*\]\S*)", value) if compact else None  # a mark stays with the CI
    lines = [ci[1], ci[2]] if ci else [value]
    return ([f"{BEST}{x}{BEST}" for x in lines] if bold else lines), note


def _header_lines(text) -> list[str]:
    """A header over two lines at the space nearest its middle (one line if it has no space)."""
    words = str(text).split(" ")
    if len(words) < 2:
        return [str(text)]
    cuts = [(abs(len(" ".join(words[:i])) - len(" ".join(words[i:]))), i) for i in range(1, len(words))]
    i = min(cuts)[1]
    return [" ".join(words[:i]), " ".join(words[i:])]


def _width(lines, scale=1.0) -> float:
    return max((len(s) for s in lines), default=0) * CHAR_PT * scale


def _row_lines(key, compact: bool) -> list[list[str]]:
    keys = list(key) if isinstance(key, tuple) else [key]
    return [_header_lines(k) if compact else [str(k)] for k in keys]


def column_widths(t: pd.DataFrame, compact: bool = False) -> list[float]:
    """The estimated width [pt] of each column of ``t``'s LaTeX table, row labels first, each
    with its 2 \\tabcolsep: the widest of its header lines, its values and (smaller) its notes;
    compact: the CI under the mean and the row labels over two lines."""
    out = []
    rows = [_row_lines(k, compact) for k in t.index]
    for level, name in enumerate(t.index.names):
        out.append(max(_width(_header_lines(name or "")), max(_width(r[level]) for r in rows)) + COLSEP_PT)
    for c in t.columns:
        cells = [_cell_lines(v, compact) for v in t[c]]
        w = max(
            _width(_header_lines(c)),
            max(_width(lines) for lines, _ in cells),
            _width((note for _, note in cells), NOTE_SCALE),
        )
        out.append(w + COLSEP_PT)
    return out


def _chunks(t: pd.DataFrame, compact: bool) -> list[list]:
    """The data columns in groups whose tabular (with the row labels) fits the page width."""
    w = column_widths(t, compact)
    rows_w, data = sum(w[: t.index.nlevels]), w[t.index.nlevels :]
    chunks, cur, used = [], [], rows_w
    for c, cw in zip(t.columns, data, strict=True):
        if cur and used + cw > PAGE_PT:
            chunks.append(cur)
            cur, used = [], rows_w
        cur.append(c)
        used += cw
    return chunks + [cur] if cur else chunks


def _tex(line: str) -> str:
    """A cell's line in LaTeX: escaped, bold where the marks make it so (:data:`BEST`)."""
    inner, bold = _unbold(line)
    return rf"\textbf{{{esc(inner)}}}" if bold else esc(line)


def _stack(lines, note: str = "", align: str = "c") -> str:
    r"""Lines of a cell stacked in a nested tabular (plain LaTeX: no makecell package), the note
    smaller; ``\\{}`` ends a line, so that a line starting with ``[`` is not read as its spacing."""
    lines = [_tex(x) for x in lines if x] + ([r"{\scriptsize " + esc(note) + "}"] if note else [])
    if len(lines) == 1:
        return lines[0]
    return rf"\begin{{tabular}}[c]{{@{{}}{align}@{{}}}}" + r"\\{}".join(lines) + r"\end{tabular}"


def layout(t: pd.DataFrame) -> tuple[str, bool, list[list]]:
    """(environment, compact, column groups) of ``t``'s LaTeX table (the module's table)."""
    for compact in (False, True):
        width = sum(column_widths(t, compact))
        if width <= COLUMN_PT:
            return "table", compact, [list(t.columns)]
        if width <= PAGE_PT:
            return "table*", compact, [list(t.columns)]
    return "table*", True, _chunks(t, True)


def to_latex(t: pd.DataFrame, caption: str, label: str, notes: str = "") -> str:
    """``t`` (row labels in its index, one string per cell) as a booktabs table that fits a column
    or the page: on one line a cell where that fits, else the CI under the mean, else the columns
    split over several tabulars (:func:`layout`)."""
    env, compact, groups = layout(t)
    head = [_stack(_header_lines(n or ""), align="l") for n in t.index.names]
    rows = [_row_lines(k, compact) for k in t.index]
    parts = []
    for cols in groups:
        lines = [
            r"\begin{tabular}{" + "l" * t.index.nlevels + "c" * len(cols) + "}",
            r"\toprule",
            " & ".join(head + [_stack(_header_lines(c)) for c in cols]) + r" \\",
            r"\midrule",
        ]
        for key, (_, r) in zip(rows, t[cols].iterrows(), strict=True):
            cells = [_stack(k, align="l") for k in key] + [_stack(*_cell_lines(v, compact)) for v in r]
            lines.append(" & ".join(cells) + r" \\" + (r" \addlinespace" if compact else ""))  # rows apart
        parts.append("\n".join([*lines, r"\bottomrule", r"\end{tabular}"]))
    return "\n".join(
        [
            rf"\begin{{{env}}}[t]",
            r"\centering",
            r"\footnotesize",
            rf"\caption{{{esc(caption)}}}",
            rf"\label{{{label}}}",
            "\n\\medskip\n".join(parts),
            *([rf"\par\smallskip{{\scriptsize\raggedright {esc(notes)}\par}}"] if notes else []),
            rf"\end{{{env}}}",
            "",
        ]
    )


def to_markdown(t: pd.DataFrame, caption: str, notes: str = "") -> str:
    """``t`` as a Markdown table under its caption, the row labels' names in the header row, its
    notes under it."""
    flat = t.reset_index()
    return f"**{caption}**\n\n" + flat.to_markdown(index=False) + "\n" + (f"\n{notes}\n" if notes else "")
