"""Command line of scripts/nearbed (and of the `nearbed` command of a build, <build>/bin/nearbed).

Paths given on the command line are taken from the current directory.
"""
import argparse
import glob
import os
import shlex
import subprocess

import numpy as np

from . import (bed, bench_accuracy, bench_coupling, bench_foam, bench_liggghts, bench_skips,
               bench_step_cost,
               bench_stability, case_settings, channel, ensemble, environment, foam_case,
               held_bed,
               resolved_cli, study_experiment, study_filter, study_fixed_particle, study_pressure_force,
               study_settling, suspension_fabric, sweep_bedload, transport_report, validate)


def absolute_path(path):
    """argparse type: a path from the current directory, made absolute."""
    return os.path.abspath(path)


def dem_input(case):
    inputs = sorted(glob.glob(os.path.join(case, "DEM", "in.*")))
    if len(inputs) != 1:
        raise SystemExit(f"nearbed: expected one DEM/in.* input in {case}, found {len(inputs)}")
    return inputs[0]


def cmd_run(args):
    exe = args.liggghts or environment.program("liggghts")
    if not os.path.isfile(exe):
        raise SystemExit(f"nearbed run: --liggghts {exe} is not a file")
    script = dem_input(args.case)
    cmd = [str(exe), "-echo", "none", "-in", os.path.basename(script)]
    for name, value in args.var or []:
        cmd += ["-var", name, value]
    cmd = environment.mpi_command(cmd, args.np)
    print("nearbed run:", " ".join(shlex.quote(c) for c in cmd), flush=True)
    return subprocess.call(cmd, cwd=os.path.dirname(script), env=environment.run_environment())


def cmd_transport(args):
    """An ensemble's folder (nearbed ensemble) combines its states, any other is one run."""
    if ensemble.is_ensemble(args.case):
        return ensemble.cmd_transport(args)
    return transport_report.cmd_transport(args)


def cmd_bed(args):
    try:
        props = bed.bed_properties(bed.read_data(args.data), frozen_type=args.frozen_type)
    except bed.DataFileError as err:
        raise SystemExit(f"nearbed bed: {err}")
    print(f"nearbed bed: {args.data}")
    print(bed.report(props))
    if args.suspension_fabric:
        data = bed.read_data(args.data)
        d = float(np.mean(data["diameter"]))
        top = props["zsurf"] - d
        edges = props["zfrozen"] + d * np.arange(0.0, (top - props["zfrozen"]) / d + 1e-9, 1.0)
        print(suspension_fabric.report(suspension_fabric.slab_viscosities(data, edges), d))
    if args.include:
        with open(args.include, "w") as f:
            f.write(bed.include_text(props, os.path.basename(args.data)))
        print(f"  wrote {args.include}")
    return 0


def cmd_suspension_stress(args):
    """The shear stress the suspension dashpots carried in a coupled run, from its dump."""
    import re
    from . import bedload_case, lammps_dump
    log = os.path.join(args.case, "DEM", "log.liggghts")
    try:
        p = bedload_case.read_parameters(log, bedload_case.COUPLED_KEYS)
    except bedload_case.CaseError as err:
        raise SystemExit(f"nearbed suspension-stress: {err}")
    text = open(log, errors="replace").read()
    found = re.search(r"^suspension: .*phi_m (\S+), phi/phi_m at most (\S+), pairs to gaps of "
                      r"(\S+) R_eff", text, re.M)
    if not found:
        raise SystemExit(f"nearbed suspension-stress: {log} has no 'suspension:' line (a run of "
                         "Allrun -suspension 1)")
    phi_m, cap, reach = (float(v) for v in found.groups())
    whole = bool(re.search(r"^suspension: .*dashpots on the whole relative velocity", text, re.M))
    dump = os.path.join(args.case, "DEM", "post", "particles.dump")
    box = ((0.0, p["Lx"]), (0.0, p["Ly"]), (p["zfloor"], p["zfloor"] + p["H"]))
    frames = []
    try:
        for k, (step, f) in enumerate(lammps_dump.iter_frames(dump)):
            if step * p["dt"] >= args.from_time and k % args.every == 0:
                f["box"] = box
                frames.append(f)
    except lammps_dump.TruncatedDump:
        pass    # a run still writing: the frames written whole
    except (OSError, lammps_dump.DumpError) as err:
        raise SystemExit(f"nearbed suspension-stress: {err}")
    if not frames:
        raise SystemExit(f"nearbed suspension-stress: {dump}: no frame from t = "
                         f"{args.from_time:g} s")
    d = p["D"]
    edges = p["zfloor"] + d * np.arange(0.0, p["H"] / d + 1e-9, args.slab)
    profile = suspension_fabric.carried_stress(frames, edges, p["rho_f"] * p["nu"],
                                               p["Lx"] * p["Ly"], reach, phi_m, cap)
    print(f"nearbed suspension-stress: {args.case}: {len(frames)} frames from t = "
          f"{args.from_time:g} s (phi_m {phi_m:g}, cap {cap:g}, reach {reach:g} R_eff)")
    print(suspension_fabric.stress_report(profile, d, whole=whole))
    return 0


def cmd_channel_init(args):
    """0/U of an OpenFOAM case set to the clear-channel profile above a bed (zero in it)."""
    import re
    case = args.case
    centres = os.path.join(case, "0", "C")
    if not (os.path.isfile(centres) or os.path.isfile(centres + ".gz")):
        raise SystemExit(f"nearbed channel-init: {centres} missing: run "
                         f"'postProcess -func writeCellCentres -time 0' in {case} first")
    path = os.path.join(case, "0", "U")
    try:
        z = foam_case.read_internal_field(centres)[:, 2]
        text = foam_case.read_ascii(os.path.join(case, "constant", "transportProperties"))
        field = foam_case.read_ascii(path)      # rewritten as text: it must be ASCII
    except foam_case.FieldError as err:
        raise SystemExit(f"nearbed channel-init: {err}")
    m = re.search(r"^\s*nu\s+(?:\[[^]]*\]\s*)?([0-9.eE+-]+)\s*;", text, re.M)
    if not m:
        raise SystemExit(f"nearbed channel-init: no nu in {case}/constant/transportProperties")
    u = channel.bed_channel_profile(z, args.f, float(m.group(1)), args.zbed, args.top,
                                    lid=args.lid)
    values = "\n".join(f"({ux!r} 0 0)" for ux in u)
    new, n = re.subn(r"^internalField\s+[^;]*;",
                     lambda _: f"internalField   nonuniform List<vector>\n{len(u)}\n(\n{values}\n)\n;",
                     field, count=1, flags=re.M | re.S)
    if n != 1:
        raise SystemExit(f"nearbed channel-init: no internalField in {path}")
    with open(path, "w") as fh:
        fh.write(new)
    print(f"nearbed channel-init: {path}: clear-channel profile above z = {args.zbed} "
          f"(f = {args.f} m/s^2, top {args.top} m, {'lid' if args.lid else 'free-slip top'}), "
          f"largest {u.max():.4g} m/s")
    return 0


def cmd_profile(args):
    try:
        print(foam_case.profile_report(args.case))
    except foam_case.FieldError as err:
        raise SystemExit(f"nearbed profile: {err}")
    return 0


def cmd_env(args):
    try:
        print(environment.shell_exports(args.need))
    except ValueError as err:   # an unknown NEED
        raise SystemExit(f"nearbed env: {err}")
    return 0


# The benchmarks, the studies and the sweep: (group, name, module, help). The module's docstring is
# the command's --help; its add_arguments(parser) adds the options and the function it runs.
DOCUMENTED_COMMANDS = (
    ("bench", "accuracy", bench_accuracy,
     "run time against error of the bedload case and a fixed sphere"),
    ("bench", "liggghts", bench_liggghts,
     "cost of the drag laws and of fix nearbed/drag in a DEM bed"),
    ("bench", "foam", bench_foam,
     "cost of nearbedFoam against pimpleFoam on the open-channel case"),
    ("bench", "coupling", bench_coupling, "cost of the coupling on a repeated bed, 1 and 2 ranks"),
    ("bench", "step-cost", bench_step_cost,
     "the bedload case's coupled step at several coupling intervals, variants interleaved"),
    ("bench", "skips", bench_skips, "the bedload case with each skip switch on and off: speed-up "
                                    "and change of the transport rate"),
    ("study", "settling", study_settling, "a settling sphere over the cell size, with and without "
                                          "the self-induced velocity correction"),
    ("study", "fixed-particle", study_fixed_particle,
     "the coupled drag on a fixed sphere near the bed against the resolved reference"),
    ("study", "filter", study_filter,
     "the coupled answer over the cells with the particle filter: fixed sphere, bedload q"),
    ("study", "experiment", study_experiment,
     "a laminar experiment (Allrun -experiment) against the case, one change at a time"),
    ("study", "pressure-force", study_pressure_force,
     "the fluctuating pressure's force on the grains of a coupled bedload run"),
    (None, "couple-interval", case_settings,
     "the bedload case's coupling interval from the packed bed's relaxation-number limit"),
    (None, "sweep", sweep_bedload,
     "the Shields sweep of the coupled bedload case (data/bedload_sweep.csv)"),
    (None, "held-bed", held_bed,
     "the drag of a held bed (Allrun -hold 1) per slab of the grains, against other cases"),
    (None, "ensemble", ensemble,
     "a case run from several initial states at once: q with the error between them"),
)


def command_words(args):
    """The command and its subcommands as given ('transport', 'bench foam', 'resolved run')."""
    return " ".join(value for name, value in vars(args).items()
                    if name == "command" or name.endswith("_command"))


def main(argv):
    parser = argparse.ArgumentParser(prog="nearbed", description="Run nearbed cases and post-process them.")
    sub = parser.add_subparsers(dest="command", required=True)
    run = sub.add_parser("run", help="run a case's DEM input with the nearbed LIGGGHTS")
    run.add_argument("case", help="case folder (with DEM/in.*)")
    run.add_argument("--np", type=int, default=1, help="MPI ranks (default 1)")
    run.add_argument("--liggghts", type=absolute_path, default=None,
                     help="nearbed LIGGGHTS binary (default $NEARBED_LIGGGHTS, else the build's)")
    run.add_argument("--var", nargs=2, action="append", metavar=("NAME", "VALUE"),
                     help="set an index variable of the input script (repeatable)")
    run.set_defaults(func=cmd_run)
    tr = sub.add_parser(
        "transport", help="transport rate, its steady state, scalings and plots of a finished run",
        description="Transport rate q(t) of the mobile grains, its steady-state mean (start "
                    "detected by MSER-5, uncertainty by blocking), the Shields number, bed "
                    "surface, mobile layer and profiles, against the laminar bedload laws. A "
                    "case with a CFD/ folder is analysed as a coupled case; without one as the "
                    "DEM-only standalone case. See docs/transport.md for the input it reads.")
    tr.add_argument("case", type=absolute_path,
                    help="case folder (DEM/log.liggghts and the dump; CFD/ for a coupled case), "
                         "or the folder of nearbed ensemble: its states combined")
    tr.add_argument("--dump", default=None,
                    help="particle dump in DEM/ (default post/particles.dump for a coupled case, "
                         "dump.bedload for the standalone one)")
    tr.add_argument("--steady-from", type=float, default=None, metavar="T",
                    help="take the steady state as starting at time T [s] instead of detecting it")
    tr.add_argument("--json", type=absolute_path, default=None, metavar="FILE",
                    help="write the summary to FILE (default CASE/transport.json for a coupled "
                         "case, none for the standalone one)")
    tr.add_argument("--require-steady", action="store_true",
                    help="exit with status 1 when the record gives no steady mean with an "
                         "uncertainty (outputs are still written)")
    tr.set_defaults(func=cmd_transport)
    bd = sub.add_parser("bed", help="properties of a settled bed (LIGGGHTS data file): counts, "
                                    "surface, solid fraction, overlaps")
    bd.add_argument("data", type=absolute_path, help="LIGGGHTS data file of the bed (write_data)")
    bd.add_argument("--include", type=absolute_path, default=None,
                    help="also write the properties as LIGGGHTS variables to this file")
    bd.add_argument("--frozen-type", type=int, default=2,
                    help="atom type of the frozen bottom (default 2)")
    bd.add_argument("--suspension-fabric", action="store_true",
                    help="also the viscosity that fix nearbed/lubrication's suspension dashpots "
                         "give the bed's fabric, over eta_p, in slabs of 1 D up to 1 D below "
                         "its surface")
    bd.set_defaults(func=cmd_bed)
    ss = sub.add_parser("suspension-stress",
                        help="the shear stress the suspension dashpots (Allrun -suspension 1) "
                             "carried, slab by slab, against eta_p du_p/dz")
    ss.add_argument("case", type=absolute_path, help="a coupled bedload case run with them")
    ss.add_argument("--from", dest="from_time", type=float, default=0.0,
                    help="frames from this time [s] (default 0)")
    ss.add_argument("--every", type=int, default=1, help="every this many frames (default 1)")
    ss.add_argument("--slab", type=float, default=0.5, help="slab height in D (default 0.5)")
    ss.set_defaults(func=cmd_suspension_stress)
    ci = sub.add_parser("channel-init", help="set 0/U of an OpenFOAM case to the laminar "
                                             "clear-channel profile above a bed surface")
    ci.add_argument("case", type=absolute_path, help="OpenFOAM case directory (with 0/C)")
    ci.add_argument("--f", type=float, required=True, help="driving acceleration [m/s^2]")
    ci.add_argument("--zbed", type=float, required=True, help="bed surface elevation [m]")
    ci.add_argument("--top", type=float, required=True, help="elevation of the top [m]")
    ci.add_argument("--lid", action="store_true", help="no-slip lid (default: free-slip top)")
    ci.set_defaults(func=cmd_channel_init)
    pr = sub.add_parser("profile", help="depth profile of an open-channel OpenFOAM case's latest "
                                        "time against the analytic half-Poiseuille profile")
    pr.add_argument("case", help="OpenFOAM case directory (e.g. cases/open_channel/CFD)")
    pr.set_defaults(func=cmd_profile)
    env = sub.add_parser("env", help="print the environment of nearbed's runs as shell exports "
                                     "(eval \"$(nearbed env)\")",
                         description=environment.__doc__,
                         formatter_class=argparse.RawDescriptionHelpFormatter)
    env.add_argument("need", nargs="*", metavar="NEED",
                     help="fail with a message unless this is found: "
                          + ", ".join(environment.REQUIREMENTS))
    env.set_defaults(func=cmd_env)
    resolved_cli.add_subcommands(sub)
    validate.add_subcommands(sub)
    bench = sub.add_parser("bench", help="benchmarks (docs/benchmarks.md)")
    benches = bench.add_subparsers(dest="bench_command", required=True)
    bench_stability.add_subcommand(benches)
    study = sub.add_parser("study", help="studies of the coupling (docs/coupling.md, "
                                         "docs/validation.md, docs/transport.md)")
    studies = study.add_subparsers(dest="study_command", required=True)
    groups = {"bench": benches, "study": studies, None: sub}
    for group, name, module, text in DOCUMENTED_COMMANDS:
        module.add_arguments(groups[group].add_parser(
            name, help=text, description=module.__doc__,
            formatter_class=argparse.RawDescriptionHelpFormatter))
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except environment.NotFoundError as err:
        raise SystemExit(f"nearbed {command_words(args)}: {err}")
