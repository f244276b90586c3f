"""Keyword buried of fix nearbed/drag: the drag of particles deeper than DEPTH diameters below
the bed surface and slower than SPEED is held between the checks every EVERY steps.

The scene: spheres tethered by springs (fix spring/self, critically damped by fix viscous) in a
uniform flow, below and above a
bed plane, plus a free sphere deep in the bed that the flow carries off. The tethered ones come
to rest where spring and drag balance, as grains of a settled bed do; held, their drag must be
the drag evaluated at every step (the reference run without the keyword) within the change of
the drag over one hold. The free one is buried while at rest and must be released once it is
faster than SPEED. A restart and a second rank change nothing."""
import numpy as np
import pytest

import liggghts_case as lc

D = 1e-3
U = 0.01
COLS = ["id", "x", "y", "z", "vx", "vy", "vz"] + [f"f_drag[{k}]" for k in range(1, 11)]

# ids 1-4 tethered 1.5 to 4 D below the bed plane (z = 0.006), id 5 tethered 0.5 D below it,
# id 6 free 3 D below it
SETUP = lc.header((0, 0.012, 0, 0.012, 0, 0.012), boundary="p p p", skin=2e-4) + """
create_atoms 1 single 0.0015 0.0015 0.0045 units box
create_atoms 1 single 0.0045 0.0045 0.0035 units box
create_atoms 1 single 0.0075 0.0075 0.0025 units box
create_atoms 1 single 0.0105 0.0105 0.0020 units box
create_atoms 1 single 0.0060 0.0015 0.0055 units box
create_atoms 1 single 0.0030 0.0090 0.0030 units box
set group all diameter 0.001 density 2650
group tethered id 1:5
"""


def physics(buried="", processors=None):
    return f"""
fix drag all nearbed/drag model A2 rho_f 1000 nu 1e-6 fluid uniform {U} 0 0 bed plane 0.006 {buried}
fix tether tethered spring/self 2.5e-3
fix damp tethered viscous 1.1e-4
fix integr all nve/sphere
timestep 1e-4
"""


def script(buried, steps, settled=0):
    """steps, then (settled > 0) the impulse reset and settled steps more; the last frame and
    the held count and drag of the global vector"""
    text = SETUP + physics(buried) + f"run {steps}\n"
    if settled:
        text += f"fix_modify drag impulse reset\nrun {settled}\n"
    return (text + 'print "HELD $(f_drag[8]) $(f_drag[9]) $(f_drag[1])"\n'
            + lc.dump_line(1, "dump.particles", COLS) + "run 0\n")


def held_line(out):
    line = [l for l in out.stdout.splitlines() if l.startswith("HELD ")][-1]
    return [float(v) for v in line.split()[1:]]


def last_frame(path):
    return lc.read_dump(path)[-1][1]


@pytest.mark.parametrize("nprocs", [1, 2])
def test_held_drag_equals_evaluated_drag_on_a_settled_bed(tmp_path, nprocs):
    steps = 6000     # 0.6 s: about 25 damping times of the tethered spheres
    ref, held = tmp_path / "ref", tmp_path / "held"
    ref.mkdir()
    held.mkdir()
    # the impulse compared over the settled part (the transient's holds lag)
    lc.run(script("", steps, 2000), ref, nprocs=nprocs)
    out = lc.run(script("buried 1 1e-3 50", steps, 2000), held, nprocs=nprocs)
    assert "drag held below 1 D under the bed surface at speeds below 0.001" in out.stdout
    a, b = last_frame(ref / "dump.particles"), last_frame(held / "dump.particles")
    ids = list(b["id"])
    flags = dict(zip(ids, b["f_drag[10]"]))
    # buried: the four tethered ones deeper than 1 D; not the shallow one, not the carried one
    assert [flags[i] for i in (1, 2, 3, 4)] == [1.0] * 4
    assert flags[5] == 0.0 and flags[6] == 0.0
    count, held_x, total_x = held_line(out)
    assert count == 4
    deep = np.isin(b["id"], [1, 2, 3, 4])
    assert held_x == pytest.approx(np.sum(b["f_drag[1]"][deep]), rel=1e-12)
    assert total_x == pytest.approx(np.sum(b["f_drag[1]"]), rel=1e-12)
    # the held drag is the evaluated one: the tethered spheres are at rest to about 1e-6 of U
    for c in ("f_drag[1]", "f_drag[3]", "x", "z", "f_drag[7]"):
        scale = np.max(np.abs(a[c][deep])) + 1e-300
        err = np.max(np.abs(a[c][deep] - b[c][deep])) / scale
        print(f"np {nprocs} {c}: held against evaluated {err:.2e}")
        assert err < 1e-5, c
    # the carried sphere (released at a check) moves as in the reference
    free = b["id"] == 6
    assert b["vx"][free][0] > 0.5 * U
    assert abs(b["vx"][free][0] - a["vx"][free][0]) < 1e-3 * U


def test_two_ranks_give_one_rank_results(tmp_path):
    one, two = tmp_path / "one", tmp_path / "two"
    one.mkdir()
    two.mkdir()
    lc.run(script("buried 1 1e-3 50", 1200), one, nprocs=1)
    lc.run(script("buried 1 1e-3 50", 1200), two, nprocs=2)
    a, b = last_frame(one / "dump.particles"), last_frame(two / "dump.particles")
    for c in COLS[1:]:
        scale = np.max(np.abs(a[c])) + 1e-300
        assert np.max(np.abs(a[c] - b[c])) <= 1e-12 * scale, c


def test_restart_reproduces_continuous_run(tmp_path):
    """N steps, restart, N steps equals two runs of N steps in one process (each run starts by
    evaluating every particle's drag, so the holds line up), the held flags included."""
    n = 600
    one, two = tmp_path / "one", tmp_path / "two"
    one.mkdir()
    two.mkdir()
    reread = "read_restart state.restart\natom_modify sort 0 0\nneighbor 2e-4 bin\npair_style none\n"
    phys = physics("buried 1 1e-3 50")
    lc.run(SETUP + phys + f"run {n}\nrun 175\n" + lc.dump_line(1, "dump.end", COLS) + "run 0\n",
           one)
    lc.run(SETUP + phys + f"run {n}\nwrite_restart state.restart\n", two, name="in.first")
    lc.run(reread + "group tethered id 1:5\n" + phys + "run 175\n"
           + lc.dump_line(1, "dump.end", COLS) + "run 0\n", two, name="in.second")
    a, b = last_frame(one / "dump.end"), last_frame(two / "dump.end")
    assert np.sum(a["f_drag[10]"]) == 4
    for c in COLS[1:]:
        scale = np.max(np.abs(a[c])) + 1e-300
        err = np.max(np.abs(a[c] - b[c])) / scale
        assert err < 1e-12, c


@pytest.mark.parametrize("extra,message", [
    ("", "keyword 'buried' finds the particles buried below the bed surface: missing keyword "
         "'bed'"),
    ("bed plane 0.006 scheme frozen", "scheme frozen holds the drag of every particle"),
    ("bed plane 0.006 buried 0 1e-3 50", "keyword 'buried': expected a depth DEPTH > 0"),
    ("bed plane 0.006 buried 1 1e-3 2.5", "expected a whole number of steps EVERY"),
])
def test_errors(tmp_path, extra, message):
    keyword = "" if "buried" in extra else " buried 1 1e-3 50"
    text = SETUP + f"fix drag all nearbed/drag model standard rho_f 1000 nu 1e-6 fluid uniform " \
                   f"{U} 0 0 {extra}{keyword}\nrun 1\n"
    out = lc.run(text, tmp_path, check=False)
    assert out.returncode != 0
    assert message in " ".join(out.stdout.split()), out.stdout[-2000:]
