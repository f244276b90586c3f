"""Smoke run of `nearbed bench accuracy --quick` (scripts/nearbedlib/bench_accuracy.py): two
bedload settings of 0.02 s (the case's Allrun on one rank) and two held-sphere settings at one
point on coarse cells. The command ends cleanly, writes a table with a row per setting (the
reference at error 0, the other settings with a finite error), the Pareto plot and the ledger;
run again it takes the runs from the ledger and runs nothing; a bad --only is refused by name.
No figures are checked: the runs are far too short to be accurate."""
import csv
import os
import subprocess
import sys

from nearbedlib import environment

NEARBED = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts",
                       "nearbed")


def bench(*args, timeout=900):
    env = environment.run_environment(openfoam=True)
    env["PATH"] = str(environment.build_dir() / "bin") + os.pathsep + env.get("PATH", "")
    return subprocess.run([sys.executable, NEARBED, "bench", "accuracy", *args], env=env,
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          universal_newlines=True, errors="replace", timeout=timeout)


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def test_quick_benchmark(tmp_path):
    out = tmp_path / "out"
    args = ["--quick", "--jobs", "1", "--out-dir", str(out), "--keep", str(tmp_path / "cases")]
    first = bench(*args)
    assert first.returncode == 0, first.stdout[-4000:]
    table = read_csv(out / "bench_accuracy.csv")
    assert [(r["kind"], r["label"]) for r in table] == [
        ("bedload", "reference"), ("bedload", "default"),
        ("fixed", "reference"), ("fixed", "cells3")]
    for r in table:
        assert float(r["cpu_per_s"]) > 0
        if r["label"] == "reference":
            assert float(r["error"]) == 0.0 and r["verdict"] == "reference"
        else:
            assert abs(float(r["error"])) < 10
    assert (out / "bench_accuracy.png").read_bytes()[:4] == b"\x89PNG"
    runs = read_csv(out / "bench_accuracy_runs.csv")
    assert len(runs) == 4

    again = bench(*args)
    assert again.returncode == 0, again.stdout[-4000:]
    assert len(read_csv(out / "bench_accuracy_runs.csv")) == 4
    assert "fixed reference" not in again.stdout and "bedload reference" not in again.stdout

    bad = bench("--quick", "--only", "nosuch", "--out-dir", str(out))
    assert bad.returncode != 0
    assert "--only nosuch: unknown" in bad.stdout
