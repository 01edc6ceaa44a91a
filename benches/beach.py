#!/usr/bin/env python3
"""Issue #15's speed figure: 1000 replications of the thesis lane with 10 hedgehogs and 2
concertina runs against the same without obstacles, in one run (same machine, same load).

    python benches/beach.py                  # 1000 replications each, all cores
    python benches/beach.py -n 200 --threads 1

Prints each case's wall time and vehicle-steps per second and the ratio of the rates. Rates
depend on the machine and on what else it runs; the ratio is the figure to compare.
"""
from __future__ import annotations

import argparse
import time

import swarmsearch as ss

CASES = {"no obstacles": [], "10 hedgehogs + 2 wires": ["obstacles.hedgehogs=10", "obstacles.wires=2"]}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("-n", "--replications", type=int, default=1000)
    p.add_argument("--threads", type=int, default=0)
    p.add_argument("--seed", type=int, default=1)
    a = p.parse_args()
    rates = {}
    for name, sets in CASES.items():
        sc = ss.scenarios.load("surf-zone-thesis").with_overrides(sets)
        t0 = time.perf_counter()
        res = ss.run(sc, replications=a.replications, seed=a.seed, threads=a.threads, progress=False)
        wall = time.perf_counter() - t0
        steps = res.stats()["vehicle_steps"]
        rates[name] = steps / wall
        print(f"| {name} | {a.replications} | {wall:.2f} s | {steps:.3e} | {rates[name]:.3e} |", flush=True)
    base, beach = rates.values()
    print(f"rate with shapes / rate without: {beach / base:.2f}")


if __name__ == "__main__":
    main()
