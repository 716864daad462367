"""Aggregation: statistics of a job's replicates and of whole sweeps (pandas).

Diverged replicates have NaN performance metrics (see ``metrics``); they are counted in
``n_diverged`` and never enter the statistics.  Confidence intervals are percentile bootstraps of
the mean (2000 resamples, fixed seed, so the tables are reproducible; above 20,000 values the
normal interval, :func:`bootstrap_ci`); paired comparisons use
common random numbers: replicate i of controller A against replicate i of controller B.
"""

from __future__ import annotations

import logging
import os
from pathlib import Path

import numpy as np
import pandas as pd
from hydra.experimental.callback import Callback
from omegaconf import DictConfig, OmegaConf

log = logging.getLogger("shipmc")

STATUS_COLUMNS = ("replicate", "status", "diverged_reason", "t_diverged_s", "duration_s")

HEADLINE = (
    "xte_rms_m",
    "xte_max_m",
    "xte_rms_steady_m",
    "settling_time_s",
    "heading_err_rms_deg",
    "rudder_max_deg",
    "rudder_travel_deg",
    "rudder_reversals",
    "s_conv_time_s",
)


def metric_columns(df: pd.DataFrame):
    return [c for c in df.columns if c not in STATUS_COLUMNS and pd.api.types.is_numeric_dtype(df[c])]


def summarise(df: pd.DataFrame) -> pd.DataFrame:
    """One row per metric of a job: the statistics of :func:`cell_summary` with nothing swept,
    and n_ok (replicates that did not diverge)."""
    out = cell_summary(df, [])
    out.insert(out.columns.get_loc("n_diverged"), "n_ok", int((df["status"] != "diverged").sum()))
    return out


# -- sweeps -------------------------------------------------------------------------------------
#: headline metrics of the paper tables, with the label and unit of their columns
TABLE_METRICS = {
    "xte_rms_m": "cross-track RMS [m]",
    "xte_rms_steady_m": "steady cross-track RMS [m]",
    "settling_time_s": "settling time [s]",
    "s_conv_time_s": "sliding-surface convergence [s]",
    "rudder_max_deg": "max rudder [deg]",
    "rudder_travel_deg": "rudder travel [deg]",
    "rudder_reversals": "rudder reversals [-]",
}
CONFIDENCE = 0.95
BOOTSTRAP = 2000


#: above this many values the CI of the mean is the normal (CLT) interval mean +- z s / sqrt(n):
#: there the percentile bootstrap agrees with it to well within its own resampling error
#: (tests/test_sweeps.py), and 2000 resamples of a million values would take minutes per metric
BOOTSTRAP_MAX_N = 20_000


def bootstrap_ci(v: np.ndarray, seed: int = 0):
    """CI of the mean: percentile bootstrap (deterministic: fixed seed) up to
    :data:`BOOTSTRAP_MAX_N` values, the normal interval above."""
    v = v[np.isfinite(v)]
    if v.size < 2:
        return np.nan, np.nan
    if v.size > BOOTSTRAP_MAX_N:
        from scipy.stats import norm

        half = norm.ppf(0.5 + CONFIDENCE / 2) * v.std(ddof=1) / np.sqrt(v.size)
        return v.mean() - half, v.mean() + half
    rng = np.random.default_rng(seed)
    block = max(1, 2_000_000 // v.size)  # resamples per draw: the index block stays ~16 MB
    means = np.concatenate(
        [
            v[rng.integers(0, v.size, (min(block, BOOTSTRAP - i), v.size))].mean(axis=1)
            for i in range(0, BOOTSTRAP, block)
        ]
    )
    lo, hi = np.percentile(means, [50 * (1 - CONFIDENCE), 50 * (1 + CONFIDENCE)])
    return lo, hi


def job_overrides(job_dir: Path) -> dict:
    """The overrides of one Hydra job as {key: value} (group choices under the group name)."""
    f = job_dir / ".hydra" / "overrides.yaml"
    if not f.exists():
        return {}
    out = {}
    for line in OmegaConf.load(f):
        key, _, value = str(line).partition("=")
        out[key.lstrip("+~")] = value
    return out


def collect(sweep_dir) -> pd.DataFrame:
    """Every finished job's metrics under ``sweep_dir``, with the swept parameters as columns.

    A job counts as finished when its metrics.csv exists (it is written last, atomically)."""
    sweep_dir = Path(sweep_dir)
    frames, overrides = [], []
    for m in sorted(sweep_dir.glob("*/metrics.csv")):
        df = pd.read_csv(m)
        df.insert(0, "job", m.parent.name)
        frames.append(df)
        overrides.append(job_overrides(m.parent))
    if not frames:
        raise FileNotFoundError(f"{sweep_dir}: no finished job (no */metrics.csv)")
    keys = sorted({k for o in overrides for k in o})
    swept = [k for k in keys if len({o.get(k) for o in overrides}) > 1]
    for df, o in zip(frames, overrides):
        for j, k in enumerate(swept):
            df.insert(1 + j, k, o.get(k))
    out = pd.concat(frames, ignore_index=True)
    for k in swept:  # numbers as numbers, so tables sort 1, 2, 10 and not 1, 10, 2
        conv = pd.to_numeric(out[k], errors="coerce")
        if conv.notna().all():
            out[k] = conv
    out.attrs["swept"] = swept
    return out


def cell_summary(rep: pd.DataFrame, swept) -> pd.DataFrame:
    """Per sweep cell and metric: n, n_diverged, mean, std, 95% bootstrap CI, p5, p50, p95."""
    rows = []
    groups = rep.groupby(list(swept), sort=True, dropna=False) if swept else [((), rep)]
    for key, g in groups:
        key = key if isinstance(key, tuple) else (key,)
        ok = g["status"] != "diverged"
        for c in metric_columns(g):
            if c in swept:
                continue
            v = g.loc[ok, c].to_numpy(float)
            v = v[np.isfinite(v)]
            lo, hi = bootstrap_ci(v)
            q = np.percentile(v, [5, 50, 95]) if v.size else [np.nan] * 3
            rows.append(
                {
                    **dict(zip(swept, key)),
                    "metric": c,
                    "n": v.size,
                    "n_diverged": int((~ok).sum()),
                    "mean": v.mean() if v.size else np.nan,
                    "std": v.std(ddof=1) if v.size > 1 else np.nan,
                    "ci_lo": lo,
                    "ci_hi": hi,
                    "p5": q[0],
                    "p50": q[1],
                    "p95": q[2],
                }
            )
    return pd.DataFrame(rows)


def _fmt(mean, lo, hi) -> str:
    if not np.isfinite(mean):
        return "n/a"
    half = (hi - lo) / 2 if np.isfinite(lo) else np.nan
    return f"{mean:.4g} ± {half:.2g}" if np.isfinite(half) else f"{mean:.4g}"


def paper_tables(summary: pd.DataFrame, swept, label: str = "controller") -> dict:
    """Wide tables, one per headline metric: rows = the other swept values, columns = controllers
    (or the single run), cells "mean ± CI half-width"."""
    cols = label if label in swept else None
    rows = [k for k in swept if k != label]
    out = {}
    for metric in TABLE_METRICS:
        s = summary[summary.metric == metric].copy()
        if s.empty:
            continue
        s["cell"] = [_fmt(m, lo, hi) for m, lo, hi in zip(s["mean"], s.ci_lo, s.ci_hi)]
        if cols and rows:
            t = s.pivot_table(index=rows, columns=cols, values="cell", aggfunc="first")
        elif cols:
            t = s.set_index(cols)[["cell"]].T.rename(index={"cell": metric})
        elif rows:
            t = s.set_index(rows)[["cell"]].rename(columns={"cell": metric})
        else:
            t = s[["cell"]].rename(columns={"cell": metric})
        t.columns.name = None
        out[metric] = t
    return out


def paired_comparisons(rep: pd.DataFrame, swept, label: str = "controller") -> pd.DataFrame:
    """Controller pairs on common random numbers, per cell of the other swept parameters:
    mean paired difference (A - B), its bootstrap CI and the Wilcoxon signed-rank p-value, over the
    replicates where both converged."""
    if label not in swept:
        return pd.DataFrame()
    from scipy.stats import wilcoxon

    rows = []
    others = [k for k in swept if k != label]
    groups = rep.groupby(others, sort=True) if others else [((), rep)]
    for key, g in groups:
        key = key if isinstance(key, tuple) else (key,)
        names = sorted(g[label].unique())
        for i, a in enumerate(names):
            for b in names[i + 1 :]:
                A = g[g[label] == a].set_index("replicate")
                B = g[g[label] == b].set_index("replicate")
                both = A.index.intersection(B.index)
                ok = (A.loc[both, "status"] != "diverged") & (B.loc[both, "status"] != "diverged")
                both = both[ok.to_numpy()]
                for metric in TABLE_METRICS:
                    d = (A.loc[both, metric] - B.loc[both, metric]).to_numpy(float)
                    d = d[np.isfinite(d)]
                    lo, hi = bootstrap_ci(d)
                    p = wilcoxon(d).pvalue if d.size >= 6 and np.any(d != 0) else np.nan
                    rows.append(
                        {
                            **dict(zip(others, key)),
                            "A": a,
                            "B": b,
                            "metric": metric,
                            "n_pairs": d.size,
                            "mean_diff": d.mean() if d.size else np.nan,
                            "ci_lo": lo,
                            "ci_hi": hi,
                            "wilcoxon_p": p,
                        }
                    )
    return pd.DataFrame(rows)


def aggregate(sweep_dir) -> dict:
    """Write replicates.csv, summary.csv, tables/<metric>.{csv,tex,md} and paired.csv into
    ``sweep_dir``, from every finished job (complete or partial sweeps alike); ``missing``: the
    jobs ``missing.csv`` lists (the Slurm launcher writes it for tasks that ended without
    results), each also logged with its Slurm state and reason."""
    sweep_dir = Path(sweep_dir)
    rep = collect(sweep_dir)
    swept = rep.attrs["swept"]
    summary = cell_summary(rep, swept)
    tables = paper_tables(summary, swept)
    paired = paired_comparisons(rep, swept)
    write_csv(rep, sweep_dir / "replicates.csv")
    write_csv(summary, sweep_dir / "summary.csv")
    tdir = sweep_dir / "tables"
    tdir.mkdir(exist_ok=True)
    for metric, t in tables.items():
        t.to_csv(tdir / f"{metric}.csv")
        caption = f"{TABLE_METRICS[metric]}: mean ± {CONFIDENCE:.0%} CI half-width"
        tex_caption = caption.replace("%", r"\%").replace("±", r"$\pm$")
        tex = t.to_latex(escape=True, caption=tex_caption, label=f"tab:{metric}")
        (tdir / f"{metric}.tex").write_text(tex.replace("±", r"$\pm$"))
        (tdir / f"{metric}.md").write_text(f"**{caption}**\n\n" + t.to_markdown() + "\n")
    if not paired.empty:
        write_csv(paired, sweep_dir / "paired.csv")
    # jobs a cluster launcher saw end without results (shipmc.slurm): reported, never dropped silently
    path = sweep_dir / "missing.csv"
    missing = pd.read_csv(path) if path.exists() else pd.DataFrame()
    for m in missing.itertuples():
        log.warning("job #%d is missing: Slurm %s ended %s (%s)", m.job, m.slurm_job, m.state, m.reason)
    return {"replicates": rep, "summary": summary, "tables": tables, "paired": paired, "missing": missing}


def write_csv(df: pd.DataFrame, path: Path) -> None:
    """Atomic: a reader never sees half a file."""
    tmp = path.with_suffix(path.suffix + ".tmp")
    df.to_csv(tmp, index=False)
    os.replace(tmp, path)


class AggregateCallback(Callback):
    """Hydra callback: aggregate the sweep folder when a multirun ends."""

    def on_multirun_end(self, config: DictConfig, **kwargs) -> None:
        out = aggregate(config.hydra.sweep.dir)
        n_jobs = out["replicates"]["job"].nunique()
        log.info("aggregated %d jobs into %s", n_jobs, config.hydra.sweep.dir)
