"""A run streamed to its folder (``run --out``, ``ss.run(..., out=DIR)``; issue #18): each chunk's
rows go to Parquet as they come, the result reads them back in blocks, and every figure, table
and file is bit for bit what the same run held in memory gives."""

from __future__ import annotations

import json
import subprocess
import sys
import warnings

import numpy as np
import pandas as pd
import pytest

import swarmsearch as ss
from swarmsearch.stats import column_moments
from swarmsearch.stored import StoredColumns, StoredMatrix

TIMING = ("wall_s", "vehicle_steps_per_s")


def _numbers(result) -> str:
    out = result.to_json_dict()
    for key in TIMING:
        out.pop(key)
    return json.dumps(out)


@pytest.mark.parametrize("seed", range(12))
def test_column_moments_add_rows_as_numpy_does(seed):
    """Per column mean and sd from blocks of rows equal numpy's whole-matrix mean/std (and
    nanmean/nanstd) bit for bit, for integer and real matrices, with NaNs, one column or many."""
    rng = np.random.default_rng(seed)
    rows, width = int(rng.integers(1, 2500)), int(rng.choice([1, 2, 3, 60, 241]))
    matrix = rng.integers(0, 40, (rows, width)).astype(np.uint32) if seed % 3 == 0 else rng.random((rows, width)) * 100
    skip_nan = seed % 3 == 2
    if skip_nan:
        matrix[rng.random(matrix.shape) < 0.2] = np.nan
    parts = np.split(matrix, np.sort(rng.integers(0, rows, 4)))
    mean, sd, n = column_moments(lambda: iter(parts), skip_nan=skip_nan)
    values = matrix.astype(np.float64)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        want_mean = np.nanmean(values, axis=0) if skip_nan else values.mean(axis=0)
        want_sd = (np.nanstd(values, axis=0, ddof=1) if skip_nan else values.std(axis=0, ddof=1)) if rows > 1 \
            else np.zeros(width)
    assert n == rows
    assert np.array_equal(mean, want_mean, equal_nan=True) and np.array_equal(sd, want_sd, equal_nan=True)


CASES = [
    ("surf-zone-thesis", 23, []),
    ("surf-zone-thesis", 17, ["obstacles.count=12"]),
    ("land-puca-thesis", 9, ["mission.duration_s=3600"]),
]


@pytest.mark.parametrize("name, n, overrides", CASES, ids=["lane", "lane-rocks", "land"])
def test_a_stored_run_gives_what_the_run_in_memory_gives(tmp_path, name, n, overrides):
    scenario = ss.scenarios.load(name).with_overrides(overrides)
    held = ss.run(scenario, replications=n, seed=3, chunk=5)
    stored = ss.run(scenario, replications=n, seed=3, chunk=5, out=tmp_path / "stored")
    assert isinstance(stored._curves, StoredMatrix) and isinstance(stored._summary, StoredColumns)
    assert _numbers(stored) == _numbers(held)
    pd.testing.assert_frame_equal(stored.clearance(), held.clearance(), check_exact=True)
    pd.testing.assert_frame_equal(stored.summary, held.summary, check_exact=True)
    pd.testing.assert_frame_equal(stored.curves, held.curves, check_exact=True)
    pd.testing.assert_frame_equal(stored.targets, held.targets, check_exact=True)
    assert stored.has_mapping() == held.has_mapping() == bool(overrides and "obstacles" in overrides[0])
    if held.has_mapping():
        pd.testing.assert_frame_equal(stored.mapping(), held.mapping(), check_exact=True)
        assert np.array_equal(stored.mapped_pct(), held.mapped_pct(), equal_nan=True)
    # the folders: the same files with the same rows
    stored.save(tmp_path / "stored")
    held.save(tmp_path / "held")
    names = sorted(p.name for p in (tmp_path / "held").iterdir())
    assert names == sorted(p.name for p in (tmp_path / "stored").iterdir())
    for file in names:
        mine, theirs = tmp_path / "stored" / file, tmp_path / "held" / file
        if file.endswith(".parquet"):
            pd.testing.assert_frame_equal(pd.read_parquet(mine), pd.read_parquet(theirs), check_exact=True)
        elif file.endswith((".csv", ".toml")):
            assert mine.read_text() == theirs.read_text(), file
    assert _numbers(ss.Result.load(tmp_path / "stored")) == _numbers(held)


def test_run_out_prints_what_run_prints(tmp_path):
    """The CLI: ``run --out --json`` (streamed) and ``run --json`` (in memory) agree."""
    args = ["-n", "12", "--seed", "4", "--no-progress", "--json", "--set", "obstacles.count=5"]

    def run(*more):
        done = subprocess.run([sys.executable, "-m", "swarmsearch", "run", *args, *more],
                              capture_output=True, text=True, timeout=300)
        assert done.returncode == 0, done.stderr[-2000:]
        out = json.loads(done.stdout)
        return {k: v for k, v in out.items() if k not in TIMING}

    assert run("--out", str(tmp_path / "o")) == run()
    assert {"summary.parquet", "curves.parquet", "mapped.parquet", "obstacles.parquet", "mapping.png",
            "run.json"} <= {p.name for p in (tmp_path / "o").iterdir()}


def test_a_stored_run_without_obstacles_writes_no_mapping(tmp_path):
    result = ss.run("surf-zone-thesis", replications=3, seed=1, out=tmp_path / "o")
    assert not result.has_mapping() and result.mapped_pct() is None
    assert not (tmp_path / "o" / "mapped.parquet").exists()
