"""What skipping what the scene does not need buys in the coupled bedload case: speed-up and change
of the transport rate of each switch (docs/bench_skips.md).

Each configuration runs a copy of cases/bedload from its saved bed with its Allrun (-end, -model,
-np, and the settings the table was measured with: bedload_runs.former_defaults, cells of
2 D x 2 D x 1 D, 50 DEM steps of 1e-5 s per fluid step); the reference does everything (static
particles exchanged, every input sent, no hold of buried particles, the wall factor at every
height); each other configuration turns one switch on, the last all of them:

    static   couplingProperties staticParticles cached (the frozen bottom kept by the fluid side)
    inputs   allInputs no (only the inputs the drag law reads)
    buried   fix nearbed/drag ... buried DEPTH SPEED EVERY
    hcut     fix nearbed/drag ... hcut H (the free-particle law above h/D = H)
    adaptive couplingProperties couplingInterval adaptive (adaptiveCoeffs of --adaptive)

Per run: the wall time, the time of the DEM and of the coupling summed over the run's coupling
steps (the solver's record), and the transport rate q = sum(V_p u_p) / (Lx Ly) of the mobile grains averaged over
the frames of the second half of the run. The speed-up is the reference's time over the run's;
the change of q is relative to the reference's q. Runs are interleaved over --rounds.

    /usr/bin/python3 scripts/nearbed bench skips                           # docs/bench_skips.md
    /usr/bin/python3 scripts/nearbed bench skips --end 0.02 --np 1 --switches static   # smoke
"""
import math
import os
import re
import tempfile
import time

import numpy as np

from . import bedload_runs
from . import coupled_case as cc
from .lammps_dump import read_dump

SWITCHES = ("static", "inputs", "buried", "hcut", "adaptive")


def settings(on, args):
    """couplingProperties entries and fix keywords of a configuration (the switches in on)."""
    coupling = {"staticParticles": "cached" if "static" in on else "exchanged",
                "allInputs": "no" if "inputs" in on else "yes"}
    if "adaptive" in on:
        coupling["couplingInterval"] = "adaptive"
        coupling["adaptiveCoeffs"] = "{ " + args.adaptive + " }"
    fix = ""
    if "buried" in on:
        fix += " buried " + " ".join(args.buried)
    if "hcut" in on:
        fix += f" hcut {args.hcut!r}"
    return coupling, fix


def prepare(root, name, on, args):
    case = bedload_runs.fresh_copy(os.path.join(root, name))
    coupling, fix = settings(on, args)
    props = os.path.join(case, "CFD", "constant", "couplingProperties")
    with open(props) as f:
        text = f.read()
    entries = "".join(f"{k:<15} {v};\n" for k, v in coupling.items())
    text = text.replace('#include "$FOAM_CASE/constant/runParameters"',
                        entries + '\n#include "$FOAM_CASE/constant/runParameters"')
    with open(props, "w") as f:
        f.write(text)
    script = os.path.join(case, "DEM", "in.bedload")
    with open(script) as f:
        text = f.read()
    coupled = "fluid coupled bed coupled\""
    if coupled not in text:
        raise RuntimeError(f"{script}: no '{coupled}' in the coupled fix line")
    with open(script, "w") as f:
        f.write(text.replace(coupled, "fluid coupled bed coupled" + fix + "\""))
    return case


def transport_rate(case):
    frames = read_dump(os.path.join(case, "DEM", "post", "particles.dump"))
    lx, ly = 0.016, 0.008
    q = []
    for _, fr in frames[len(frames) // 2:]:
        mobile = fr["type"] == 1
        q.append(np.sum(4 / 3 * math.pi * fr["radius"][mobile] ** 3 * fr["vx"][mobile])
                 / (lx * ly))
    return float(np.mean(q)) if q else math.nan


def run(case, args):
    start = time.time()
    bedload_runs.run_allrun(case, ["-theta", repr(args.theta), "-model", args.model,
                                     "-end", repr(args.end), "-np", str(args.nprocs)]
                            + bedload_runs.former_defaults(args.model), check=True)
    wall = time.time() - start
    rec = cc.read_record(case)
    impulse, fluid, open_ = cc.momentum_vectors(rec)
    closure = float(np.abs(fluid + impulse - open_).max() / np.abs(impulse).max())
    # totals over the run: the adaptive interval changes the number of steps
    dem = float(np.sum(rec["t_dem"]))
    coupling = float(np.sum(rec["t_to_particles"] + rec["t_gather"] + rec["t_deposit"]))
    steps = len(rec["time"])
    with open(os.path.join(case, "CFD", "log.nearbedFoam")) as f:
        log = f.read()
    sent = re.findall(r"to the particles +(.*)", log)
    return dict(wall=wall, dem=dem, coupling=coupling, steps=steps, q=transport_rate(case),
                closure=closure, volume=float(rec["volume_error"].max()),
                inputs=sent[0].strip() if sent else "")


def cmd_skips(args):
    configs = [("reference", ())] + [(s, (s,)) for s in args.switches]
    if len(args.switches) > 1:
        configs.append(("all", tuple(args.switches)))
    root = args.keep or tempfile.mkdtemp(prefix="nearbed_skips_")
    results = {name: [] for name, _ in configs}
    for r in range(args.rounds):
        for name, on in configs:
            case = prepare(root, f"{name}", on, args)
            res = run(case, args)
            results[name].append(res)
            print(f"round {r + 1} {name:9s}: wall {res['wall']:.1f} s, {res['steps']} coupling "
                  f"steps, DEM {res['dem']:.2f} s, coupling {res['coupling']:.2f} s, "
                  f"q {res['q']:.4e} m^2/s, "
                  f"momentum closes to {res['closure']:.1e}, volume {res['volume']:.1e}; "
                  f"sent: {res['inputs']}", flush=True)

    def median(name, key):
        return float(np.median([x[key] for x in results[name]]))

    ref = {k: median("reference", k) for k in ("wall", "dem", "coupling", "q", "steps")}
    print(f"\nbedload, model {args.model}, Theta {args.theta}, {args.end} s from the saved bed, "
          f"{args.nprocs} rank(s), median of {args.rounds} round(s)")
    print("| switch | wall [s] | speed-up (wall) | DEM + coupling [s] | speed-up (DEM + coupling) "
          "| coupling steps | q [m^2/s] | change of q | balances |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name, _ in configs:
        w, d, c, q, n = (median(name, k) for k in ("wall", "dem", "coupling", "q", "steps"))
        closure = max(x["closure"] for x in results[name])
        volume = max(x["volume"] for x in results[name])
        dq = (q - ref["q"]) / abs(ref["q"]) if ref["q"] else math.nan
        print(f"| {name} | {w:.1f} | {ref['wall'] / w:.3f} | {d + c:.1f} | "
              f"{(ref['dem'] + ref['coupling']) / (d + c):.3f} | {n:.0f} | {q:.4e} | "
              f"{100 * dq:+.2f} % | "
              f"momentum {closure:.0e}, volume {volume:.0e} |")
    return 0


def add_arguments(p):
    """The options of `nearbed bench skips`."""
    p.add_argument("--end", type=float, default=1.0, help="simulated time per run [s] (1)")
    p.add_argument("--np", type=int, default=1, dest="nprocs", help="ranks per run (1)")
    p.add_argument("--theta", type=float, default=0.3, help="Shields number (0.3)")
    p.add_argument("--model", default="A2", help="drag law (A2)")
    p.add_argument("--switches", nargs="+", default=list(SWITCHES), choices=SWITCHES,
                   help="the switches measured (all)")
    p.add_argument("--buried", nargs=3, default=["1", "1e-3", "10"],
                   metavar=("DEPTH", "SPEED", "EVERY"), help="keyword buried (1 1e-3 10)")
    p.add_argument("--hcut", type=float, default=5.0, help="keyword hcut (5)")
    p.add_argument("--adaptive", default="maxRelaxation 1; maxParticleCourant 0.5; "
                   "maxFluidCourant 1; maxDeltaT 1e-3;",
                   help="the adaptiveCoeffs entries of switch adaptive (the documented limits "
                   "of the checks, at most 100 DEM steps)")
    p.add_argument("--rounds", type=int, default=1, help="interleaved rounds (1)")
    p.add_argument("--keep", help="run the cases here instead of a temporary directory")
    p.set_defaults(func=cmd_skips)
