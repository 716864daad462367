"""Result files written so that a reader never sees half of one: to a temporary name, then renamed.

A failed write (a full disk) leaves neither a partial file nor the temporary file behind.
"""

from __future__ import annotations

import os
from pathlib import Path

import pandas as pd


def write_atomic(path: Path, write) -> None:
    """``write(tmp)`` then rename onto ``path``: a reader never sees half a file, and a failed write
    (a full disk) leaves neither a partial file nor a temp file behind."""
    path = Path(path)
    tmp = path.with_name(path.name + ".tmp" + path.suffix)
    try:
        write(tmp)
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def write_csv(df: pd.DataFrame, path: Path) -> None:
    write_atomic(path, lambda tmp: df.to_csv(tmp, index=False))
