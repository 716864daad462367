"""Aggregation: per-metric statistics of a batch of replicates (pandas).

Diverged replicates have NaN performance metrics (see ``metrics``); they are counted in
``n_diverged`` and never enter the statistics.
"""
from __future__ import annotations

import numpy as np
import pandas as pd

STATUS_COLUMNS = ("replicate", "status", "diverged_reason", "t_diverged_s", "duration_s")

HEADLINE = ("xte_rms_m", "xte_max_m", "xte_rms_steady_m", "settling_time_s", "heading_err_rms_deg",
            "rudder_max_deg", "rudder_travel_deg", "rudder_reversals", "s_conv_time_s")


def metric_columns(df: pd.DataFrame):
    return [c for c in df.columns if c not in STATUS_COLUMNS and pd.api.types.is_numeric_dtype(df[c])]


def summarise(df: pd.DataFrame) -> pd.DataFrame:
    """One row per metric: mean, std, p5, p50, p95 over the non-diverged replicates that have a
    value, n (replicates with a value), n_ok, n_diverged."""
    ok = df["status"] != "diverged"
    rows = []
    for c in metric_columns(df):
        v = df.loc[ok, c].to_numpy(float)
        v = v[np.isfinite(v)]
        q = np.percentile(v, [5, 50, 95]) if v.size else [np.nan] * 3
        rows.append(dict(metric=c, mean=v.mean() if v.size else np.nan,
                         std=v.std(ddof=1) if v.size > 1 else np.nan,
                         p5=q[0], p50=q[1], p95=q[2], n=v.size,
                         n_ok=int(ok.sum()), n_diverged=int((~ok).sum())))
    return pd.DataFrame(rows)
