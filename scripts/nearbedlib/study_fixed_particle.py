"""The coupled solver's drag on one fixed sphere near the bed against the resolved reference
(data/resolved_sphere.csv; the paper's Fig. 6): the CFD-DEM counterpart of `nearbed validate`.

A sphere (D = 1 mm) is held at height h above the no-slip bed of a periodic laminar open channel
(H = 10 D, free-slip top, 30 D x 15 D, driven by a mean pressure gradient), the fluid starting
from the clear-channel profile; the coupled solver runs until the flow around the sphere is
steady (10 viscous times of a cell). A = F_x / (3 pi mu D u(h)), with u(h) the undisturbed
velocity: the horizontal mean of the fluid at height h over the cells far from the sphere
(where its disturbance has decayed), which in the resolved reference is the inflow profile.
Re_p = u(h) D / nu as in the reference. Per model and cell size the table gives A and its
error against the reference.

    /usr/bin/python3 scripts/nearbed study fixed-particle   # writes data/cfddem_fixed_particle.csv
    /usr/bin/python3 scripts/nearbed study fixed-particle --cells 7 --models A2 --points 1:0.1
"""
import csv
import math
import os
import re as re_module
import tempfile

import numpy as np

from . import coupled_case as cc
from . import environment
from .lammps_dump import read_dump

D, NU, RHO_F, RHO_P = 1e-3, 1e-4, 1000.0, 2500.0
H, LX, LY = 10 * D, 30 * D, 15 * D
# variant: (law, selfInducedVelocity, interpolation)
VARIANTS = {"standard": ("standard", "none", "cellPoint"), "ewy": ("ewy", "none", "cellPoint"),
            "A2": ("A2", "none", "cellPoint"), "A2+stokeslet": ("A2", "stokeslet", "cellPoint"),
            "standard+stokeslet": ("standard", "stokeslet", "cellPoint"),
            "A2+shares": ("A2", "none", "shares"), "standard+shares": ("standard", "none", "shares")}


def reference():
    rows = {}
    with open(environment.DATA / "resolved_sphere.csv") as f:
        lines = [l for l in f if not l.startswith("#")]
    for r in csv.DictReader(lines):
        rows[(float(r["h/D"]), float(r["Re_p"]))] = float(r["A"])
    return rows


def run_point(root, hd, re, nz, variant):
    """A = F_x / (3 pi mu D u(h)) of the coupled solver and the Re_p of its u(h)."""
    r = fixed_particle(root, hd, re, nz, variant)
    return r["A"], r["Re_ref"]


def fixed_particle(root, hd, re, nz, variant, dem_steps=10, void_fraction="divided"):
    """One coupled run of the held sphere at h/D = hd, Re_p = re on nz cells over the depth,
    with dem_steps DEM steps per fluid step and the void-fraction model void_fraction: a dict
    of A, Re_ref (the Re_p of the measured u(h)), the case folder, the simulated time and the
    solver's ExecutionTime (CPU) and ClockTime [s] at the end and after the first step."""
    model, self_induced, interpolation = VARIANTS[variant]
    h = hd * D
    u_h = re * NU / D
    f = u_h * NU / (H * h - h * h / 2)          # u(z) = (f/nu)(H z - z^2/2)
    u_max = f * H * H / (2 * NU)
    cell = H / nz
    dt = min(1e-3, 0.4 * cell / u_max)
    dt = float(f"{dt:.1g}")
    end = math.ceil(max(10 * cell * cell / NU, 20 * dt) / dt) * dt
    n = (round(LX / cell), round(LY / cell), nz)
    name = f"h{hd:g}_Re{re:g}_nz{nz}_{variant}"
    if (dem_steps, void_fraction) != (10, "divided"):
        name += f"_N{dem_steps}_{void_fraction}"
    zc = (np.arange(nz) + 0.5) * cell
    u0 = "nonuniform List<vector> %d (%s)" % (
        n[0] * n[1] * nz, " ".join(f"({f / NU * (H * z - z * z / 2)!r} 0 0)"
                                   for z in zc for _ in range(n[0] * n[1])))
    case = cc.make_case(os.path.join(root, name), box=(LX, LY, H), cells=n, nu=NU, rho_f=RHO_F,
                        dt=dt, end=end, write_interval=end, gravity=(0, 0, 0),
                        dem_dt=dt / dem_steps,
                        dem_body=cc.particle_lines([(0.41 * LX, 0.47 * LY, h)], D, RHO_P),
                        drive={"drive": "pressureGradient", "gradP": f"({-f!r} 0 0)"},
                        fix_args=f"model {model}" + (" bed plane 0" if model == "A2" else ""),
                        coupling={"selfInducedVelocity": self_induced,
                                  "voidFraction": void_fraction,
                                  "interpolation": interpolation}, u0=u0,
                        dem_after="dump d all custom 10 dump.f id f_drag[1]\n"
                                  'dump_modify d format "%d %.12g"\n')
    script = os.path.join(case, "DEM", "in.coupled")      # held: not integrated
    text = open(script).read().replace("fix integr all nve/sphere\n", "")
    open(script, "w").write(text)
    proc = cc.run(case, timeout=3600)
    clock = re_module.findall(r"^ExecutionTime = (\S+) s\s+ClockTime = (\S+) s", proc.stdout,
                              re_module.M)
    fx = read_dump(os.path.join(case, "DEM", "dump.f"))[-1][1]["f_drag[1]"][0]
    # undisturbed u(h): horizontal mean at height h over the cells far from the sphere
    times = [d for d in os.listdir(os.path.join(case, "CFD")) if d[0].isdigit() and d != "0"]
    latest = max(times, key=float)
    u = cc.internal_field(case, latest, "U")[:, 0].reshape(nz, n[1], n[0])
    xc = (np.arange(n[0]) + 0.5) * cell
    yc = (np.arange(n[1]) + 0.5) * cell
    far = ((np.abs(xc - 0.41 * LX)[None, :] > 5 * D) | (np.abs(yc - 0.47 * LY)[:, None] > 5 * D))
    profile = np.array([u[k][far].mean() for k in range(nz)])
    u_ref = np.interp(h, np.concatenate([[0.0], zc]), np.concatenate([[0.0], profile]))
    return {"A": fx / (3 * math.pi * RHO_F * NU * D * u_ref), "Re_ref": u_ref * D / NU,
            "case": case, "end_s": end, "execution_s": float(clock[-1][0]),
            "clock_s": float(clock[-1][1]), "execution_first_s": float(clock[0][0]),
            "clock_first_s": float(clock[0][1])}


def cmd_fixed_particle(args):
    ref = reference()
    points = ([tuple(float(v) for v in p.split(":")) for p in args.points] if args.points else
              [(hd, re) for re in (0.1, 1, 10) for hd in (0.52, 1, 2.5, 5)])
    root = args.keep or tempfile.mkdtemp(prefix="nearbed_fixed_particle_")
    rows = []
    print(f"cases in {root}\n  h/D   Re_p  cell/D  model          A coupled  A resolved  error")
    for hd, re in points:
        for nz in args.cells:
            for variant in args.models:
                a, re_ref = run_point(root, hd, re, nz, variant)
                a_ref = ref[(hd, re)]
                err = (a - a_ref) / a_ref
                rows.append(dict(hd=hd, Re_p=re, cell_D=round(10 / nz, 3), model=variant, A=a,
                                 A_resolved=a_ref, error=err, Re_ref=re_ref))
                print(f"{hd:5g} {re:6g} {10 / nz:7.2f}  {variant:13s} {a:9.4f} {a_ref:11.4f} "
                      f"{100 * err:+6.1f} %", flush=True)
    with open(args.out, "w", newline="") as f:
        f.write("# CFD-DEM drag of a fixed sphere near the bed against data/resolved_sphere.csv; "
                "A = F_x/(3 pi mu D u(h)), u(h) the undisturbed mean at height h. "
                "Regenerate: nearbed study fixed-particle\n")
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    print(f"wrote {args.out}")
    return 0


def add_arguments(p):
    """The options of `nearbed study fixed-particle`."""
    p.add_argument("--cells", type=int, nargs="+", default=[7, 3],
                   help="cells over the depth H = 10 D (default 7 3: cells of 1.43 D and 3.33 D)")
    p.add_argument("--models", nargs="+", default=["standard", "ewy", "A2", "A2+stokeslet"],
                   choices=list(VARIANTS))
    p.add_argument("--points", nargs="+", default=None, metavar="H:RE",
                   help="h/D:Re_p points (default: h/D 0.52 1 2.5 5 at Re_p 0.1 1 10)")
    p.add_argument("--out", default=str(environment.DATA / "cfddem_fixed_particle.csv"),
                   help="CSV written (default data/cfddem_fixed_particle.csv)")
    p.add_argument("--keep", help="write the cases here instead of a temporary directory")
    p.set_defaults(func=cmd_fixed_particle)
