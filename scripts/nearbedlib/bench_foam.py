"""Cost of nearbedFoam against the packaged pimpleFoam on the open-channel case.

Both solvers run the same clear-fluid problem (eps = 1, no particle source) on the same
3-D mesh, schemes and linear solvers; pimpleFoam gets the slope force as an fvOptions
source.  Each configuration runs the two solvers back to back, `--repeats` pairs in ABBA
order; the rates are the fastest run of each solver and the ratio is the median of the
paired ratios, so both are measured under the same machine load.  Cost is the
master's ExecutionTime between the first and the last `--steps` time steps (start-up and
the first step excluded), reported as cells x steps per second per core.

    /usr/bin/python3 scripts/nearbed bench foam                 # default grids, 1 and 2 ranks
    /usr/bin/python3 scripts/nearbed bench foam --nz 8 16 --nprocs 1
"""

import os
import re
import tempfile
from pathlib import Path

from . import foam_case as fc
from .channel import half_poiseuille

# Linear solvers of a production run (the test cases solve to 1e-12 instead)
BENCH_FV_SOLUTION = """FoamFile { version 2.0; format ascii; class dictionary; object fvSolution; }
solvers
{
    p      { solver PCG; preconditioner DIC; tolerance 1e-7; relTol 0.01; }
    pFinal { $p; relTol 0; }
    U      { solver PBiCGStab; preconditioner DILU; tolerance 1e-8; relTol 0; }
    UFinal { $U; }
}
PIMPLE
{
    momentumPredictor yes;
    nOuterCorrectors 1;
    nCorrectors 2;
    nNonOrthogonalCorrectors 0;
    pRefCell 0;
    pRefValue 0;
}
"""


def make_case(root, nz, solver, nprocs, steps, courant):
    """Channel of 2H x H x H with cubic cells, nz over the depth, for `solver`."""
    case = fc.channel_case(Path(root) / f"{solver}_nz{nz}_np{nprocs}", nz=nz, nx=2 * nz,
                           ny=nz, lx=0.02, ly=0.01, h=0.01)
    par = fc.case_parameters(case)
    u_surface = half_poiseuille(par["H"], par["gS"], par["nu"], par["H"])
    dt = courant * (par["H"] / nz) / u_surface
    fc.set_entries(case / "system" / "controlDict", deltaT=repr(dt),
                   endTime=repr(dt * steps), writeInterval=repr(10 * dt * steps))
    (case / "system" / "fvSolution").write_text(BENCH_FV_SOLUTION)
    if solver == "pimpleFoam":
        fc.make_pimple_case(case)
    if nprocs > 1:
        fc.set_entries(case / "system" / "decomposeParDict", numberOfSubdomains=nprocs,
                       n=f"({nprocs} 1 1)")
        fc.run(["decomposePar", "-force"], case)
    return case, 2 * nz * nz * nz


def step_cost(log):
    """Seconds per time step from the ExecutionTime lines, the first step excluded."""
    times = [float(t) for t in re.findall(r"^ExecutionTime = (\S+) s", log, re.M)]
    if len(times) < 3:
        raise ValueError("too few time steps in the log")
    return (times[-1] - times[0]) / (len(times) - 1)


def measure(root, nz, nprocs, steps, repeats, courant):
    """Seconds per step of nearbedFoam and pimpleFoam, run in pairs.

    Returns (cells, best seconds per step of each solver, median of the paired ratios).
    The order within a pair alternates (ABBA) so that a drifting machine load cancels.
    """
    solvers = ("nearbedFoam", "pimpleFoam")
    cases = {s: make_case(root, nz, s, nprocs, steps, courant) for s in solvers}
    best, ratios = {}, []
    for rep in range(repeats):
        cost = {}
        for solver in (solvers if rep % 2 == 0 else solvers[::-1]):
            _, log = fc.run([fc.solver_path(solver)], cases[solver][0], nprocs=nprocs)
            cost[solver] = step_cost(log)
            best[solver] = min(best.get(solver, cost[solver]), cost[solver])
        ratios.append(cost["nearbedFoam"] / cost["pimpleFoam"])
    ratios.sort()
    return cases["nearbedFoam"][1], best, ratios[len(ratios) // 2]


def cmd_foam(args):
    print("| cells | ranks | nearbedFoam cells/s/core | pimpleFoam cells/s/core |"
          " cost ratio nearbedFoam/pimpleFoam (median of pairs) |")
    print("|---:|---:|---:|---:|---:|")
    with tempfile.TemporaryDirectory(dir=args.workdir) as root:
        for nz in args.nz:
            for nprocs in args.nprocs:
                steps = max(10, int(args.cell_steps / (2 * nz ** 3)))
                cells, best, ratio = measure(root, nz, nprocs, steps, args.repeats,
                                             args.courant)
                rate = {s: cells / (t * nprocs) for s, t in best.items()}
                print(f"| {cells} | {nprocs} | {rate['nearbedFoam']:.3g} |"
                      f" {rate['pimpleFoam']:.3g} | {ratio:.3f} |", flush=True)
    return 0


def add_arguments(parser):
    """The options of `nearbed bench foam`."""
    parser.add_argument("--nz", type=int, nargs="+", default=[8, 16, 24, 32],
                        help="cells over the depth (mesh 2nz x nz x nz)")
    parser.add_argument("--nprocs", type=int, nargs="+", default=[1, 2],
                        help="MPI ranks")
    parser.add_argument("--cell-steps", type=float, default=2e6,
                        help="cells x time steps per run (sets the number of steps; the"
                        " ExecutionTime clock ticks at 0.01 s)")
    parser.add_argument("--repeats", type=int, default=5,
                        help="pairs of runs; best rates and the median paired ratio are kept")
    parser.add_argument("--courant", type=float, default=0.5,
                        help="Courant number of the surface velocity")
    parser.add_argument("--workdir", type=os.path.abspath,
                        help="where to build the cases (default: a temp dir)")
    parser.set_defaults(func=cmd_foam)
