#!/usr/bin/env python3
"""Every figure of the performance issue (#8) in one run: swarmsearch against the thesis's own
program (../shared/baseline/bench.sh) on the same cases, cost per vehicle-step from 25 to 1000
vehicles and from 0 to 500 rocks (with a log-log plot), two threads against one, the thesis's
no-obstacle study end to end, and the peak memory of a 1000-replication run of 100 vehicles.

    python benches/performance.py                   # everything (about 6 minutes on 2 cores)
    python benches/performance.py --quick           # fewer replications, no study (1 minute)
    python benches/performance.py --plot docs/img/scaling.png
    python benches/performance.py --before /tmp/run-before   # also: kinematics against an older build

`--before` names the engine example of an earlier build (`cargo build --release --example run
-p swarmsearch-core` there, then copy `target/release/examples/run`): the tracked-kinematics
case runs through it and through this build's example (built here if missing), one after the
other, for the kinematics target (issue #13: 3x today's build).

Single-threaded unless said; fixed 4-hour missions (no early end), TBHC 9 s, 2 ft sensors,
PCC 0.6 (benches/lane.py's case). Ratios are measured in this run; absolute rates depend on
the machine and on what else it runs (the headline and thread rows take the best of three
runs of swarmsearch: other load only ever slows a run).
"""
from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from lane import baseline, ours  # noqa: E402


def ns_per_step(rate: float) -> float:
    return 1e9 / rate


def reps_for(vehicles: int, base: int) -> int:
    """Replications giving about as many vehicle-steps as `base` replications of 25 vehicles."""
    return max(2, round(base * 25 / vehicles))


def best(vehicles: int, reps: int, threads: int, rocks: int = 0, tries: int = 3) -> float:
    """The best rate of a few runs (the shared machine's other load only ever slows a run)."""
    return max(ours(vehicles, reps, threads, rocks)[0] for _ in range(tries))


def headline(reps: int, reps_rocks: int, use_baseline: bool) -> list[tuple]:
    rows = []
    for rocks, n in ((0, reps), (50, reps_rocks)):
        rate = best(25, n, 1, rocks)
        base = baseline(25, n, rocks) if use_baseline else None
        rows.append((rocks, n, rate, base))
        target = 50 if rocks == 0 else 60  # issue #24
        ratio = f"{rate / base:.1f}x (target {target}x)" if base else "n/a"
        print(f"| 25 vehicles, {rocks} rocks | {n} | {rate:.3e} | {base or float('nan'):.3e} | {ratio} |", flush=True)
    return rows


def scaling(reps: int) -> tuple[list[tuple[int, float]], list[tuple[int, float]]]:
    by_vehicles, by_rocks = [], []
    for v in (25, 50, 100, 250, 500, 1000):
        rate, _, _ = ours(v, reps_for(v, reps), 1)
        by_vehicles.append((v, ns_per_step(rate)))
        print(f"| {v} vehicles, 0 rocks | {ns_per_step(rate):.1f} |", flush=True)
    for k in (0, 50, 100, 250, 500):
        rate, _, _ = ours(25, max(4, reps // (1 + k // 50)), 1, k)
        by_rocks.append((k, ns_per_step(rate)))
        print(f"| 25 vehicles, {k} rocks | {ns_per_step(rate):.1f} |", flush=True)
    return by_vehicles, by_rocks


def spread(points: list[tuple[int, float]]) -> float:
    """Largest cost over smallest, minus one (the issue's 'within 25 %')."""
    costs = [c for _, c in points]
    return max(costs) / min(costs) - 1


def threads(reps: int) -> float:
    one = best(25, reps, 1)
    two = best(25, reps, 2)
    print(f"| 25 vehicles, 0 rocks | {one:.3e} | {two:.3e} | {two / one:.2f}x (target 1.8x) |", flush=True)
    return two / one


EXAMPLE = Path(__file__).resolve().parents[1] / "target" / "release" / "examples" / "run"
TRACKED = ('{"mission": {"end_when_all_identified": false}, "sensor": {"obstacle_radius_m": 0.6096}, '
           '"kinematics": {"model": "tracked"}}')


def example_rate(binary: Path, scenario: str, reps: int) -> float:
    """Vehicle-steps per second of the engine example (no Python) on one thread."""
    out = subprocess.run([str(binary), scenario, str(reps), "1", "1"], capture_output=True, text=True, check=True).stdout
    return float(out.rsplit("wall", 1)[1].split()[2])


def kinematics(before: Path | None, reps: int) -> None:
    """Tracked kinematics (every second a full one): this build against an earlier one."""
    if not EXAMPLE.exists():
        subprocess.run(["cargo", "build", "--release", "--example", "run", "-p", "swarmsearch-core"], check=True,
                       cwd=EXAMPLE.parents[3], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    now = example_rate(EXAMPLE, TRACKED, reps)
    if before is None:
        print(f"| tracked kinematics, 25 vehicles | {now:.3e} | (no --before build) | n/a |", flush=True)
        return
    then = example_rate(before, TRACKED, reps)
    print(f"| tracked kinematics, 25 vehicles | {now:.3e} | {then:.3e} | {now / then:.2f}x (target 3x) |", flush=True)


def study() -> float:
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-m", "swarmsearch", "study", "thesis-no-obstacles", "--out", f"{tmp}/s"],
                       check=True, stdout=subprocess.DEVNULL)
        return time.perf_counter() - t0


def memory() -> float:
    """Peak resident memory (MB) of `swarmsearch run -n 1000` with 100 vehicles, curves written."""
    with tempfile.TemporaryDirectory() as tmp:
        child = subprocess.Popen([sys.executable, "-m", "swarmsearch", "run", "surf-zone-thesis", "-n", "1000",
                                  "--set", "fleet.vehicles=100", "--out", f"{tmp}/r"], stdout=subprocess.DEVNULL)
        _, status, usage = os.wait4(child.pid, 0)  # this run's own peak (RUSAGE_CHILDREN is the largest child so far)
        if os.waitstatus_to_exitcode(status) != 0:
            sys.exit(f"memory run failed with exit code {os.waitstatus_to_exitcode(status)}")
        return usage.ru_maxrss / 1024  # KiB on Linux


def plot(path: Path, by_vehicles, by_rocks) -> None:
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    fig = Figure(figsize=(9, 3.6), layout="constrained")
    a, b = fig.subplots(1, 2, sharey=True)
    a.loglog([v for v, _ in by_vehicles], [c for _, c in by_vehicles], "o-")
    a.set_xlabel("vehicles (no rocks)")
    a.set_ylabel("ns per vehicle-step (1 thread)")
    b.semilogy([k for k, _ in by_rocks], [c for _, c in by_rocks], "o-", color="C1")
    b.set_xlabel("rocks (25 vehicles)")
    for ax, pts in ((a, by_vehicles), (b, by_rocks)):
        lo = min(c for _, c in pts)
        ax.axhspan(lo, lo * 1.25, color="C2", alpha=0.15, label="within 25 % of the cheapest")
        ax.grid(True, which="both", alpha=0.3)
    a.legend(loc="upper left", fontsize=8)
    fig.suptitle("swarmsearch: cost per vehicle-step")
    fig.savefig(path, dpi=110)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="fewer replications, no study")
    ap.add_argument("--no-baseline", action="store_true")
    ap.add_argument("--no-study", action="store_true")
    ap.add_argument("--plot", type=Path, help="write the scaling plot here")
    ap.add_argument("--before", type=Path, help="the engine example of an earlier build, for the kinematics row")
    a = ap.parse_args(argv)
    reps = 20 if a.quick else 100
    ours(25, 4, 1)  # warm up (imports, first model, caches) before anything is timed
    print("| case (1 thread) | replications | swarmsearch steps/s | baseline steps/s | ratio |\n|---|---|---|---|---|")
    headline(reps, max(4, reps // 5), not a.no_baseline)
    print("\n| case | ns per vehicle-step |\n|---|---|")
    by_vehicles, by_rocks = scaling(reps)
    print(f"\nspread 25-1000 vehicles: {100 * spread(by_vehicles):.0f} %; 0-500 rocks: {100 * spread(by_rocks):.0f} % (target 25 %)")
    print("\n| case | 1 thread steps/s | 2 threads steps/s | speed-up |\n|---|---|---|---|")
    threads(2 * reps)
    print("\n| case (1 thread, engine example) | this build steps/s | earlier build steps/s | ratio |\n|---|---|---|---|")
    kinematics(a.before, 2 if a.quick else 10)
    if not (a.quick or a.no_study):
        print(f"\nthesis-no-obstacles study (24 cells x 1000 replications, end to end): {study():.0f} s (target 40 s)")
    print(f"peak memory, 1000 replications of 100 vehicles (CLI, --out): {memory():.0f} MB (target 200 MB)")
    if a.plot:
        plot(a.plot, by_vehicles, by_rocks)
        print(f"plot: {a.plot}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
