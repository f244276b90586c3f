"""The fluid's forces on particles in the coupled solver.

- Rest: a sphere on the bed in fluid at rest feels the pressure-gradient force -rho_f V_p g, so
  with its weight (rho_p - rho_f) V_p g (Archimedes), which the floor carries: it does not drift
  and the fluid stays at rest.
- Tracer: a small sphere carried by the developed laminar channel flow gets the same drag with
  `fluid coupled` (the solver's field interpolated) as with `fluid channel` (the analytic
  half-Poiseuille profile u = (f/nu)(H z - z^2/2), Bird, Stewart & Lightfoot 2002, eq. 2.2-18),
  within the interpolation error of the field (reported for both schemes).
"""
import math

import numpy as np
import pytest

from nearbedlib import coupled_case as cc
from nearbedlib.lammps_dump import read_dump
from oracles import cheng_g

D, RHO_P, RHO_F, NU, G = 1e-3, 2500.0, 1000.0, 1e-4, 9.81
BOX = (0.01, 0.005, 0.01)
V_P = math.pi / 6 * D ** 3


def dump_after_fix(case, every, columns):
    """Append a dump of the drag fix's columns to the DEM script (after the fix exists)."""
    path = case + "/DEM/in.coupled"
    with open(path, "a") as f:
        fmt = " ".join(["%d"] + ["%.17g"] * (len(columns) - 1))
        f.write(f"dump d all custom {every} dump.forces {' '.join(columns)}\n"
                f'dump_modify d sort id format "{fmt}"\n')


def hertz_rest_overlap(weight, youngs=5e6, poisson=0.45):
    """Overlap of a sphere resting on a wall of its material under `weight` [N]: Hertz,
    F = (4/3) E* sqrt(R) d^(3/2), 1/E* = 2 (1 - nu^2)/E (Johnson 1985, Contact Mechanics, 4.2)."""
    e_star = youngs / (2 * (1 - poisson ** 2))
    return (3 * weight / (4 * e_star * math.sqrt(D / 2))) ** (2.0 / 3.0)


def test_rest_on_the_bed(tmp_path):
    # on the floor at the Hertz overlap of its submerged weight: at rest from the start
    z0 = 0.5 * D - hertz_rest_overlap((RHO_P - RHO_F) * V_P * G)
    # DEM step a twentieth of the Hertz contact time (about 3e-4 s here)
    case = cc.make_case(tmp_path / "rest", box=BOX, cells=(4, 2, 4), nu=NU, rho_f=RHO_F,
                        end=0.05, dem_dt=1e-5,
                        dem_body=cc.particle_lines([(0.0043, 0.0021, z0)], D, RHO_P),
                        contacts={"restitution": 0.1}, coupling={"checkInterval": "10"})
    dump_after_fix(case, 1000, ["id", "z", "vx", "vy", "vz", "fx", "fy", "fz",
                               "f_drag_nearbed_fpg[1]", "f_drag_nearbed_fpg[2]",
                               "f_drag_nearbed_fpg[3]"])
    cc.run(case)
    frames = read_dump(case + "/DEM/dump.forces")
    _, last = frames[-1]
    fpg = np.array([last[f"f_drag_nearbed_fpg[{k}]"][0] for k in (1, 2, 3)])
    # -rho_f V_p g: the fluid at rest has no pressure gradient beyond the hydrostatic one
    assert np.allclose(fpg, [0.0, 0.0, RHO_F * V_P * G], rtol=0, atol=1e-9 * RHO_F * V_P * G)
    # the floor carries (rho_p - rho_f) V_p g: the particle is at rest
    zs = np.array([fr["z"][0] for _, fr in frames[len(frames) // 2:]])
    assert np.ptp(zs) < 1e-6 * D
    assert abs(last["vx"][0]) < 1e-9 and abs(last["vy"][0]) < 1e-9
    u = cc.internal_field(case, "0.05", "U")
    assert np.abs(u).max() < 1e-9


@pytest.mark.parametrize("scheme", ["cellPoint", "cell"])
def test_tracer_in_the_channel(tmp_path, scheme):
    """A sphere of D/10 at rest in the developed channel (drive pressureGradient, free-slip top),
    2.6 mm above the bed, far from cell faces: the coupled drag against the analytic one; the
    sphere's own source is 1e-3 of the fluid's, so it does not change the flow."""
    d = 1e-4
    depth = BOX[2]
    f = 0.01                           # kinematic drive [m/s^2]
    def u(z):
        return f / NU * (depth * z - z * z / 2)
    nz = 8
    zc = (np.arange(nz) + 0.5) * depth / nz
    u0 = "nonuniform List<vector> %d (%s)" % (
        4 * 2 * nz, " ".join(f"({u(z)!r} 0 0)" for z in zc for _ in range(4 * 2)))
    z_p = 0.0026
    body = cc.particle_lines([(0.0037, 0.0013, z_p)], d, RHO_P)
    case = cc.make_case(tmp_path / scheme, box=BOX, cells=(4, 2, nz), nu=NU, rho_f=RHO_F,
                        end=0.003, gravity=(0, 0, 0), dem_body=body, u0=u0, dem_dt=1e-5,
                        drive={"drive": "pressureGradient", "gradP": f"({-f!r} 0 0)"},
                        coupling={"interpolation": scheme})
    # held at rest: not integrated
    path = case + "/DEM/in.coupled"
    text = open(path).read().replace("fix integr all nve/sphere\n", "")
    open(path, "w").write(text)
    dump_after_fix(case, 10, ["id", "z", "f_drag[1]", "f_drag[4]", "f_drag_nearbed_uf[1]"])
    cc.run(case)
    _, last = read_dump(case + "/DEM/dump.forces")[-1]
    re = u(z_p) * d / NU
    a = cheng_g(re)
    analytic = 3 * math.pi * RHO_F * NU * d * a * u(z_p)
    err = (last["f_drag[1]"][0] - analytic) / analytic
    # interpolation error of the profile: linear interpolation of a parabola over cells of
    # h = H/nz misses u'' h^2/8 between nodes, here twice (the point values are means of the
    # cells around them); the cell value is u at the cell centre
    h = depth / nz
    curvature = f / NU * h * h / 8 / u(z_p)
    z_centre = (math.floor(z_p / h) + 0.5) * h
    bound = {"cellPoint": 2 * curvature,
             "cell": abs(u(z_centre) - u(z_p)) / u(z_p) + curvature}[scheme]
    print(f"{scheme}: u_f {last['f_drag_nearbed_uf[1]'][0]:.6g} vs u(z) {u(z_p):.6g}; "
          f"drag error {err:+.4f}, interpolation bound {bound:.4f}")
    assert abs(err) < bound
