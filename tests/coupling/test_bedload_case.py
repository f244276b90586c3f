"""The coupled bedload case (cases/bedload, run from a copy with its Allrun) below the threshold
of motion: Shields number 0.05, where laminar bedload does not move (threshold about 0.12 for a
fresh bed: Ouriemi, Aussillous & Guazzelli 2009; Charru, Mouilleron & Eiff 2004). Over a short
run no grain is lost, the grains' volume in the void fraction is theirs every step, the fluid
receives minus the grains' drag impulse (the last step's open part aside), and the transport
rate vanishes: below 1 % of the rate the same case gives at Shields number 0.3 (6.2e-6 m^2/s
on its defaults, the mean of 16 initial states: docs/bench_accuracy.md, "The bedload case: error")."""
import math
import os
import shutil
import subprocess

import numpy as np

from nearbedlib import coupled_case as cc
from nearbedlib import environment
from nearbedlib.lammps_dump import read_dump

CASE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "cases", "bedload")


def test_below_threshold_nothing_moves(tmp_path):
    case = tmp_path / "bedload"
    shutil.copytree(CASE, case, ignore=shutil.ignore_patterns("processor*", "postProcessing"))
    env = environment.run_environment(openfoam=True)
    env["PATH"] = str(environment.build_dir() / "bin") + os.pathsep + env.get("PATH", "")
    out = subprocess.run([str(case / "Allrun"), "-theta", "0.05", "-end", "0.6", "-np", "2"],
                         env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                         universal_newlines=True, errors="replace", timeout=900)
    assert out.returncode == 0, out.stdout[-3000:]

    rec = cc.read_record(case)
    n = rec["particles"]
    assert np.all(n == n[0]) and n[0] == 963          # the saved bed: 845 mobile + 118 frozen
    assert rec["volume_error"].max() < 1e-12
    impulse, fluid, open_ = cc.momentum_vectors(rec)
    assert np.abs(fluid + impulse - open_).max() < 1e-12 * np.abs(impulse).max()

    frames = read_dump(case / "DEM" / "post" / "particles.dump")
    lx, ly = 0.016, 0.008
    q = []
    for _, fr in frames[len(frames) // 2:]:
        mobile = fr["type"] == 1
        q.append(np.sum(4 / 3 * math.pi * fr["radius"][mobile] ** 3 * fr["vx"][mobile]) / (lx * ly))
    q_mean = float(np.mean(q))
    print(f"Theta 0.05: q = {q_mean:.3e} m^2/s over the second half ({len(q)} frames)")
    assert abs(q_mean) < 0.01 * 6.2e-6
