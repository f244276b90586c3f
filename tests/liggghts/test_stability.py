"""Stability of the explicit drag in LIGGGHTS' velocity Verlet, with each particle's own relaxation
time tau = m / (3 pi mu D A) (doc/fix_nearbed_drag.txt, "Stability").

The force of a step is evaluated at the half-step velocity, so for a fixed A the velocity relative
to the fluid is multiplied by 1 - dt/tau per step (nearbed_drag_scheme.h; the derivation is
checked against the integrator written out in tests/unit/test_drag_law.cpp). Here LIGGGHTS itself
is checked against that factor, and the fix's warning (1 < dt/tau < 2) and errors (dt/tau >= 2, at
a run's setup and during a run) against the tau of the law actually applied: Stokes
tau_p = rho_p D^2 / (18 mu), divided by A = f(0.5) = 1.70056 at contact for A1/A2
(Xie et al. 2023 eq. 4), by A = (4.8^2/24) eps^(1-3.7) for Di Felice (1994) at Re = 0, by
A = 150 (1-eps)/(18 eps) for Ergun (Gidaspow 1994 eq. 5.81) at Re = 0."""
import math
import re

import numpy as np
import pytest

import liggghts_case as lc
from oracles import cheng_g

RHO_F, NU, D, RHO_P = 1000.0, 1e-6, 1e-3, 2650.0
MU = RHO_F * NU
TAU_P = RHO_P * D * D / (18 * MU)      # 0.147222 s
BOX = (0, 0.01, 0, 0.01, 0, 0.01)


def one_particle(fix_args, dt, run="run 10", extra="", velocity="0.01 0 0", z=0.005):
    return lc.header(BOX) + f"""
create_atoms 1 single 0.005 0.005 {z} units box
set atom 1 diameter {D} density {RHO_P}
velocity all set {velocity} units box
{extra}
fix drag all nearbed/drag {fix_args}
fix integr all nve/sphere
timestep {dt!r}
{lc.dump_line(1, "dump.s", ["id", "x", "vx", "vz", "f_drag[6]"])}
{run}
"""


def numbers_of(message_re, text):
    m = re.search(message_re, text)
    assert m, text[-1500:]
    return [float(g) for g in m.groups()]


@pytest.mark.parametrize("ratio", [0.5, 1.5])
def test_relative_velocity_decays_by_one_minus_dt_over_tau(tmp_path, ratio):
    """Stokes drag in fluid at rest: v(n+1) / v(n) = 1 - dt/tau from the second step on."""
    out = lc.run(one_particle(f"model stokes rho_f {RHO_F} nu {NU} fluid uniform 0 0 0",
                              ratio * TAU_P), tmp_path)
    vx = np.array([fr["vx"][0] for _, fr in lc.read_dump(tmp_path / "dump.s")])
    factors = vx[2:] / vx[1:-1]
    print("per-step factors", factors)
    assert np.allclose(factors, 1.0 - ratio, rtol=1e-12, atol=0)
    if ratio < 1.0:
        assert "WARNING" not in out.stdout
    else:
        expected = ("WARNING: fix nearbed/drag (id drag): the explicit drag oscillates at the run's "
                    "start: atom 1 has tau = m/(3 pi mu D A) = 0.147222 (A = 1), dt = 0.220833 "
                    "gives dt/tau = 1.5, above the limit 1: its velocity relative to the fluid "
                    "changes sign every step (unstable from dt/tau = 2); a monotone time step is "
                    "below 0.147222 (")
        assert expected in out.stdout, out.stdout[-1500:]


def test_unstable_time_step_stops_before_any_output(tmp_path):
    """The issue's case: Stokes drag at dt = 100 tau_p lost the particle with exit code 0 after
    positions of 1e16 reached the dump. Now the run's setup stops, before the dump is written."""
    out = lc.run(one_particle(f"model stokes rho_f {RHO_F} nu {NU} fluid uniform 0 0 0",
                              100 * TAU_P, run="run 100"), tmp_path, check=False)
    assert out.returncode != 0
    expected = ("ERROR: Fix nearbed/drag (id drag): the explicit drag is unstable: atom 1 has tau "
                "= m/(3 pi mu D A) = 0.147222 (A = 1), dt = 14.7222 gives dt/tau = 100, not below "
                "the limit 2 of the scheme; a stable time step is below 0.294444 (")
    assert expected in out.stdout, out.stdout[-1500:]
    assert lc.read_dump(tmp_path / "dump.s") == []


@pytest.mark.parametrize("model,extra,a_expected", [
    # A1/A2 at contact: the wall factor f(0.5) = 1 + 0.6235/0.89
    ("A2", "bed plane 0.0045", 1 + 0.6235 / 0.89),
    # Di Felice at Re = 0: (4.8^2/24) eps^(1-3.7), eps = 0.3: the blow-up at 0.15 tau_p
    ("difelice", "voidfraction 0.3", 4.8 ** 2 / 24 * 0.3 ** (1 - 3.7)),
    # Ergun at Re = 0, eps = 0.3
    ("ewy", "voidfraction 0.3", 150 * 0.7 / (18 * 0.3)),
])
def test_stiff_law_is_seen_at_setup(tmp_path, model, extra, a_expected):
    """dt = 0.15 tau_p: stable for Stokes drag, unstable where A > 2/0.15 = 13.3 (Di Felice,
    Ergun at eps = 0.3), oscillating for A2 at contact (dt = 0.9 tau_p there)."""
    dt = (0.9 if model == "A2" else 0.15) * TAU_P
    out = lc.run(one_particle(f"model {model} rho_f {RHO_F} nu {NU} fluid uniform 0 0 0 {extra}",
                              dt, velocity="0 0 0"), tmp_path, check=False)
    tau, a, dt_seen, ratio = numbers_of(
        r"atom 1 has tau = m/\(3 pi mu D A\) = (\S+) \(A = (\S+)\), dt = (\S+) gives "
        r"dt/tau = (\S+),", out.stdout)
    assert abs(a - a_expected) < 1e-5 * a_expected
    assert abs(tau - TAU_P / a_expected) < 1e-5 * tau
    assert abs(ratio - dt / (TAU_P / a_expected)) < 1e-5 * ratio
    if dt / (TAU_P / a_expected) >= 2:
        assert out.returncode != 0
        assert "ERROR: Fix nearbed/drag (id drag): the explicit drag is unstable: atom 1" in out.stdout
    else:
        assert out.returncode == 0
        assert "WARNING: fix nearbed/drag (id drag): the explicit drag oscillates at the run's start" \
            in out.stdout


def test_coupled_void_fraction_change_is_checked_at_the_next_run(tmp_path):
    """The coupling sets nearbed_voidfraction before every `run N pre no post no`: the setup of
    each run recomputes tau with the new eps. Ergun at eps = 0.6: A = 5.56, dt/tau = 0.83 at
    dt = 0.15 tau_p; at eps = 0.3, A = 19.4 and dt/tau = 2.9: the second run stops."""
    script = lc.header(BOX) + f"""
create_atoms 1 single 0.005 0.005 0.005 units box
set atom 1 diameter {D} density {RHO_P}
fix ef all property/atom nearbed_voidfraction scalar yes no no 0.6
fix drag all nearbed/drag model ewy rho_f {RHO_F} nu {NU} fluid coupled
fix integr all nve/sphere
timestep {0.15 * TAU_P!r}
run 5
set atom 1 property/atom nearbed_voidfraction 0.3
run 5 pre no post no
"""
    out = lc.run(script, tmp_path, check=False)
    assert out.returncode != 0
    assert "WARNING" not in out.stdout
    tau, a, _, ratio = numbers_of(
        r"ERROR: Fix nearbed/drag \(id drag\): the explicit drag is unstable: atom 1 has tau = "
        r"m/\(3 pi mu D A\) = (\S+) \(A = (\S+)\), dt = (\S+) gives dt/tau = (\S+), not below the "
        r"limit 2 of the scheme", out.stdout)
    assert abs(a - 150 * 0.7 / (18 * 0.3)) < 1e-5 * a
    assert abs(ratio - 0.15 * a) < 1e-5 * ratio


def test_instability_during_a_run_stops_at_that_step(tmp_path):
    """A sphere carried towards the bed plane by the fluid (it moves with the fluid: Re = 0, A2 =
    f(h/D)). At dt = 1.5 tau_p it starts at h/D = 3 with dt/tau = 1.5 f(3) = 1.66 (a warning) and
    the run stops at the first step where 1.5 f(h/D) reaches 2 (h/D = 0.99), naming the step."""
    w = 1e-3
    script = one_particle(f"model A2 rho_f {RHO_F} nu {NU} fluid uniform 0 0 {-w} bed plane 0.002",
                          1.5 * TAU_P, run="run 100", velocity=f"0 0 {-w}", z=0.005)
    out = lc.run(script, tmp_path, check=False)
    assert out.returncode != 0
    assert "WARNING: fix nearbed/drag (id drag): the explicit drag oscillates at the run's start" \
        in out.stdout
    step, tag, tau, a, dt, ratio, vx, vy, vz = numbers_of(
        r"ERROR on proc 0: Fix nearbed/drag \(id drag\): the explicit drag is unstable at step "
        r"(\d+): atom (\d+) has tau = m/\(3 pi mu D A\) = (\S+) \(A = (\S+)\), dt = (\S+) gives "
        r"dt/tau = (\S+), not below the limit 2 of the scheme; velocity \((\S+), (\S+), (\S+)\); "
        r"a stable time step is below", out.stdout)
    wall = lambda hd: 1 + 0.6235 / (2 * max(hd, 0.5) - 0.11)
    # the drift is exact (no force): h/D at step n is 3 - n w dt / D
    hd_at = lambda n: 3.0 - n * w * 1.5 * TAU_P / D
    assert tag == 1 and (vx, vy, vz) == (0.0, 0.0, -w)
    assert abs(a - wall(hd_at(step))) < 1e-5 * a
    assert abs(ratio - 1.5 * a) < 1e-5 * ratio
    assert 1.5 * wall(hd_at(step)) >= 2 > 1.5 * wall(hd_at(step - 1))
    frames = lc.read_dump(tmp_path / "dump.s")
    assert frames[-1][0] == step - 1
    assert all(np.isfinite(fr["vz"][0]) and abs(fr["vz"][0] + w) < 1e-12 for _, fr in frames)


def test_largest_dt_over_tau_is_an_output(tmp_path):
    """Global vector element 6: max over the group of dt 3 pi mu D A / m (Stokes: dt / tau_p)."""
    script = lc.header(BOX) + f"""
create_atoms 1 single 0.003 0.005 0.005 units box
create_atoms 1 single 0.007 0.005 0.005 units box
set atom 1 diameter {D} density {RHO_P}
set atom 2 diameter {2 * D} density {RHO_P}
fix drag all nearbed/drag model stokes rho_f {RHO_F} nu {NU} fluid uniform 0 0 0
timestep {0.3 * TAU_P!r}
variable r equal f_drag[6]
run 1
print "ratio ${{r}}"
"""
    out = lc.run(script, tmp_path)
    ratio = float(re.search(r"^ratio (\S+)", out.stdout, re.M).group(1))
    assert abs(ratio - 0.3) < 1e-12        # the smaller sphere: tau = tau_p; the larger 4 tau_p


def slope_of(law, re, rel=1e-3):
    """s = d ln A / d ln Re (central difference)."""
    return math.log(law(re * (1 + rel)) / law(re * (1 - rel))) / math.log((1 + rel) / (1 - rel))


@pytest.mark.parametrize("ratio", [0.8, 1.5])
def test_re_dependent_law_is_checked_with_one_plus_s(tmp_path, ratio):
    """A law whose A grows with Re moves the explicit limits from dt/tau to (1 + s) dt/tau,
    s = d ln A/d ln Re (nearbed_drag_scheme.h; the stability map, docs/bench_stability.md). A sphere
    at Re_p = 100 in the standard law (s = 0.496): dt/tau = 0.8 is monotone for a constant A but
    (1 + s) dt/tau = 1.2 oscillates (the warning); dt/tau = 1.5 gives 2.24, beyond the limit 2
    (the error before anything is output, and the stable step 2 tau/(1 + s))."""
    u = 100 * NU / D
    a = cheng_g(100.0)
    s = slope_of(cheng_g, 100.0)
    tau = TAU_P / a
    script = one_particle(f"model standard rho_f {RHO_F} nu {NU} fluid uniform {u!r} 0 0",
                          ratio * tau, run="run 1", velocity="0 0 0")
    out = lc.run(script, tmp_path, check=False)
    text = (r"atom 1 has tau = m/\(3 pi mu D A\) = (\S+) \(A = (\S+)\), dt = (\S+) gives dt/tau = "
            r"(\S+) and, with s = d ln A/d ln Re = (\S+) at Re_p = (\S+), \(1 \+ s\) dt/tau = "
            r"(\S+), ")
    if ratio < 1:
        assert out.returncode == 0, out.stdout[-1500:]
        got = numbers_of(r"WARNING: fix nearbed/drag \(id drag\): the explicit drag oscillates at "
                         r"the run's start: " + text + r"above the limit 1: its velocity relative "
                         r"to the fluid changes sign every step \(unstable from \(1 \+ s\) dt/tau "
                         r"= 2\); a monotone time step is below (\S+)", out.stdout)
        stable = tau / (1 + s)
    else:
        assert out.returncode != 0
        got = numbers_of(r"ERROR: Fix nearbed/drag \(id drag\): the explicit drag is unstable: "
                         + text + r"not below the limit 2 of the scheme; a stable time step is "
                         r"below (\S+)", out.stdout)
        stable = 2 * tau / (1 + s)
        assert lc.read_dump(tmp_path / "dump.s") == []
    t, a_out, dt, r, s_out, re_out, r_eff, step = got
    assert abs(a_out - a) < 1e-5 * a and abs(t - tau) < 1e-5 * tau
    assert abs(r - ratio) < 1e-5 and abs(re_out - 100) < 1e-4
    assert abs(s_out - s) < 1e-4 and 0.49 < s < 0.50
    assert abs(r_eff - (1 + s) * ratio) < 1e-4
    assert abs(step - stable) < 1e-5 * stable
