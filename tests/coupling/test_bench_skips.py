"""Smoke run of `nearbed bench skips` with tiny settings: two switches over 0.02 s of the bedload
case on one rank; the table has a row per configuration, the balances closed in every run, and
the switches reached the runs (the inputs sent follow allInputs). No timing is asserted."""
import os
import re
import subprocess
import sys

from nearbedlib import environment

NEARBED = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts",
                       "nearbed")


def test_bench_skips_smoke(tmp_path):
    env = environment.run_environment(openfoam=True)
    out = subprocess.run([sys.executable, NEARBED, "bench", "skips", "--end", "0.02", "--np", "1",
                          "--switches", "static", "inputs", "--keep", str(tmp_path)], env=env,
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                         universal_newlines=True, errors="replace", timeout=900)
    assert out.returncode == 0, out.stdout[-3000:]
    rows = [l for l in out.stdout.splitlines() if l.startswith("| ") and "switch" not in l]
    assert [r.split("|")[1].strip() for r in rows] == ["reference", "static", "inputs", "all"]
    for r in rows:
        momentum, volume = re.search(r"momentum (\S+), volume (\S+) \|", r).groups()
        assert float(momentum) < 1e-12 and float(volume) < 1e-12, r
    runs = {l.split(":")[0].split()[-1]: l for l in out.stdout.splitlines()
            if l.startswith("round 1 ")}
    assert "(allInputs)" in runs["reference"]
    # A2 reads no void fraction
    assert "(those the fix reads)" in runs["inputs"] and "voidfraction" not in runs["inputs"]
    assert "nearbed_zbed" in runs["inputs"]
