"""Portable math: the engine's results do not depend on the C library or the CPU it dispatches for.

Every transcendental function the engine uses goes through crates/swarmsearch-core/src/common/math.rs
(the pure-Rust ``libm`` crate), so the extension imports none of them from the C library, and a run
with glibc told to ignore AVX2 and FMA (what it picks on a CPU without them) gives the same bits.
"""

import json
import os
import shutil
import subprocess
import sys

import pytest

import swarmsearch._core as core

C_MATH = {"sin", "cos", "sincos", "tan", "atan", "atan2", "exp", "log", "hypot", "pow", "acos", "asin"}


@pytest.mark.skipif(shutil.which("nm") is None, reason="nm is not installed")
def test_extension_imports_no_c_math():
    out = subprocess.run(["nm", "-D", "--undefined-only", core.__file__], capture_output=True, text=True,
                         check=True).stdout
    imported = {line.split()[-1].split("@")[0] for line in out.splitlines() if line.strip()}
    assert imported, "nm listed no undefined symbols at all: wrong file?"
    assert not imported & C_MATH, f"the engine still calls the C library for {sorted(imported & C_MATH)}"


# a rock field (circumnavigation: atan2, sin_cos, hypot), own maps, tracked kinematics with GPS and
# compass noise (exp, log, tan): the cases whose bits followed glibc's dispatch before
CASES = [
    ["-n", "3", "--seed", "12", "--set", "obstacles.count=50"],
    ["-n", "2", "--seed", "18", "--set", "obstacles.count=100", "--set", "obstacles.shared_map=false"],
    ["-n", "1", "--seed", "14", "--set", "kinematics.model=tracked", "--set", "navigation.gps=gauss-markov",
     "--set", "navigation.gps_sigma_m=1", "--set", "navigation.compass_noise_deg=2"],
]


def _run(args, env):
    out = subprocess.run([sys.executable, "-m", "swarmsearch", "run", *args, "--json", "--no-progress"],
                         capture_output=True, text=True, check=True, env=env).stdout
    d = json.loads(out)
    for k in ("wall_s", "vehicle_steps_per_s"):
        d.pop(k, None)
    return d


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="GLIBC_TUNABLES is glibc's")
@pytest.mark.parametrize("args", CASES, ids=["rocks50", "own-maps", "tracked-gps"])
def test_same_bits_without_avx2_and_fma(args):
    plain = dict(os.environ)
    plain.pop("GLIBC_TUNABLES", None)
    no_fma = dict(plain, GLIBC_TUNABLES="glibc.cpu.hwcaps=-AVX2,-FMA")
    assert _run(args, plain) == _run(args, no_fma)
