"""nearbedlib.bedload_runs: the copies and runs of cases/bedload that the sweep and the
benchmarks make. A copy of a case that has been run starts afresh (no run output is copied);
a failed Allrun run with check=True raises with its exit code and the tail of its output, and
one run without it returns the CompletedProcess for the caller to judge."""
import os
import stat

import pytest

from nearbedlib import bedload_runs


def fake_case(root, script):
    case = root / "case"
    (case / "CFD" / "0.orig").mkdir(parents=True)
    allrun = case / "Allrun"
    allrun.write_text("#!/bin/sh\n" + script)
    allrun.chmod(allrun.stat().st_mode | stat.S_IXUSR)
    return case


def test_fresh_copy_leaves_out_the_outputs_of_a_run(tmp_path):
    case = fake_case(tmp_path, "exit 0\n")
    for out in ("CFD/0.5", "CFD/12", "CFD/processor0", "CFD/postProcessing", "DEM/post"):
        (case / out).mkdir(parents=True)
    for out in ("transport.csv", "transport.json", "transport_laws.png", "Allrun.log",
                "CFD/log.nearbedFoam"):
        (case / out).write_text("x")
    copy = bedload_runs.fresh_copy(str(tmp_path / "copy"), source=str(case))
    kept = sorted(os.path.relpath(os.path.join(d, f), copy)
                  for d, dirs, files in os.walk(copy) for f in files + dirs)
    assert kept == ["Allrun", "CFD", os.path.join("CFD", "0.orig"), "DEM"]   # DEM/post left out


def test_run_allrun_check(tmp_path):
    case = fake_case(tmp_path, "echo step one; echo 'the bed is missing' >&2; exit 3\n")
    with pytest.raises(RuntimeError) as err:
        bedload_runs.run_allrun(str(case), ["-end", "1"], check=True)
    assert "Allrun failed (3)" in str(err.value) and "the bed is missing" in str(err.value)
    out = bedload_runs.run_allrun(str(case), ["-end", "1"])
    assert out.returncode == 3 and out.stdout.startswith("step one")


def test_former_defaults_are_those_of_the_committed_measurements():
    """The sweep and the benchmarks' committed rows ran on 2 D x 2 D x 1 D cells, a DEM step of
    1e-5 s and 50 DEM steps per fluid step (5 for the hindered laws), without the particle
    filter (the case's default since): docs/validation.md."""
    assert bedload_runs.former_defaults("A2") == ["-mesh", "8x4x17", "-filter", "0", "-dt",
                                                  "1e-5", "-couple", "50"]
    assert bedload_runs.former_defaults("difelice")[-2:] == ["-couple", "5"]
    assert bedload_runs.former_defaults(couple=False) == ["-mesh", "8x4x17", "-filter", "0",
                                                          "-dt", "1e-5"]
