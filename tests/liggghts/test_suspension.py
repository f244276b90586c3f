"""fix nearbed/lubrication's suspension dashpots ('suspension PHI_M') in LIGGGHTS runs, against
the decay of a shear wave in a face-centred cubic lattice worked out here by hand
(doc/fix_nearbed_lubrication.txt, "Suspension"):

The dashpot of a pair, c_ij = w (c_i + c_j)/2 with c_i = 30 eta_p V / (phi sum_j w r^2) and
eta_p = mu (5/2) phi (phi/phi_m) / (1 - phi/phi_m) (Boyer, Guazzelli & Pouliquen 2011, less
Einstein's term), is the same for the 12 neighbours of a lattice grain at one gap:
c = 30 eta_p V / (12 phi r^2). In a wave u_x = U sin(k z) over the (100) planes (spacing
delta = a/2, a the cube's edge) the 4 neighbours at (+-1, 0, +-1) a/2 have n_x^2 = 1/2 and the
others none (in their own plane, or n_x = 0), so that

    m du_i/dt = -c (2 u_i - u(z + delta) - u(z - delta)),   the rate  lambda = 4 (c/m) sin^2(k delta/2)

(the continuum limit: (5/4) eta_p k^2 / (rho phi), 5/4 the lattice's <n_x^2 n_z^2> over the
isotropic 1/15). The fix's backward-Euler step of all the dashpots together gives each step
the factor 1/(1 + lambda dt), however stiff a grain's dashpots are (dt/m sum_j c = 16 here at
the long step); the planes at the wave's nodes held still (no integrator) do not change it.
The same on 1 and 2 ranks, newton off and on, and the forces sum to zero; after read_restart
the solve starts where it left off.
"""
import math
import re

import numpy as np
import pytest

import liggghts_case as lc
from test_lubrication import DENSITY, GRAN, MU, R

PHI = 0.5           # the solid fraction the grains read (nearbed_voidfraction 0.5)
PHI_M = 0.585
GAP = 0.2           # the lattice's gap over R_eff, inside the default reach 0.5
CELLS = (3, 3, 8)   # cubes of the lattice along x, y, z; the wave spans z once
AMPLITUDE = 1e-5    # m/s: the grains move 1e-7 m, 4e-3 of the gap
COLS = ["id", "x", "y", "z", "vx", "vy", "vz", "fx", "fy", "fz"]


def lattice():
    r_eff = R / 2
    nn = 2 * R + GAP * r_eff               # the nearest neighbours' distance
    a = nn * math.sqrt(2)
    basis = [(0, 0, 0), (0.5, 0.5, 0), (0.5, 0, 0.5), (0, 0.5, 0.5)]
    atoms = [((i + b[0]) * a, (j + b[1]) * a, (k + b[2]) * a)
             for i in range(CELLS[0]) for j in range(CELLS[1]) for k in range(CELLS[2])
             for b in basis]
    return a, nn, atoms


def expected_factor(dt, whole=False):
    """1/(1 + lambda dt) of the wave, from the closed form above; with `whole` (dashpots on the
    whole relative velocity, c = 6 eta_p V / (12 phi r^2)) all 8 neighbours of the planes
    above and below act on u_x with their full c: lambda = 16 (c/m) sin^2(k delta/2), whose
    continuum limit is eta_p k^2/(rho phi) (the lattice is isotropic for these)."""
    a, nn, _ = lattice()
    volume = 4 / 3 * math.pi * R ** 3
    x = PHI / PHI_M
    eta_p = MU * 2.5 * PHI * x / (1 - x)
    c = (6 if whole else 30) * eta_p * volume / (12 * PHI * nn ** 2)
    k = 2 * math.pi / (CELLS[2] * a)
    rate = (16 if whole else 4) * c / (DENSITY * volume) * math.sin(k * a / 4) ** 2
    return 1 / (1 + rate * dt), c * dt / (DENSITY * volume)


def script(dt, steps, processors="* * *", newton="off", hold_nodes=False, whole=False):
    a, _, atoms = lattice()
    box = [CELLS[0] * a, CELLS[1] * a, CELLS[2] * a]
    head = lc.header((0, box[0], 0, box[1], 0, box[2]), boundary="p p p", skin=0.4 * R,
                     processors=processors).replace("newton off", f"newton {newton}")
    lines = [head + GRAN.format(tangential="history" if newton == "off" else "no_history")]
    k = 2 * math.pi / box[2]
    for x in atoms:
        lines.append(f"create_atoms 1 single {x[0]!r} {x[1]!r} {x[2]!r} units box")
    lines.append(f"set group all diameter {2 * R!r} density {DENSITY}")
    for i, x in enumerate(atoms, start=1):
        lines.append(f"set atom {i} vx {AMPLITUDE * math.sin(k * x[2])!r} vy 0.0 vz 0.0")
    # the wave's nodes, z = 0 and z = box/2, held still
    node = [i for i, x in enumerate(atoms, start=1)
            if hold_nodes and min(abs(x[2]), abs(x[2] - box[2] / 2)) < 1e-9]
    if node:
        lines.append("group nodes id " + " ".join(map(str, node)))
        lines.append("group free subtract all nodes")
        lines.append("set group nodes vx 0.0")
    lines += [
        f"fix eps all property/atom nearbed_voidfraction scalar yes no no {1 - PHI}",
        f"timestep {dt!r}",
        "fix move {} nve/sphere".format("free" if node else "all"),
        f"fix lub all nearbed/lubrication mu {MU} films no suspension {PHI_M}"
        + (" dashpots whole" if whole else ""),
        lc.dump_line(1, "dump.f", COLS),
        "thermo_style custom step f_lub[5] f_lub[7]",
        "thermo 1",
        f"run {steps}",
        'print "suspension $(f_lub[5]) $(f_lub[6]) $(f_lub[7])"',
    ]
    return "\n".join(lines) + "\n"


def run(workdir, dt, steps=12, nprocs=1, **kw):
    workdir.mkdir(exist_ok=True)
    out = lc.run(script(dt, steps, **kw), workdir, nprocs=nprocs)
    frames = lc.read_dump(workdir / "dump.f")
    m = re.search(r"^suspension (\S+) (\S+) (\S+)$", out.stdout, re.M)
    return frames, tuple(float(g) for g in m.groups())


def amplitudes(frames):
    """The wave's amplitude in each frame: (2/N) sum vx sin(k z)."""
    a, _, _ = lattice()
    k = 2 * math.pi / (CELLS[2] * a)
    return np.array([2 * np.mean(f["vx"] * np.sin(k * f["z"])) for _, f in frames])


@pytest.mark.parametrize("dt,whole", [(1e-3, False), (2e-5, False), (1e-3, True)])
def test_shear_wave_decays_by_the_backward_euler_factor(tmp_path, dt, whole):
    factor, pair_ratio = expected_factor(dt, whole)
    frames, (pairs, power, iterations) = run(tmp_path / "run", dt, whole=whole)
    amp = amplitudes(frames)
    steps = np.array([s for s, _ in frames])
    measured = (amp[-1] / amp[1]) ** (1 / (steps[-1] - steps[1]))
    assert measured == pytest.approx(factor, rel=1e-6), (measured, factor, pair_ratio)
    assert pairs == 12 * len(lattice()[2]) / 2
    assert power > 0
    if dt == 1e-3:
        assert 12 * pair_ratio > 2      # a stiff network: dt/m sum_j c of each grain
        assert iterations >= 1          # (the whole dashpots' wave is one mode of the solve)
    # the motion stays the wave's: a z velocity only of the order of the pairs' turn as the
    # planes slide (a displacement over the distance of 1e-4), forces that sum to zero
    last = frames[-1][1]
    assert np.max(np.abs(last["vz"])) < 1e-4 * AMPLITUDE
    for d in ("fx", "fy", "fz"):
        assert abs(np.sum(last[d])) < 1e-9 * np.max(np.abs(last["fx"]))


def test_held_nodes_leave_the_wave_as_it_is(tmp_path):
    factor, _ = expected_factor(1e-3)
    frames, _ = run(tmp_path / "run", 1e-3, hold_nodes=True)
    amp = amplitudes(frames)
    measured = (amp[-1] / amp[1]) ** (1 / (len(amp) - 2))
    assert measured == pytest.approx(factor, rel=1e-6)


@pytest.mark.parametrize("newton", ["off", "on"])
def test_two_ranks_give_the_same_velocities(tmp_path, newton):
    one, _ = run(tmp_path / "one", 1e-3, nprocs=1, newton=newton)
    two, counts = run(tmp_path / "two", 1e-3, nprocs=2, processors="1 1 2", newton=newton)
    assert counts[0] == 12 * len(lattice()[2]) / 2
    for (s1, f1), (s2, f2) in zip(one, two):
        assert s1 == s2
        # the solve ends at 1e-8 of its right-hand side, in another order of sums on 2 ranks
        np.testing.assert_allclose(f2["vx"], f1["vx"], rtol=0, atol=1e-8 * AMPLITUDE)


def restart_scripts(dt, steps, fix_id="lub"):
    """The wave for `steps` steps, a restart file, `steps` more: in one process, and read back
    in a second with the fixes defined again (fix_id: the suspension's with the same ID, or with
    another, which does not take up the stored starting point)."""
    first = script(dt, steps).replace(f"run {steps}\n", f"run {steps}\nwrite_restart wave.restart\n")
    one = first + f"run {steps}\n"
    lines = ["newton off", "read_restart wave.restart", "atom_modify sort 0 0",
             "communicate single vel yes", f"neighbor {0.4 * R!r} bin",
             GRAN.format(tangential="history"),
             f"fix eps all property/atom nearbed_voidfraction scalar yes no no {1 - PHI}",
             f"timestep {dt!r}", "fix move all nve/sphere",
             f"fix {fix_id} all nearbed/lubrication mu {MU} films no suspension {PHI_M}",
             lc.dump_line(1, "dump.f", COLS),
             f"thermo_style custom step f_{fix_id}[5] f_{fix_id}[7]", "thermo 1", f"run {steps}"]
    return first, one, "\n".join(lines) + "\n"


def iterations(text):
    """The solve's iterations on the thermo lines (step, pairs, iterations)."""
    return [int(float(w[2])) for w in (l.split() for l in text.splitlines())
            if len(w) == 3 and w[0].isdigit()]


def test_restart_keeps_the_solves_starting_point(tmp_path):
    """After read_restart the solve starts from the grains' last change as in one process: the
    same iterations at each step of the second run and the same velocities to the solve's
    tolerance; a fix of another ID starts from v* alone (other iterations)."""
    dt, steps = 1e-3, 6
    for d in ("one", "two", "other"):
        (tmp_path / d).mkdir()
    first, one, second = restart_scripts(dt, steps)
    out_one = lc.run(one, tmp_path / "one")
    lc.run(first, tmp_path / "two", name="in.first")
    out_two = lc.run(second, tmp_path / "two", name="in.second")
    lc.run(first, tmp_path / "other", name="in.first")
    out_other = lc.run(restart_scripts(dt, steps, "lub2")[2], tmp_path / "other", name="in.second")
    tail_one = iterations(out_one.stdout)[-(steps + 1):]
    tail_two = iterations(out_two.stdout)[-(steps + 1):]
    tail_other = iterations(out_other.stdout)[-(steps + 1):]
    assert tail_one == tail_two, (tail_one, tail_two)
    assert tail_other != tail_two, (tail_other, tail_two)
    a = lc.read_dump(tmp_path / "one" / "dump.f")[-1][1]
    b = lc.read_dump(tmp_path / "two" / "dump.f")[-1][1]
    np.testing.assert_allclose(b["vx"], a["vx"], rtol=0, atol=1e-8 * AMPLITUDE)
