"""Topping a study up: a larger replication count computes only the new replications, and the
folder then holds what one run from scratch at the larger count holds."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pandas as pd
import pyarrow.parquet as pq
import pytest

import swarmsearch as ss
from conftest import TESTS, cli
from swarmsearch.study import StudyError, load_study
from swarmsearch.study.data import open_study
from swarmsearch.study.run import run_study

SMALL = TESTS / "studies" / "small.toml"  # 2 x 2 cells, 10-minute missions, seed 5


def study_file(path: Path, replications: int) -> Path:
    path.write_text(SMALL.read_text().replace("replications = 12", f"replications = {replications}"))
    return path


def chunk_files(out: Path) -> dict[str, int]:
    folder = out / "data" / "replications"
    return {e.name: e.stat().st_mtime_ns for e in os.scandir(folder) if not e.name.startswith(".")}


def assert_same_values(a: Path, b: Path) -> None:
    """Two study folders hold the same numbers (values, not file names: chunking may differ)."""
    x, y = open_study(a), open_study(b)
    pd.testing.assert_frame_equal(x.replication_rows, y.replication_rows)
    pd.testing.assert_frame_equal(x.curves, y.curves)
    pd.testing.assert_frame_equal(x.target_sums, y.target_sums)
    pd.testing.assert_frame_equal(x.obstacle_rows, y.obstacle_rows)
    pd.testing.assert_frame_equal(x.cell_stats(), y.cell_stats())
    pd.testing.assert_frame_equal(pq.read_table(a / "cells.parquet").to_pandas(),
                                  pq.read_table(b / "cells.parquet").to_pandas())


def exactly_once(out: Path, cells: int, replications: int) -> None:
    folder = out / "data" / "replications"
    rows = pd.concat([pq.read_table(folder / name).to_pandas() for name in sorted(chunk_files(out))])
    counts = rows.groupby(["cell", "replication"]).size()
    assert (counts == 1).all()
    assert set(counts.index) == {(c, r) for c in range(cells) for r in range(replications)}


@pytest.fixture(scope="module")
def fresh12(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("fresh") / "s"
    run_study(load_study(SMALL), out)
    return out


def test_the_hash_leaves_the_count_out():
    assert load_study(SMALL, replications=5).hash == load_study(SMALL).hash
    assert load_study(SMALL, seed=6).hash != load_study(SMALL).hash


def test_a_larger_count_computes_only_the_new_replications(tmp_path, fresh12):
    spec, out = study_file(tmp_path / "s.toml", 6), tmp_path / "out"
    assert cli("study", str(spec), "--out", str(out), "-q", "--no-progress").returncode == 0
    before = chunk_files(out)
    first_hash = open_study(out).hash
    study_file(spec, 12)  # the same study file, a larger count
    done = cli("study", str(spec), "--out", str(out), "-q", "--no-progress")
    assert done.returncode == 0, done.stderr
    after = chunk_files(out)
    assert all(after[name] == mtime for name, mtime in before.items())  # nothing recomputed
    new = [name for name in after if name not in before]
    assert new and all(int(name.split("_r")[1][:7]) >= 6 for name in new)  # only replications 6..11
    assert f"{len(new)} chunks computed" in done.stderr and f"{len(before)} already done" in done.stderr
    assert "topped up from 6 to 12" in done.stderr
    exactly_once(out, 4, 12)
    data = open_study(out)
    assert data.complete and data.replications == 12 and data.hash == first_hash
    assert data.manifest["topups"][-1]["from"] == 6 and data.manifest["topups"][-1]["to"] == 12
    assert_same_values(out, fresh12)  # equals one run from scratch at 12
    direct = ss.run(load_study(SMALL).cells[2].scenario, replications=12, seed=5)
    assert data.result(2).stats() == direct.stats()


def test_a_smaller_count_is_refused_unless_force(tmp_path):
    spec, out = study_file(tmp_path / "s.toml", 8), tmp_path / "out"
    assert cli("study", str(spec), "--out", str(out), "-q", "--no-progress").returncode == 0
    before = chunk_files(out)
    refused = cli("study", str(spec), "--out", str(out), "-n", "4", "-q", "--no-progress")
    assert refused.returncode == 2 and "Traceback" not in refused.stderr
    assert "8 replications" in refused.stderr and "--force" in refused.stderr
    assert chunk_files(out) == before and open_study(out).replications == 8
    forced = cli("study", str(spec), "--out", str(out), "-n", "4", "--force", "-q", "--no-progress")
    assert forced.returncode == 0, forced.stderr
    data = open_study(out)
    assert data.complete and data.replications == 4 and len(data.replication_rows) == 4 * 4


def test_an_interrupted_topup_resumes(tmp_path, fresh12):
    out = tmp_path / "out"
    run_study(load_study(SMALL, replications=5), out)
    assert (out / "cells.parquet").exists()
    seen = []

    def stop(cell, first, count):
        seen.append((cell, first, count))
        if len(seen) == 2:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_study(load_study(SMALL), out, chunk=3, on_chunk=stop)
    data = open_study(out)
    assert not data.complete and data.replications == 12 and not (out / "cells.parquet").exists()
    assert all(first >= 5 for _, first, _ in seen)
    summary = run_study(load_study(SMALL), out, chunk=4)
    assert summary.complete
    exactly_once(out, 4, 12)
    assert_same_values(out, fresh12)


def test_a_folder_from_before_topups_is_recognised_and_topped_up(tmp_path, fresh12):
    out = tmp_path / "old"
    run_study(load_study(SMALL, replications=7), out)
    # make it a format-1 folder, as written before top-ups: the hash had the count in it
    manifest = json.loads((out / "manifest.json").read_text())
    legacy = load_study(SMALL).legacy_hash(7)
    manifest.update(format=1, hash=legacy)
    manifest["content"]["format"] = 1
    (out / "manifest.json").write_text(json.dumps(manifest))
    resumed = run_study(load_study(SMALL, replications=7), out)  # the same count: nothing to do
    assert resumed.chunks_computed == 0 and open_study(out).hash == load_study(SMALL).hash
    (out / "manifest.json").write_text(json.dumps(manifest))  # format 1 again
    topped = run_study(load_study(SMALL), out)
    assert topped.chunks_before == resumed.chunks_total and topped.complete
    assert_same_values(out, fresh12)
    # a format-1 folder of another study (another seed) is still refused
    (out / "manifest.json").write_text(json.dumps(manifest))
    with pytest.raises(StudyError, match="different study"):
        run_study(load_study(SMALL, seed=6), out)
