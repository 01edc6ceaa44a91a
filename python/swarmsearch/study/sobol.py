"""First-order and total Sobol indices of a Saltelli design (issue #28; ``[sample] method =
"saltelli"``, :mod:`.design`), from the per-cell means, by ``scipy.stats.sobol_indices`` given
the precomputed outputs (its ``func`` as a dict of ``f_A``, ``f_B``, ``f_AB``; Saltelli et al.
2010's estimators, Table 2 (b) and (f)).

* **First-order index** S1 of an axis: the share of the measure's variance over the box that the
  axis explains alone (the variance of the measure's mean given that axis).
* **Total index** ST: the share it takes part in, with every interaction (the expected variance
  left when every other axis is fixed). ST - S1 is the axis's share through interactions; an
  axis with ST near 0 can be fixed anywhere in its range.

Each cell mean carries the replications' sampling noise, which the indices read as variance of
the model (more replications per cell make it smaller): an axis that changes nothing gets S1 =
ST = 0 exactly with common random numbers (its AB cells are the A cells, replication for
replication), but the indices of a measure that barely varies over the box are mostly noise. The 95% half-widths are
1.96 bootstrap standard errors over the design's rows (``BOOTSTRAP`` resamples, a fixed seed: the
same table every time).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

BOOTSTRAP = 400  # resamples of the design's rows for the indices' standard errors
BOOTSTRAP_SEED = 20_100  # fixed: a report is the same every time it is written
COLUMNS = ("s1", "s1_ci95", "st", "st_ci95")


def is_saltelli(design: Mapping[str, Any] | None) -> bool:
    """Whether a manifest's design (``StudyData.design``) is the Saltelli layout."""
    return isinstance(design, Mapping) and design.get("method") == "saltelli"


def _indices(f_a: np.ndarray, f_b: np.ndarray, f_ab: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """S1 and ST (each outputs x axes) of ``f_a``, ``f_b`` (outputs x rows) and ``f_ab`` (axes x
    outputs x rows): scipy's estimators, every output (resample) in one call."""
    from scipy.stats import sobol_indices

    result = sobol_indices(func={"f_A": f_a, "f_B": f_b, "f_AB": f_ab}, n=f_a.shape[-1])
    shape = (f_a.shape[0], f_ab.shape[0])
    return np.reshape(result.first_order, shape), np.reshape(result.total_order, shape)


def sobol_table(values: np.ndarray, design: Mapping[str, Any]) -> dict[str, dict[str, float]]:
    """Per axis path (the design's ranges, in order): ``s1``, ``s1_ci95``, ``st``, ``st_ci95``, from
    ``values``: the measure at every cell of the design, in cell order (A, B, AB_1 .. AB_d). Empty
    when a value is missing (a cell not run yet) or the measure does not vary."""
    paths = [str(r[0]) for r in design["ranges"]]
    n, d = int(design["points"]), len(paths)
    y = np.asarray(values, dtype=np.float64)
    if len(y) != n * (d + 2) or not np.isfinite(y).all() or float(np.var(y[: 2 * n])) == 0.0:
        return {}
    f_a, f_b, f_ab = y[:n], y[n:2 * n], y[2 * n:].reshape(d, n)
    rows = np.vstack([np.arange(n), np.random.default_rng(BOOTSTRAP_SEED).integers(0, n, (BOOTSTRAP, n))])
    keep = np.var(np.hstack([f_a[rows], f_b[rows]]), axis=1) > 0.0  # a resample of one value: no variance
    rows = rows[keep]
    s1, st = _indices(f_a[rows], f_b[rows], f_ab[:, rows])  # row 0: the design itself; then the resamples
    if len(rows) > 2:
        se1, set_ = np.std(s1[1:], axis=0, ddof=1), np.std(st[1:], axis=0, ddof=1)
    else:
        se1 = set_ = np.full(d, np.nan)
    return {path: {"s1": float(s1[0, i]), "s1_ci95": float(1.96 * se1[i]), "st": float(st[0, i]),
                   "st_ci95": float(1.96 * set_[i])} for i, path in enumerate(paths)}
