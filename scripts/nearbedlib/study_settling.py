"""Settling of one sphere in the coupled solver against the force balance, over the cell size,
with and without the self-induced velocity correction (selfInducedVelocity).

A glass sphere (D = 1 mm, rho_p = 2500) in a viscous liquid (rho_f = 1000, nu = 1e-4; Re = 0.08)
falls from rest in a box periodic in x and y, between walls 60 D apart; U/U_t is its velocity
averaged over 0.2 to 0.5 s over the terminal velocity of (rho_p - rho_f) V g = 3 pi mu D A U
(Cheng 2009: the law of model `standard`, drag_law.cheng_g). Two box widths put the sphere at two
positions within its cells (the error depends on where in a cell the sphere is).

    /usr/bin/python3 scripts/nearbed study settling                 # 1.5, 3, 5 D; about 4 min
    /usr/bin/python3 scripts/nearbed study settling --cells 3 5 --widths 30
"""
import math
import os
import tempfile

import numpy as np

from . import coupled_case as cc
from . import drag_law
from .lammps_dump import read_dump

D, RHO_P, RHO_F, NU, G = 1e-3, 2500.0, 1000.0, 1e-4, 9.81


def terminal_velocity():
    u = (RHO_P - RHO_F) * G * D * D / (18 * RHO_F * NU)
    for _ in range(50):
        u = ((RHO_P - RHO_F) * math.pi / 6 * D ** 3 * G
             / (3 * math.pi * RHO_F * NU * D * float(drag_law.cheng_g(u * D / NU))))
    return u


def settle(root, cell, width, self_induced):
    lx, lz = width * D, 60 * D
    n = (round(lx / (cell * D)),) * 2 + (round(lz / (cell * D)),)
    name = f"h{cell:g}_w{width:g}_{self_induced}"
    case = cc.make_case(os.path.join(root, name), box=(lx, lx, lz), cells=n, nu=NU, rho_f=RHO_F,
                        end=0.5, dt=1e-3, write_interval=0.5, top="lid",
                        dem_body=cc.particle_lines([(0.37 * lx, 0.41 * lx, 0.75 * lz)], D, RHO_P),
                        dem_after='dump d all custom 50 dump.p id vz\n'
                                  'dump_modify d format "%d %.12g"\n',
                        coupling={"selfInducedVelocity": self_induced})
    cc.run(case, timeout=7200)
    frames = read_dump(os.path.join(case, "DEM", "dump.p"))
    t = np.array([step * 1e-4 for step, _ in frames])
    v = -np.array([fr["vz"][0] for _, fr in frames])[t >= 0.2] / terminal_velocity()
    return v.mean(), v.min(), v.max()


def cmd_settling(args):
    root = args.keep or tempfile.mkdtemp(prefix="nearbed_settling_")
    print(f"U_t = {terminal_velocity():.6g} m/s; cases in {root}")
    print("cells [D]  width [D]   U/U_t uncorrected (min-max)   U/U_t stokeslet (min-max)")
    for cell in args.cells:
        for width in args.widths:
            if width / cell != round(width / cell):
                continue
            raw = settle(root, cell, width, "none")
            fixed = settle(root, cell, width, "stokeslet")
            print(f"{cell:8g} {width:10g}   {raw[0]:.4f} ({raw[1]:.3f}-{raw[2]:.3f})"
                  f"         {fixed[0]:.4f} ({fixed[1]:.3f}-{fixed[2]:.3f})", flush=True)
    return 0


def add_arguments(p):
    """The options of `nearbed study settling`."""
    p.add_argument("--cells", type=float, nargs="+", default=[1.5, 3, 5],
                   help="cell sizes in diameters (1.5 3 5)")
    p.add_argument("--widths", type=float, nargs="+", default=[30, 60],
                   help="box widths in diameters (30 60)")
    p.add_argument("--keep", help="write the cases here instead of a temporary directory")
    p.set_defaults(func=cmd_settling)
