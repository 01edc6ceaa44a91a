"""A fuller bit-identity reference than ../shared/tools/lane-digests.sh: land runs, traces,
coverage maps, a polygon lane, beach shapes, a study folder's Parquet values, and every
command's --help and a set of error messages with their exit codes.

    python benches/digests.py --record FILE    write the digests of this build to FILE
    python benches/digests.py FILE             compare with FILE (exit 1 and list the changes)

Run it on the installed package (pip install -e .) before and after a change that must keep
every result and message; it takes about a minute.
"""

from __future__ import annotations

import hashlib
import json
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import pandas as pd

import swarmsearch as ss

DROP = ("wall_s", "vehicle_steps_per_s", "overrides", "scenario_hash")


def h(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()[:16]


def frame_digest(df: pd.DataFrame) -> str:
    return h(pd.util.hash_pandas_object(df.reset_index(drop=True), index=False).values.tobytes()
             + ",".join(map(str, df.columns)).encode())


def arrays_digest(d) -> str:
    parts = []
    for k in sorted(d):
        v = d[k]
        if isinstance(v, dict):
            parts.append(f"{k}:{arrays_digest(v)}".encode())
        else:
            a = np.asarray(v)
            parts.append(k.encode() + str(a.dtype).encode() + str(a.shape).encode() + a.tobytes())
    return h(b"|".join(parts))


def cli(args: list[str]) -> tuple[int, str, str]:
    p = subprocess.run(["swarmsearch", *args], capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


def json_run(args: list[str]) -> str:
    rc, out, err = cli(["run", *args, "--json", "--no-progress"])
    if rc != 0:
        return f"rc{rc} {h(err.encode())}"
    d = json.loads(out)
    for k in DROP:
        d.pop(k, None)
    return h(json.dumps(d, sort_keys=True).encode())


def digests() -> dict[str, str]:
    out: dict[str, str] = {}
    runs = {
        "land-default": ["land-puca-thesis", "-n", "40", "--seed", "3"],
        "land-options": ["land-puca-thesis", "-n", "20", "--seed", "4", "--set", "fleet.vehicles=8"],
        "l-shaped": ["surf-zone-l-shaped", "-n", "20", "--seed", "5"],
        "shapes": ["-n", "20", "--seed", "6", "--set", "obstacles.hedgehogs=10", "--set", "obstacles.wires=2"],
        "dynamic-gps": ["-n", "6", "--seed", "7", "--set", "kinematics.model=tracked",
                        "--set", "navigation.gps=gauss-markov", "--set", "navigation.gps_sigma_m=1",
                        "--set", "navigation.compass_noise_deg=2"],
        "coverage": ["-n", "20", "--seed", "8", "--coverage", "2"],
        "lawnmower-rocks": ["-n", "10", "--seed", "9", "--set", "search.policy=lawnmower", "--set", "obstacles.count=30"],
    }
    for name, args in runs.items():
        out[f"json {name}"] = json_run(args)
    # tables of ss.run and a trace of each kind
    r = ss.run("surf-zone-thesis", replications=30, seed=21, coverage=2)
    out["result summary"] = frame_digest(r.summary)
    out["result curves"] = frame_digest(r.curves)
    out["result targets"] = frame_digest(r.targets)
    out["result coverage"] = frame_digest(r.coverage())
    rl = ss.run("land-puca-thesis", replications=30, seed=22)
    out["land summary"] = frame_digest(rl.summary)
    from swarmsearch._native import trace  # the one way to the engine's trace
    lane = ss.scenarios.load("surf-zone-thesis")
    for name, scen in [("lane", lane), ("land", ss.scenarios.load("land-puca-thesis")),
                       ("rocks", lane.set("obstacles.count", 20))]:
        out[f"trace {name}"] = arrays_digest(trace(scen, seed=5, replication=3))
    # a study folder's Parquet values
    with tempfile.TemporaryDirectory() as tmp:
        rc, _, err = cli(["study", "thesis-no-obstacles", "--out", tmp + "/s", "-n", "8", "--seed", "2",
                          "--no-progress", "--quiet", "--threads", "2"])
        if rc != 0:
            out["study"] = f"rc{rc} {h(err.encode())}"
        tables: dict[str, list[str]] = {}
        for p in sorted(Path(tmp, "s").rglob("*.parquet")):
            df = pd.read_parquet(p)
            df = df[[c for c in df.columns if c not in DROP and not c.endswith("wall_s")]]
            tables.setdefault(str(p.parent.relative_to(tmp)), []).append(p.name + frame_digest(df))
        for name, parts in tables.items():
            out[f"study {name}"] = h("|".join(parts).encode())
    # every command's help, and errors with their exit codes
    cmds = ["", "run", "validate", "scenarios", "view", "study", "report", "optimize", "atlas"]
    for c in cmds:
        rc, o, e = cli(([c] if c else []) + ["--help"])
        out[f"help {c or 'main'}"] = f"rc{rc} {h((o + e).encode())}"
    errors = {
        "bad-set": ["run", "--set", "fleet.vehicles=-3", "-n", "2"],
        "bad-key": ["run", "--set", "fleet.vehicle=3", "-n", "2"],
        "no-scenario": ["run", "no-such-scenario"],
        "bad-n": ["run", "-n", "0"],
        "bad-seed": ["run", "--seed", "-1"],
        "trace-no-out": ["run", "--trace", "2", "-n", "3"],
        "validate-bad": ["validate", "surf-zone-thesis", "--set", "sensor.pcc=2"],
        "validate-ok": ["validate", "surf-zone-thesis"],
        "scenarios": ["scenarios"],
        "view-missing": ["view", "/nonexistent/trace_1.npz"],
        "report-missing": ["report", "/nonexistent"],
        "study-bad": ["study", "no-such-study"],
        "atlas-bad": ["atlas", "no-such-atlas"],
        "optimize-bad": ["optimize", "nothing"],
        "land-bad": ["run", "land-puca-thesis", "--set", "fleet.vehicles=0", "-n", "2"],
        "land-coverage": ["run", "land-puca-thesis", "--coverage", "2", "-n", "2"],
    }
    for name, args in errors.items():
        rc, o, e = cli(args)
        out[f"cli {name}"] = f"rc{rc} {h((o + e).encode())}"
    return out


def main(argv: list[str]) -> int:
    record = argv[:1] == ["--record"]
    path = Path(argv[1] if record else argv[0])
    now = digests()
    if record:
        path.write_text("".join(f"{k}\t{v}\n" for k, v in now.items()))
        print(f"recorded {len(now)} digests in {path}")
        return 0
    want = dict(line.rstrip("\n").split("\t") for line in path.read_text().splitlines() if line)
    changed = [k for k in sorted(set(want) | set(now)) if want.get(k) != now.get(k)]
    if not changed:
        print(f"digests: all {len(want)} identical")
        return 0
    print("digests: changed for:")
    for k in changed:
        print(f"  {k}: {want.get(k)} -> {now.get(k)}")
    return 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
