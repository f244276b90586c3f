"""Spheres held at h/D = 0.5, 0.75, 1, 2, 5 in the laminar open channel (fluid channel, bed plane):
the fix's force is F = 3 pi mu D u(h) A(h/D, Re_p) with u(h) = UMAX (2q - q^2), q = (z - Z0)/H,
to 1e-10 relative, with A from Xie et al. (2023) typed independently in tests/oracles.py."""
import math

import pytest

import liggghts_case as lc
from oracles import a1, a2

RHO_F, NU, D = 1000.0, 1e-6, 1e-3
HEIGHTS = [0.5, 0.75, 1.0, 2.0, 5.0]
Z0, DEPTH, UMAX = 0.002, 0.01, 0.05


@pytest.mark.parametrize("model,law,extra", [
    ("A1", a1, ""),
    ("A2", a2, ""),
    ("A2", lambda hd, re: a2(hd, re, alpha=0.3, beta1=0.5, beta2=0.1),
     "alpha 0.3 beta1 0.5 beta2 0.1"),
])
def test_held_sphere_force(tmp_path, model, law, extra):
    L = 2 * D * len(HEIGHTS)
    lines = [lc.header((0, L, 0, 2 * D, 0, Z0 + DEPTH), skin=1e-4)]
    for k, hd in enumerate(HEIGHTS):
        lines.append(f"create_atoms 1 single {(2 * k + 1) * D} {D} {Z0 + hd * D} units box")
    lines.append(f"set group all diameter {D} density 2650")
    lines.append(f"fix drag all nearbed/drag model {model} rho_f {RHO_F} nu {NU} "
                 f"fluid channel {Z0} {DEPTH} {UMAX} bed plane {Z0} {extra}")
    lines.append(lc.dump_line(1, "dump.held", ["id", "z", "f_drag[1]", "f_drag[2]", "f_drag[3]",
                                               "f_drag[4]", "f_drag[5]", "f_drag[6]"]))
    lines.append("run 1")
    lc.run("\n".join(lines), tmp_path)
    _, fr = lc.read_dump(tmp_path / "dump.held")[-1]
    mu = RHO_F * NU
    for k, hd in enumerate(HEIGHTS):
        q = (fr["z"][k] - Z0) / DEPTH
        u = UMAX * (2 * q - q * q)
        re = u * D / NU
        a = law(hd, re)
        f_expected = 3 * math.pi * mu * D * u * a
        print(f"{model} h/D {hd}: Re {re:.3f} A {a:.6f} F {fr['f_drag[1]'][k]:.9e} ({f_expected:.9e})")
        assert abs(fr["f_drag[1]"][k] - f_expected) <= 1e-10 * f_expected
        assert fr["f_drag[2]"][k] == 0.0 and fr["f_drag[3]"][k] == 0.0
        assert abs(fr["f_drag[4]"][k] - re) <= 1e-10 * re
        assert abs(fr["f_drag[5]"][k] - hd) <= 1e-10
        assert abs(fr["f_drag[6]"][k] - a) <= 1e-10 * a
