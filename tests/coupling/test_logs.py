"""The DEM's log of a coupled run (cases/bedload, a copy, its Allrun) holds the script, the set-up
of the first run and the runs that reach a thermo step of the script (thermo_dt 0.05 s), not the
first and last step of every coupling run: at most 0.1 MB per simulated second (1.48 MB with
every run in it, measured on the case's defaults)."""
import os
import re

from nearbedlib import bedload_runs


def test_dem_log_keeps_the_thermo_steps_only(tmp_path):
    case = bedload_runs.fresh_copy(str(tmp_path / "bedload"))
    bedload_runs.run_allrun(case, ["-np", 1, "-end", 0.1], timeout=600, check=True)
    log = os.path.join(case, "DEM", "log.liggghts")
    text = open(log).read()
    # what the runs add after the first (the script's echo and the first set-up aside)
    grown = len(text) - text.index("Loop time")
    print(f"log.liggghts: {len(text)} bytes, {grown} of them from the runs after the first over "
          f"0.1 s: {grown / 0.1 / 1e6:.3f} MB per simulated second")
    assert grown / 0.1 < 1e5
    assert "Setting up run" in text                  # the first run's set-up
    steps = [int(m) for m in re.findall(r"^[ \t]+(\d+)[ \t]+\S+[ \t]+963[ \t]", text, flags=re.M)]
    # thermo every 0.05 s = 2500 DEM steps of 2e-5 s: the steps of the runs that reach one
    for thermo in (2500, 5000):
        assert thermo in steps, thermo
    assert all(s <= 25 or s in (2475, 2500, 4975, 5000) for s in steps), sorted(set(steps))
