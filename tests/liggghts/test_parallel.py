"""The same run on 1 and 2 MPI ranks gives the same drag forces and trajectories to round-off:
mobile grains carried across the rank boundary by channel flow over a bed of particles whose
surface is estimated every step (a global reduction); with each scheme of the fix."""
import numpy as np
import pytest

import liggghts_case as lc

D = 1e-3
NX, NY = 16, 8
COLS = ["id", "x", "y", "z", "vx", "vz", "f_drag[1]", "f_drag[2]", "f_drag[3]", "f_drag[4]",
        "f_drag[5]", "f_drag[6]", "f_drag[7]", "f_drag[9]"]


def mobile_start():
    rng = np.random.default_rng(20231)
    return rng.uniform([0, 0, 1.6 * D], [NX * D, NY * D, 4.5 * D], size=(40, 3))


def script(processors, scheme):
    mobile = mobile_start()
    lines = [lc.header((0, NX * D, 0, NY * D, 0, 10 * D), processors=processors, skin=2e-4),
             f"lattice sc {D} origin 0.5 0.5 0.5",
             f"region layer block 0 {NX * D} 0 {NY * D} 0 {D} units box",
             "create_atoms 1 region layer units box",
             "group bed id <= %d" % (NX * NY)]
    lines += [f"create_atoms 1 single {x!r} {y!r} {z!r} units box" for x, y, z in mobile]
    lines += ["group mobile subtract all bed",
              f"set group all diameter {D} density 2650",
              "fix gravi mobile gravity 9.81 vector 0 0 -1",
              "fix drag mobile nearbed/drag model A2 rho_f 1000 nu 1e-6 fluid channel 0.0 0.01 0.5 "
              "bed particles 0.0 bed_group all buoyancy 0 0 -9.81" + scheme,
              "fix integr mobile nve/sphere",
              "timestep 2e-5",
              "thermo_style custom step atoms f_drag[1] f_drag[3]",
              "thermo 100"]
    # frozen holds the drag over a run: runs of 100 steps (N dt/tau = 0.12 for the fastest
    # grain), as a coupling would; one run of 1000 would be beyond its stability limit
    lines += (["variable k loop 10", "label runs", "run 100", "next k", "jump SELF runs"]
              if "frozen" in scheme else ["run 1000"])
    lines += [lc.dump_line(1, "dump.par", COLS),
              "dump_modify nbdump thresh id > %d" % (NX * NY),
              "run 0"]
    return "\n".join(lines)


@pytest.mark.parametrize("scheme", ["", " scheme frozen", " scheme exponential"])
def test_one_and_two_ranks_agree(tmp_path, scheme):
    runs = {}
    for np_, procs in ((1, "1 1 1"), (2, "2 1 1")):
        d = tmp_path / f"np{np_}"
        d.mkdir()
        out = lc.run(script(procs, scheme), d, nprocs=np_)
        assert f"{procs.replace(' ', ' by ')} MPI processor grid" in out.stdout
        runs[np_] = lc.read_dump(d / "dump.par")[-1][1]
    a, b = runs[1], runs[2]
    assert len(a["id"]) == 40 and np.array_equal(a["id"], b["id"])
    # grains were dragged across the rank boundary at x = NX D / 2 (the run is short enough that
    # none goes round the periodic box)
    x0 = mobile_start()[:, 0]
    crossed = np.count_nonzero((x0 < NX * D / 2) & (a["x"] > NX * D / 2))
    print(f"{crossed} grains crossed the rank boundary")
    assert crossed >= 3
    assert np.all(np.abs(a["f_drag[1]"]) > 0)
    for c in COLS[1:]:
        scale = np.max(np.abs(a[c])) + 1e-300
        err = np.max(np.abs(a[c] - b[c])) / scale
        print(f"{c}: max difference {err:.2e} of its scale")
        assert err < 1e-11, c
