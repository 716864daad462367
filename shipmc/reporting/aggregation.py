"""Aggregation: statistics of a job's replicates and of whole sweeps (pandas).

Diverged replicates have NaN performance metrics (see ``metrics``); they are counted in
``n_diverged`` and never enter the statistics.  Confidence intervals are percentile bootstraps of
the mean (2000 resamples, fixed seed, so the tables are reproducible; above 20,000 values the
normal interval, :func:`bootstrap_ci`); paired comparisons use
common random numbers: replicate i of controller A against replicate i of controller B.
"""

from __future__ import annotations

import logging
import re
from pathlib import Path

import numpy as np
import pandas as pd
from omegaconf import OmegaConf

from shipmc.base import labels
from shipmc.base.errors import ConfigError
from shipmc.reporting import tables, typeset
from shipmc.reporting.tables import TABLE_METRICS
from shipmc.simulation.metrics import CATALOGUE
from shipmc.storage import files, manifest
from shipmc.storage.files import write_csv

log = logging.getLogger("shipmc")

STATUS_COLUMNS = ("replicate", "status", "diverged_reason", "t_diverged_s", "duration_s")

#: the metrics a job's printed summary shows (``metrics.CATALOGUE``)
HEADLINE = tuple(m for m, (_, headline) in CATALOGUE.items() if headline)


#: the metrics paired.csv tests: the tables', but the track-locked part (``tables.UNPAIRED``: its
#: paired differences would be one number repeated, no sample)
PAIRED_METRICS = tuple(m for m in TABLE_METRICS if m not in tables.UNPAIRED)

#: columns of a sweep's replicates that label a row, not measure it
LABEL_COLUMNS = ("job",)


def metric_columns(df: pd.DataFrame):
    skip = (*STATUS_COLUMNS, *LABEL_COLUMNS)
    return [c for c in df.columns if c not in skip and pd.api.types.is_numeric_dtype(df[c])]


def summarise(df: pd.DataFrame) -> pd.DataFrame:
    """One row per metric of a job: the statistics of :func:`cell_summary` with nothing swept,
    and n_ok (replicates that did not diverge)."""
    out = cell_summary(df, [])
    out.insert(out.columns.get_loc("n_diverged"), "n_ok", int((df["status"] != "diverged").sum()))
    return out


# -- sweeps -------------------------------------------------------------------------------------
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
    """The overrides of one job as {key: value} (group choices under the group name): from its
    manifest, else (a folder written before manifests) Hydra's ``.hydra/overrides.yaml``."""
    m = manifest.read(job_dir)
    if m is not None:
        lines = m["overrides"]
    else:
        f = job_dir / ".hydra" / "overrides.yaml"
        lines = OmegaConf.load(f) if f.exists() else []
    out = {}
    for line in lines:
        key, _, value = str(line).partition("=")
        out[key.lstrip("+~")] = value
    return out


def default_of(job_dir: Path, key: str) -> str | None:
    """What a job that did not override ``key`` ran with: a config group's option (its manifest's
    ``choices``), else the value at the key's path in its resolved config.yaml (jobs of two runs in
    one folder: the other's swept key is this one's default); None where neither says."""
    choices = (manifest.read(job_dir) or {}).get("choices", {})
    if key in choices:
        return choices[key]
    value = OmegaConf.select(OmegaConf.create(_load_config(job_dir / files.CONFIG)), key)
    return None if value is None or OmegaConf.is_config(value) else str(value)


def collect(sweep_dir) -> pd.DataFrame:
    """Every finished job's metrics under ``sweep_dir``, with the swept parameters as columns.

    A job counts as finished when its manifest agrees with its metrics.csv (``shipmc.storage.manifest``);
    a damaged job (a metrics.csv that is truncated, edited or without its manifest) is left out,
    logged by name and listed in ``attrs["damaged"]`` (``resume=true`` reruns it).  A folder
    written before manifests existed (no manifest.json in any job) is read as it is."""
    sweep_dir = Path(sweep_dir)
    frames, overrides, damaged, configs, done = [], [], [], [], []
    jobs = files.job_folders(sweep_dir)
    legacy = jobs and not any((j / manifest.NAME).exists() for j in jobs)
    for job in jobs:
        if not legacy and manifest.state(job) != "finished":
            damaged.append(job.name)
            log.warning(
                "%s: damaged (metrics.csv or config.yaml does not match its manifest, or it has none): left out", job
            )
            continue
        df = files.read_metrics(job)
        if legacy and (why := _not_whole(job, df)):
            damaged.append(job.name)
            log.warning("%s: damaged (%s): left out", job, why)
            continue
        df.insert(0, "job", job_number(job.name))
        frames.append(df)
        done.append(job)
        overrides.append(job_overrides(job))
        configs.append(job / files.CONFIG)
    if not frames:
        raise FileNotFoundError(f"{sweep_dir}: no finished job (no */metrics.csv with its manifest)")
    # a metric a job has no column for does not apply to it (no sliding variable, no ESO)
    every = set().union(*(metric_columns(df) for df in frames))
    absent = {df["job"].iat[0]: every - set(df.columns) for df in frames if len(df)}
    # resume=true and Hydra's own settings say how a job ran, not what it computed
    keys = sorted({k for o in overrides for k in o if k != "resume" and not k.startswith("hydra")})
    swept = [k for k in keys if len({o.get(k) for o in overrides}) > 1]
    # what every job shares (e.g. controller=eso_bntsm held through a waves sweep): recorded, not lost
    constant = {k: overrides[0][k] for k in keys if k not in swept and all(k in o for o in overrides)}
    for df, o, job in zip(frames, overrides, done, strict=True):
        for j, k in enumerate(swept):
            value = o[k] if k in o else default_of(job, k)
            if value is None:  # a folder from before manifests recorded choices: no cell to put it in
                raise ConfigError(
                    f"{job}: its manifest does not say which {k} it ran (written before shipmc recorded the "
                    f"config groups' choices), and other jobs in {sweep_dir} set {k}; allowed: jobs that "
                    f"all set {k} or record it: rerun this one, or aggregate its run's folder apart"
                )
            df.insert(1 + j, k, value)
    out = pd.concat(frames, ignore_index=True)
    for k in swept:  # numbers as numbers, so tables sort 1, 2, 10 and not 1, 10, 2
        conv = pd.to_numeric(out[k], errors="coerce")
        if conv.notna().all():
            out[k] = conv
    out.attrs["swept"] = swept
    out.attrs["damaged"] = damaged
    out.attrs["absent"] = absent
    # the first job's resolved config (the captions' words) and each controller's class (its label)
    first: dict = {}
    for o, f in zip(overrides, configs, strict=True):
        first.setdefault(o.get("controller"), f)
    out.attrs["config"] = _load_config(configs[0])
    out.attrs["choices"] = (manifest.read(done[0]) or {}).get("choices", {})  # its config groups' options
    out.attrs["targets"] = {
        k: (_load_config(f).get("controller") or {}).get("_target_") for k, f in first.items() if k is not None
    }
    # what changes no number (where results and recordings go) stays out of the captions
    out.attrs["constant"] = {
        k: v for k, v in constant.items() if k not in ("sweep", "resume") and not k.startswith(("record", "hydra"))
    }
    return out


def job_number(folder: str):
    """A sweep job's number from its folder name (``3_controller=pid`` or ``3``: Hydra's job
    number, as missing.csv gives it), or the name itself for a folder named otherwise."""
    m = re.match(r"(\d+)(?:_|$)", folder)
    return int(m[1]) if m else folder


def _load_config(path: Path) -> dict:
    """A job's resolved config.yaml as a dict ({} for a folder written without one)."""
    return files.config_dict(path) if path.exists() else {}


#: a replicate's status in metrics.csv (``shipmc.simulation.monitor``)
STATUSES = ("ok", "done", "diverged")


def _not_whole(job: Path, df: pd.DataFrame) -> str:
    """Why a job without a manifest (written before manifests) cannot be read as whole, or "": every
    status column, a known status on every row, replicates 0 .. mc.runs - 1 each once (a truncated
    file loses rows or ends in a partial one)."""
    missing = [c for c in STATUS_COLUMNS if c not in df.columns]
    if missing:
        return f"no column {', '.join(missing)}"
    if not df["status"].isin(STATUSES).all():
        return f"row {int((~df['status'].isin(STATUSES)).to_numpy().argmax()) + 1} has no known status"
    cfg = next((f for f in (job / files.CONFIG, job / ".hydra" / files.CONFIG) if f.exists()), None)
    runs = (files.config_dict(cfg).get("mc") or {}).get("runs", len(df)) if cfg is not None else len(df)
    if sorted(df["replicate"].tolist()) != list(range(runs)):
        return f"{len(df)} rows for the {runs} replicates of mc.runs"
    return ""


def cell_summary(rep: pd.DataFrame, swept) -> pd.DataFrame:
    """Per sweep cell and metric: n, n_diverged, n_undefined (replicates that did not diverge but
    have no value, e.g. never settled), mean, std, 95% bootstrap CI, p5, p50, p95."""
    rows = []
    absent = rep.attrs.get("absent", {})
    groups = rep.groupby(list(swept), sort=True, dropna=False) if swept else [((), rep)]
    for key, g in groups:
        key = key if isinstance(key, tuple) else (key,)
        ok = g["status"] != "diverged"
        jobs = g["job"].unique() if "job" in g else []
        for c in metric_columns(g):
            if c in swept or (len(jobs) and all(c in absent.get(j, ()) for j in jobs)):
                continue  # swept, or not a metric of this cell's controller (no row: a dash in the tables)
            v = g.loc[ok, c].to_numpy(float)
            n_undefined = int((~np.isfinite(v)).sum())  # e.g. never settled: not a number to average
            v = v[np.isfinite(v)]
            lo, hi = bootstrap_ci(v)
            q = np.percentile(v, [5, 50, 95]) if v.size else [np.nan] * 3
            rows.append(
                {
                    **dict(zip(swept, key)),
                    "metric": c,
                    "n": v.size,
                    "n_diverged": int((~ok).sum()),
                    "n_undefined": n_undefined,
                    "mean": v.mean() if v.size else np.nan,
                    "std": v.std(ddof=1) if v.size > 1 else np.nan,
                    "ci_lo": lo,
                    "ci_hi": hi,
                    "p5": q[0],
                    "p50": q[1],
                    "p95": q[2],
                }
            )
    return in_order(pd.DataFrame(rows))


def wilson(k: int, n: int):
    """Wilson score interval (:data:`CONFIDENCE`) of a binomial proportion k / n; NaN for n = 0."""
    from scipy.stats import norm

    if n == 0:
        return np.nan, np.nan
    z = norm.ppf(0.5 + CONFIDENCE / 2)
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * np.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return centre - half, centre + half


def cell_table(rep: pd.DataFrame, keys, metrics) -> pd.DataFrame:
    """:func:`cell_summary` of ``metrics`` laid out one row per cell (the ``keys`` columns, in the
    order they first appear): n (replicates), n_diverged, the failure rate with its Wilson interval
    (:func:`wilson`), and each metric's mean and CI over the replicates that did not diverge as
    ``m``, ``m_ci_lo``, ``m_ci_hi`` (NaN where the metric does not apply)."""
    keys = list(keys)
    present = [m for m in metrics if m in rep]
    stats = cell_summary(rep[[*keys, "status", *present]], keys).set_index([*keys, "metric"])
    rows = []
    for key, g in rep.groupby(keys, sort=False):
        key = key if isinstance(key, tuple) else (key,)
        n, k = len(g), int((g.status == "diverged").sum())
        lo, hi = wilson(k, n)
        row = dict(zip(keys, key, strict=True))
        row.update(n=n, n_diverged=k, failure_rate=k / n, failure_ci_lo=lo, failure_ci_hi=hi)
        for m in metrics:
            s = stats.loc[(*key, m)] if (*key, m) in stats.index else None
            row.update(
                {m: np.nan, f"{m}_ci_lo": np.nan, f"{m}_ci_hi": np.nan}
                if s is None
                else {m: s["mean"], f"{m}_ci_lo": s["ci_lo"], f"{m}_ci_hi": s["ci_hi"]}
            )
        rows.append(row)
    return pd.DataFrame(rows)


def in_order(df: pd.DataFrame, col: str = "controller") -> pd.DataFrame:
    """``df``'s rows with its controllers in the one order (``labels.order``), stable otherwise."""
    if col not in df or df.empty:
        return df
    rank = {k: i for i, k in enumerate(labels.order(df[col]))}
    return df.iloc[np.argsort(df[col].map(rank).to_numpy(), kind="stable")].reset_index(drop=True)


def paired_differences(A: pd.DataFrame, B: pd.DataFrame, metric: str) -> np.ndarray:
    """A - B of ``metric`` on common random numbers: replicate i against replicate i, over the
    replicates both hold and neither diverged (non-finite differences dropped)."""
    A, B = A.set_index("replicate"), B.set_index("replicate")
    both = A.index.intersection(B.index)
    ok = (A.loc[both, "status"] != "diverged").to_numpy() & (B.loc[both, "status"] != "diverged").to_numpy()
    d = (A.loc[both[ok], metric] - B.loc[both[ok], metric]).to_numpy(float)
    return d[np.isfinite(d)]


def paired_comparisons(rep: pd.DataFrame, swept, label: str = "controller") -> pd.DataFrame:
    """Controller pairs on common random numbers, per cell of the other swept parameters:
    mean paired difference (A - B), its bootstrap CI and the Wilcoxon signed-rank p-value, over the
    replicates where both converged; ``p_fdr_bh``: the p-values adjusted for the number of tests
    of each metric (Benjamini-Hochberg false discovery rate)."""
    if label not in swept:
        return pd.DataFrame()
    from scipy.stats import wilcoxon

    rows = []
    others = [k for k in swept if k != label]
    groups = rep.groupby(others, sort=True) if others else [((), rep)]
    for key, g in groups:
        key = key if isinstance(key, tuple) else (key,)
        names = labels.order(g[label])
        for i, a in enumerate(names):
            for b in names[i + 1 :]:
                A, B = g[g[label] == a], g[g[label] == b]
                for metric in (m for m in PAIRED_METRICS if m in g):  # a sweep of an older version has fewer
                    d = paired_differences(A, B, metric)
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
    out = pd.DataFrame(rows)
    if not out.empty:
        from scipy.stats import false_discovery_control

        # many pairs and cells per metric: Benjamini-Hochberg within each metric's family of tests
        out["p_fdr_bh"] = np.nan
        for _, idx in out.groupby("metric").groups.items():
            p = out.loc[idx, "wilcoxon_p"]
            ok = p.notna()
            if ok.any():
                out.loc[p[ok].index, "p_fdr_bh"] = false_discovery_control(p[ok].to_numpy())
    return out


def aggregate(sweep_dir) -> dict:
    """Write replicates.csv, summary.csv, tables/<name>.{csv,tex,md}, paired.csv and
    controllers.csv (their labels and colours) into
    ``sweep_dir``, from every finished job (complete or partial sweeps alike); ``missing``: the
    jobs ``missing.csv`` lists (the Slurm launcher writes it for tasks that ended without
    results), each also logged with its Slurm state and reason."""
    sweep_dir = Path(sweep_dir)
    rep = collect(sweep_dir)
    swept = rep.attrs["swept"]
    summary = cell_summary(rep, swept)
    paired = paired_comparisons(rep, swept)
    paper = tables.paper_tables(summary, swept, targets=rep.attrs.get("targets"), paired=paired)
    write_csv(rep, sweep_dir / files.REPLICATES)
    write_csv(summary, sweep_dir / files.SUMMARY)
    tdir = sweep_dir / files.TABLES
    tdir.mkdir(exist_ok=True)
    earlier = set(TABLE_METRICS) | {"comparison"} | {p.stem for p in tdir.glob(f"{tables.PER_CONTROLLER}*.*")}
    for stale in earlier - set(paper):  # a table an earlier aggregate wrote
        for ext in ("csv", "tex", "md"):
            (tdir / f"{stale}.{ext}").unlink(missing_ok=True)
    for name, (numeric, t) in paper.items():
        write_csv(numeric, tdir / f"{name}.csv")
        caption, notes = tables.caption(name, rep, CONFIDENCE, marked=not paired.empty)
        (tdir / f"{name}.tex").write_text(typeset.to_latex(t, caption, f"tab:{name}", notes))
        (tdir / f"{name}.md").write_text(typeset.to_markdown(t, caption, notes))
    if not paired.empty:
        write_csv(paired, sweep_dir / files.PAIRED)
    if "controller" in rep:  # names, colours and order of the controllers, for the figures
        write_csv(tables.controller_names(rep["controller"], rep.attrs.get("targets")), sweep_dir / files.CONTROLLERS)
    # jobs the launcher saw end without results (shipmc.running.launching): reported, never dropped silently
    path = sweep_dir / files.MISSING
    missing = pd.read_csv(path) if path.exists() else pd.DataFrame()
    for m in missing.itertuples():
        slurm = f" (Slurm {m.slurm_job})" if "slurm_job" in missing else ""
        log.warning("job #%d%s is missing: it ended %s (%s)", m.job, slurm, m.state, m.reason)
    return {"replicates": rep, "summary": summary, "tables": paper, "paired": paired, "missing": missing}
