"""fluid coupled / bed coupled read the per-atom properties that the coupling writes; here the
input script sets them (fix property/atom, set ... property/atom), and the force must follow the
closed forms of the laws (tests/oracles.py, typed from the papers). The pressure-gradient force
nearbed_fpg is added as given and kept out of the drag impulse. A non-finite or out-of-range input
stops the run naming the atom and the value (on whichever rank owns it); the clips the laws make
(h/D to contact, eps to eps_min) are counted and reported at the end of each run."""
import math
import re

import numpy as np
import pytest

import liggghts_case as lc
from oracles import a2, bisect, cheng_g

RHO_F, NU, D = 1000.0, 1e-6, 1e-3
COLS = ["id", "z", "f_drag[1]", "f_drag[2]", "f_drag[3]", "f_drag[4]", "f_drag[5]", "f_drag[6]"]


def base(props, fix_args):
    return lc.header((0, 0.01, 0, 0.01, 0, 0.01)) + f"""
create_atoms 1 single 0.005 0.005 0.0025 units box
set atom 1 diameter {D} density 2650
{props}
fix drag all nearbed/drag {fix_args}
{lc.dump_line(1, "dump.c", COLS)}
run 1
"""


def test_coupled_fluid_and_bed(tmp_path):
    props = """fix uf all property/atom nearbed_uf vector yes no no 0.02 0.0 -0.01
fix ef all property/atom nearbed_voidfraction scalar yes no no 0.6
fix zb all property/atom nearbed_zbed scalar yes no no 0.0015"""
    lc.run(base(props, f"model A2 rho_f {RHO_F} nu {NU} fluid coupled bed coupled"), tmp_path)
    fr = lc.read_dump(tmp_path / "dump.c")[-1][1]
    ur = (0.02, 0.0, -0.01)
    re = math.sqrt(sum(u * u for u in ur)) * D / NU
    hd = (0.0025 - 0.0015) / D
    a = a2(hd, re)
    for k, col in enumerate(("f_drag[1]", "f_drag[2]", "f_drag[3]")):
        assert abs(fr[col][0] - 3 * math.pi * RHO_F * NU * D * a * ur[k]) <= 1e-10 * abs(3 * math.pi * RHO_F * NU * D * a * 0.02)
    assert abs(fr["f_drag[5]"][0] - hd) < 1e-12


def test_coupled_void_fraction_reaches_hindered_law(tmp_path):
    # Ergun, Gidaspow (1994) eq. (5.81), per particle: A = (150 (1-eps)/eps + 1.75 Re)/18
    props = """fix uf all property/atom nearbed_uf vector yes no no 0.01 0.0 0.0
fix ef all property/atom nearbed_voidfraction scalar yes no no 0.6"""
    lc.run(base(props, f"model ewy rho_f {RHO_F} nu {NU} fluid coupled"), tmp_path)
    fr = lc.read_dump(tmp_path / "dump.c")[-1][1]
    re = 0.01 * D / NU
    a = (150 * 0.4 / 0.6 + 1.75 * re) / 18
    assert abs(fr["f_drag[6]"][0] - a) < 1e-12 * a
    assert fr["f_drag[5]"][0] == 0.0  # no bed given


def test_coupled_defaults_are_neutral(tmp_path):
    # properties not defined by the script: created with u_f = 0, eps = 1, z_bed = box bottom
    lc.run(base("velocity all set 0.001 0 0 units box",
                f"model A2 rho_f {RHO_F} nu {NU} fluid coupled bed coupled"), tmp_path)
    fr = lc.read_dump(tmp_path / "dump.c")[-1][1]
    assert fr["f_drag[1]"][0] < 0.0                       # fluid at rest: drag opposes motion
    assert abs(fr["f_drag[5]"][0] - 2.5) < 1e-12


def test_non_finite_input_stops_the_run(tmp_path):
    # finite input whose Re overflows to infinity: the force is not finite
    out = lc.run(base("", f"model standard rho_f {RHO_F} nu {NU} fluid uniform 1e308 0 0"),
                 tmp_path, check=False)
    assert out.returncode != 0
    assert "non-finite drag on atom 1" in out.stdout, out.stdout[-600:]


def test_impulse_window_and_reset(tmp_path):
    """A held particle in steady flow feels a constant drag F: after N steps its impulse is N dt F
    (the force evaluated at the run setup does not count), and fix_modify ID impulse reset starts a
    new window."""
    dt = 1e-5
    script = lc.header((0, 0.01, 0, 0.01, 0, 0.01)) + f"""
create_atoms 1 single 0.005 0.005 0.0025 units box
set atom 1 diameter {D} density 2650
fix drag all nearbed/drag model A2 rho_f {RHO_F} nu {NU} fluid uniform 0.01 0 0 bed plane 0
timestep {dt}
{lc.dump_line(5, "dump.i", COLS + ["f_drag[7]"])}
run 10
run 10
fix_modify drag impulse reset
run 5
"""
    lc.run(script, tmp_path)
    frames = {step: fr for step, fr in lc.read_dump(tmp_path / "dump.i")}
    f = frames[10]["f_drag[1]"][0]
    assert f > 0
    assert abs(frames[10]["f_drag[7]"][0] - 10 * dt * f) < 1e-12 * 10 * dt * f
    assert abs(frames[20]["f_drag[7]"][0] - 20 * dt * f) < 1e-12 * 20 * dt * f
    # after the reset at step 20 the window holds the 5 steps of the last run
    assert abs(frames[25]["f_drag[7]"][0] - 5 * dt * f) < 1e-12 * 5 * dt * f


PROPS = """fix uf all property/atom nearbed_uf vector yes no no 0.01 0 0
fix ef all property/atom nearbed_voidfraction scalar yes no no 0.6
fix zb all property/atom nearbed_zbed scalar yes no no 0.0015
fix fp all property/atom nearbed_fpg vector yes no no 0 0 0"""


@pytest.mark.parametrize("setting,message", [
    ("nearbed_uf nan 0 0", "atom 1: nearbed_uf = (nan, 0, 0) is not finite"),
    ("nearbed_uf 0 inf 0", "atom 1: nearbed_uf = (0, inf, 0) is not finite"),
    ("nearbed_voidfraction -0.5", "atom 1: nearbed_voidfraction = -0.5 is outside (0,1]"),
    ("nearbed_voidfraction 0", "atom 1: nearbed_voidfraction = 0 is outside (0,1]"),
    ("nearbed_voidfraction 1.5", "atom 1: nearbed_voidfraction = 1.5 is outside (0,1]"),
    ("nearbed_voidfraction nan", "atom 1: nearbed_voidfraction = nan is outside (0,1]"),
    ("nearbed_zbed nan", "atom 1: nearbed_zbed = nan is not finite"),
    ("nearbed_fpg 0 0 inf", "atom 1: nearbed_fpg = (0, 0, inf) is not finite"),
])
def test_invalid_coupled_input_is_named(tmp_path, setting, message):
    """The coupling writes the properties between runs: the next run stops at its setup with the
    atom and the value, before anything is output; a `run N pre no` (no setup: LIGGGHTS writes the
    previous run's state as the run's first frame) stops at its first step, before its output."""
    for pre in ("", " pre no post no"):
        script = lc.header((0, 0.01, 0, 0.01, 0, 0.01)) + f"""
create_atoms 1 single 0.005 0.005 0.0025 units box
set atom 1 diameter {D} density 2650
{PROPS}
fix drag all nearbed/drag model ewy rho_f {RHO_F} nu {NU} fluid coupled bed coupled
run 1
set atom 1 property/atom {setting}
{lc.dump_line(1, "dump.bad", ["id", "f_drag[1]"])}
run 1{pre}
"""
        out = lc.run(script, tmp_path, check=False)
        assert out.returncode != 0
        assert f"ERROR on proc 0: Fix nearbed/drag (id drag): {message} (" in out.stdout, \
            out.stdout[-1200:]
        frames = lc.read_dump(tmp_path / "dump.bad")
        if pre:
            assert [step for step, _ in frames] == [1]
            assert np.all(np.isfinite(frames[0][1]["f_drag[1]"]))
        else:
            assert frames == []


def test_zero_diameter_is_named(tmp_path):
    script = lc.header((0, 0.01, 0, 0.01, 0, 0.01)) + f"""
create_atoms 1 single 0.005 0.005 0.0025 units box
create_atoms 1 single 0.002 0.005 0.0025 units box
set atom 1 diameter {D} density 2650
set atom 2 diameter 0 density 2650
fix drag all nearbed/drag model A2 rho_f {RHO_F} nu {NU} fluid uniform 0.01 0 0 bed plane 0
run 1
"""
    out = lc.run(script, tmp_path, check=False)
    assert out.returncode != 0
    assert ("ERROR on proc 0: Fix nearbed/drag (id drag): atom 2: diameter 0 is not a positive "
            "finite number (") in out.stdout, out.stdout[-1200:]


def test_invalid_input_on_another_rank_is_named(tmp_path):
    """Only the rank that owns the atom knows: it writes the message itself (ranks other than 0
    have no screen in LIGGGHTS)."""
    script = lc.header((0, 0.01, 0, 0.01, 0, 0.01), processors="2 1 1") + f"""
create_atoms 1 single 0.0025 0.005 0.0025 units box
create_atoms 1 single 0.0075 0.005 0.0025 units box
set group all diameter {D} density 2650
{PROPS}
fix drag all nearbed/drag model ewy rho_f {RHO_F} nu {NU} fluid coupled bed coupled
run 1
set atom 2 property/atom nearbed_voidfraction -0.5
run 1
"""
    out = lc.run(script, tmp_path, nprocs=2, check=False)
    assert out.returncode != 0
    assert ("ERROR on proc 1: Fix nearbed/drag (id drag): atom 2: nearbed_voidfraction = -0.5 is "
            "outside (0,1]") in out.stdout, out.stdout[-1500:]


@pytest.mark.parametrize("prop,kind,expected", [
    ("nearbed_uf scalar yes no no 0", "a scalar", "a vector of 3 values"),
    ("nearbed_voidfraction vector yes no no 1 1 1", "a vector of 3 values", "a scalar"),
    ("nearbed_fpg scalar yes no no 0", "a scalar", "a vector of 3 values"),
    ("nearbed_zbed vector yes no no 0 0 0", "a vector of 3 values", "a scalar"),
])
def test_property_of_the_wrong_kind_is_named(tmp_path, prop, kind, expected):
    name = prop.split()[0]
    mode = "bed coupled" if name == "nearbed_zbed" else "fluid coupled"
    script = lc.header((0, 0.01, 0, 0.01, 0, 0.01)) + f"""
create_atoms 1 single 0.005 0.005 0.0025 units box
set atom 1 diameter {D} density 2650
fix p all property/atom {prop}
fix drag all nearbed/drag model A2 rho_f {RHO_F} nu {NU} fluid coupled bed coupled
run 1
"""
    out = lc.run(script, tmp_path, check=False)
    assert out.returncode != 0
    example = "vector yes no no 0 0 0" if expected.startswith("a vector") else "scalar yes no no 1"
    assert (f"ERROR: Fix nearbed/drag (id drag): {mode}: per-atom property '{name}' (fix p) is "
            f"{kind}; expected {expected}, e.g. 'fix ID all property/atom {name} {example}' (") \
        in out.stdout, out.stdout[-1200:]


def test_pressure_gradient_force_is_added_outside_the_impulse(tmp_path):
    """A held sphere (no integrator, v = 0) with nearbed_fpg = F: in fluid at rest the total force
    on it is F exactly and the drag and its impulse are zero; in flow the force is F plus the
    drag, and the impulse is N dt times the drag alone."""
    fpg = (1.5e-6, -2e-7, 3e-6)
    dt = 1e-5
    for uf in ((0.0, 0.0, 0.0), (0.01, 0.0, -0.004)):
        script = lc.header((0, 0.01, 0, 0.01, 0, 0.01)) + f"""
create_atoms 1 single 0.005 0.005 0.0025 units box
set atom 1 diameter {D} density 2650
fix uf all property/atom nearbed_uf vector yes no no {uf[0]} {uf[1]} {uf[2]}
fix fp all property/atom nearbed_fpg vector yes no no {fpg[0]} {fpg[1]} {fpg[2]}
fix drag all nearbed/drag model standard rho_f {RHO_F} nu {NU} fluid coupled
timestep {dt}
{lc.dump_line(10, "dump.f", ["id", "fx", "fy", "fz", "f_drag[1]", "f_drag[2]", "f_drag[3]",
                             "f_drag[7]", "f_drag[8]", "f_drag[9]"])}
run 10
"""
        lc.run(script, tmp_path)
        fr = lc.read_dump(tmp_path / "dump.f")[-1][1]
        re_p = math.sqrt(sum(u * u for u in uf)) * D / NU
        for k, (c, col) in enumerate(zip("xyz", ("f_drag[1]", "f_drag[2]", "f_drag[3]"))):
            drag = 3 * math.pi * RHO_F * NU * D * cheng_g(re_p) * uf[k]
            assert abs(fr[col][0] - drag) <= 1e-12 * 3e-6
            assert abs(fr["f" + c][0] - (fpg[k] + drag)) <= 1e-12 * 3e-6
            assert abs(fr[f"f_drag[{7 + k}]"][0] - 10 * dt * drag) <= 1e-12 * 3e-10


def test_pressure_gradient_force_balances_gravity(tmp_path):
    """fix gravity m g down and nearbed_fpg = m g up: a sphere at rest in fluid at rest stays at
    rest, exactly."""
    m = 2650 * math.pi * D ** 3 / 6
    script = lc.header((0, 0.01, 0, 0.01, 0, 0.01)) + f"""
create_atoms 1 single 0.005 0.005 0.0025 units box
set atom 1 diameter {D} density 2650
fix fp all property/atom nearbed_fpg vector yes no no 0 0 {m * 9.81!r}
fix gravi all gravity 9.81 vector 0 0 -1
fix drag all nearbed/drag model A2 rho_f {RHO_F} nu {NU} fluid coupled bed plane 0
fix integr all nve/sphere
timestep 1e-4
{lc.dump_line(100, "dump.b", ["id", "z", "vz", "fz"])}
run 100
"""
    lc.run(script, tmp_path)
    fr = lc.read_dump(tmp_path / "dump.b")[-1][1]
    assert abs(fr["z"][0] - 0.0025) < 1e-15 and abs(fr["vz"][0]) < 1e-15
    assert abs(fr["fz"][0]) < 1e-12 * m * 9.81


def test_pressure_gradient_force_gives_the_settling_velocity(tmp_path):
    """The fluid at rest buoys a sphere through its pressure gradient: nearbed_fpg = rho_f V g up,
    fix gravity m g down. The terminal velocity is the root of Cheng's (2009) force balance
    3 pi mu D U g(U D/nu) = (rho_p - rho_f) V g, as with the buoyancy keyword (test_settling.py)."""
    rho_p, g, re_target = 2650.0, 9.81, 10.0
    s = rho_p / RHO_F
    d = (18 * NU ** 2 * re_target * cheng_g(re_target) / ((s - 1) * g)) ** (1.0 / 3.0)
    weight = (rho_p - RHO_F) * g * math.pi * d ** 3 / 6
    u_expected = bisect(lambda u: 3 * math.pi * RHO_F * NU * d * u * cheng_g(u * d / NU) - weight,
                        0.0, 10.0)
    tau = rho_p * d ** 2 / (18 * RHO_F * NU * cheng_g(re_target))
    L = 20 * d
    script = lc.header((0, L, 0, L, 0, L), boundary="p p p", skin=0.1 * d) + f"""
create_atoms 1 single {L / 2} {L / 2} {L / 2} units box
set atom 1 diameter {d!r} density {rho_p}
fix fp all property/atom nearbed_fpg vector yes no no 0 0 {RHO_F * math.pi * d ** 3 / 6 * g!r}
fix gravi all gravity {g} vector 0 0 -1
fix drag all nearbed/drag model standard rho_f {RHO_F} nu {NU} fluid coupled
fix integr all nve/sphere
timestep {tau / 50!r}
run 1900
{lc.dump_line(20, "dump.settle", ["id", "vz"])}
run 100
"""
    lc.run(script, tmp_path)
    u_sim = -lc.read_dump(tmp_path / "dump.settle")[-1][1]["vz"][0]
    print(f"U = {u_sim:.6e} m/s, expected {u_expected:.6e}")
    assert abs(u_sim - u_expected) / u_expected < 5e-3


def test_clips_are_counted_and_reported(tmp_path):
    """Two spheres, one with its centre below the bed plane (h/D < 0.5, evaluated at contact),
    one above it: 10 steps give 10 clipped particle-steps, reported at the end of the run and as
    global vector element 4; the next run counts again from zero. With ewy and eps = 0.005 below
    eps_min = 0.01, element 5 counts the void-fraction clips."""
    script = lc.header((0, 0.01, 0, 0.01, 0, 0.01)) + f"""
create_atoms 1 single 0.003 0.005 0.0012 units box
create_atoms 1 single 0.007 0.005 0.004 units box
set group all diameter {D} density 2650
fix drag all nearbed/drag model A2 rho_f {RHO_F} nu {NU} fluid uniform 0.01 0 0 bed plane 0.001
timestep 1e-5
thermo_style custom step f_drag[4] f_drag[5]
thermo 10
run 10
run 5
"""
    out = lc.run(script, tmp_path)
    line = ("fix nearbed/drag (id drag): clipped in the law during this run (particle-steps, "
            "global vector elements 4 and 5): {} with h/D below contact, evaluated at h/D = 0.5; "
            "0 with eps below eps_min, evaluated at eps_min = 0.01\n")
    assert line.format(10) in out.stdout and line.format(5) in out.stdout, out.stdout[-2000:]
    assert re.search(r"^\s*10\s+10\s+0\s*$", out.stdout, re.M)
    assert re.search(r"^\s*15\s+5\s+0\s*$", out.stdout, re.M)

    script = lc.header((0, 0.01, 0, 0.01, 0, 0.01)) + f"""
create_atoms 1 single 0.005 0.005 0.004 units box
set atom 1 diameter {D} density 2650
fix ef all property/atom nearbed_voidfraction scalar yes no no 0.005
fix drag all nearbed/drag model ewy rho_f {RHO_F} nu {NU} fluid coupled
timestep 1e-6
run 7
"""
    out = lc.run(script, tmp_path)
    assert ("clipped in the law during this run (particle-steps, global vector elements 4 and 5): "
            "0 with h/D below contact, evaluated at h/D = 0.5; 7 with eps below eps_min, "
            "evaluated at eps_min = 0.01\n") in out.stdout, out.stdout[-2000:]
