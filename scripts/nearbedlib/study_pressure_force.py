"""The fluctuating pressure's force on the grains of a coupled bedload run, per bed area.

`nearbed transport` gives two figures of the force of the fluid on the grains: the drag of the
coupling record and what the fluid's momentum balance leaves for them (the drive on the fluid
minus the floor's and the lid's stresses). The second holds, beside the drag, the force of the
pressure's fluctuations p' (the solver's kinematic p: the mean gradient and the hydrostatic part
are not in it), which the fluid passes to the grains through their pressure-gradient force
-V_p rho_f grad p. Summed over the cells, the solid's share of it,

    F_p = -rho_f sum_cells (1 - eps) dp/dx V / (Lx Ly) = rho_f sum_cells eps dp/dx V / (Lx Ly),

the two equal because dp/dx sums to zero over a mesh periodic along x.

This study evaluates it from the written fields (p, voidfraction) of the case's single-block
mesh, periodic along the flow, where OpenFOAM's Gauss linear gradient of a cell field is the
central difference (p[i+1] - p[i-1]) / (2 dx); the mean over the write times from the steady
start of transport.json, with its standard error between write times, against the difference of
the two figures (docs/transport.md).

    /usr/bin/python3 scripts/nearbed study pressure-force path/to/cases/bedload   # after its Allrun
"""
import json
import math
import os
import re

import numpy as np

from . import foam_case


def pressure_force_per_area(p, eps, shape, lengths, rho_f):
    """rho_f sum(eps dp/dx V) / (Lx Ly), the force along x of the pressure on the solid, of cell
    fields p (kinematic) and eps on a uniform nx x ny x nz block (x fastest, as blockMesh
    numbers the cells), periodic along x."""
    nx, ny, nz = shape
    lx, ly, h = lengths
    if len(p) != nx * ny * nz or len(eps) != len(p):
        raise ValueError(f"{len(p)} and {len(eps)} cells for a {nx}x{ny}x{nz} mesh")
    dx = lx / nx
    p3, e3 = p.reshape(nz, ny, nx), eps.reshape(nz, ny, nx)
    dpdx = (np.roll(p3, -1, axis=2) - np.roll(p3, 1, axis=2)) / (2 * dx)
    volume = dx * (ly / ny) * (h / nz)
    return rho_f * float(np.sum(e3 * dpdx)) * volume / (lx * ly)


def case_mesh(cfd):
    """(nx, ny, nz) from constant/runParameters and (Lx, Ly, H) from system/blockMeshDict."""
    def number(path, name):
        m = re.search(rf"^\s*{name}\s+([-+0-9.eE]+)\s*;", open(path).read(), re.M)
        if not m:
            raise SystemExit(f"nearbed study pressure-force: no '{name}' in {path}")
        return float(m.group(1))
    run = os.path.join(cfd, "constant", "runParameters")
    mesh = os.path.join(cfd, "system", "blockMeshDict")
    shape = tuple(int(number(run, n)) for n in ("nx", "ny", "nz"))
    return shape, tuple(number(mesh, n) for n in ("Lx", "Ly", "H"))


def cmd_pressure_force(args):
    case = os.path.abspath(args.case)
    summary_path = os.path.join(case, "transport.json")
    if not os.path.isfile(summary_path):
        raise SystemExit(f"nearbed study pressure-force: no {summary_path}: run the case's "
                         "Allrun first")
    with open(summary_path) as f:
        s = json.load(f)
    cfd = os.path.join(case, "CFD")
    shape, lengths = case_mesh(cfd)
    rho_f = float(s["parameters"]["rho_f"])
    times = sorted((float(d), d) for d in os.listdir(cfd)
                   if re.fullmatch(r"[0-9.eE+-]+", d) and float(d) >= s["averaged_from_s"]
                   and os.path.isfile(os.path.join(cfd, d, "p")))
    if not times:
        raise SystemExit(f"nearbed study pressure-force: no written p after "
                         f"t = {s['averaged_from_s']} s")
    forces = [pressure_force_per_area(foam_case.read_internal_field(os.path.join(cfd, d, "p")),
                                      foam_case.read_internal_field(
                                          os.path.join(cfd, d, "voidfraction")),
                                      shape, lengths, rho_f) for _, d in times]
    mean = float(np.mean(forces))
    err = float(np.std(forces, ddof=1) / math.sqrt(len(forces))) if len(forces) > 1 else math.nan
    gap = s["drag_fluid_balance_Pa"] - s["drag_per_area_Pa"]
    print(f"{case}: {shape[0]}x{shape[1]}x{shape[2]} cells, {len(times)} write times from "
          f"t = {times[0][0]:g} s")
    print(f"  pressure's force on the grains  {mean:+.4e} +- {err:.1e} Pa per bed area")
    print(f"  fluid balance - coupling drag   {gap:+.4e} Pa ({s['drag_fluid_balance_Pa']:.4e} - "
          f"{s['drag_per_area_Pa']:.4e})")
    return 0


def add_arguments(p):
    """The options of `nearbed study pressure-force`."""
    p.add_argument("case", help="a bedload case after its run (transport.json written)")
    p.set_defaults(func=cmd_pressure_force)
