"""Terminal settling velocity of one sphere in quiescent fluid (fluid uniform 0 0 0, model
standard, buoyancy on) against the root of the force balance with Cheng's (2009) law:
    3 pi mu D U g(U D / nu) = (rho_p - rho_f) g pi D^3 / 6.
"""
import math

import pytest

import liggghts_case as lc
from oracles import bisect, cheng_g

RHO_F, NU, RHO_P, G = 1000.0, 1e-6, 2650.0, 9.81


def diameter_for(re):
    # the force balance solved for D at a given terminal Re: D^3 = 18 nu^2 Re g(Re) / ((s-1) g)
    s = RHO_P / RHO_F
    return (18 * NU ** 2 * re * cheng_g(re) / ((s - 1) * G)) ** (1.0 / 3.0)


def terminal_velocity(d):
    mu = RHO_F * NU
    weight = (RHO_P - RHO_F) * G * math.pi * d ** 3 / 6
    return bisect(lambda u: 3 * math.pi * mu * d * u * cheng_g(u * d / NU) - weight, 0.0, 10.0)


@pytest.mark.parametrize("re_target", [0.1, 10.0, 100.0])
def test_terminal_velocity_matches_cheng(tmp_path, re_target):
    d = diameter_for(re_target)
    u_expected = terminal_velocity(d)
    # response time with the drag at terminal Re; 40 of them make the transient negligible
    tau = RHO_P * d ** 2 / (18 * RHO_F * NU * cheng_g(re_target))
    dt = tau / 50
    L = 20 * d
    script = lc.header((0, L, 0, L, 0, L), boundary="p p p", skin=0.1 * d) + f"""
create_atoms 1 single {L/2} {L/2} {L/2} units box
set atom 1 diameter {d!r} density {RHO_P}
fix gravi all gravity {G} vector 0 0 -1
fix drag all nearbed/drag model standard rho_f {RHO_F} nu {NU} fluid uniform 0 0 0 buoyancy 0 0 -{G}
fix integr all nve/sphere
timestep {dt!r}
run 1900
{lc.dump_line(20, "dump.settle", ["id", "vz", "f_drag[4]"])}
run 100
"""
    lc.run(script, tmp_path)
    frames = lc.read_dump(tmp_path / "dump.settle")
    vz = [fr["vz"][0] for _, fr in frames]
    u_sim = -vz[-1]
    re_sim = frames[-1][1]["f_drag[4]"][0]
    print(f"Re target {re_target}: D = {d:.4e} m, U = {u_sim:.6e} m/s (expected {u_expected:.6e}),"
          f" Re = {re_sim:.4f}")
    assert abs(u_sim - u_expected) / u_expected < 5e-3
    # steady: the last frames agree
    assert abs(vz[-1] - vz[0]) / abs(vz[-1]) < 1e-4
    assert abs(re_sim - u_sim * d / NU) < 1e-9 * re_sim
