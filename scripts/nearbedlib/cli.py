"""Command line of scripts/nearbed (and of the `nearbed` command of a build, <build>/bin/nearbed).

Paths given on the command line are taken from the current directory.
"""
import argparse
import glob
import json
import os
import shlex
import subprocess
import sys

import numpy as np

from . import (bed, bedload_case, bench_accuracy, bench_stability, channel, environment,
               foam_case, profiles, resolved_cli, validate)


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


def _pm(value, err, fmt):
    """'value +- err' (err None: not known)."""
    return f"{value:{fmt}} +- " + (f"{err:.1e}" if err is not None else "n/a")


def write_series(path, t, q):
    with open(path, "w") as f:
        f.write("time,q\n")
        for ti, qi in zip(t, q):
            f.write(f"{ti:.6g},{qi:.9e}\n")


def write_summary(path, summary):
    """The summary as JSON; arrays as lists, NaN (no grains in a slab) as null."""
    def plain(x):
        if isinstance(x, dict):
            return {k: plain(v) for k, v in x.items()}
        if isinstance(x, np.ndarray):
            x = x.tolist()
        if isinstance(x, (list, tuple)):
            return [plain(v) for v in x]
        if isinstance(x, (float, np.floating)):
            return float(x) if np.isfinite(x) else None
        if isinstance(x, np.integer):
            return int(x)
        return x
    with open(path, "w") as f:
        json.dump(plain(summary), f, indent=1)
        f.write("\n")


def _averaging_line(res):
    st = res.steady
    t_from = res.t[res.start]
    if st is not None:
        return (f"  transport rate   q     = {_pm(res.q_mean, st.error, '.4e')} m^2/s "
                f"(steady from t = {t_from:.3f} s, MSER-5; blocking: {st.blocks} blocks of "
                f"{st.block_size} frames)\n"
                f"  autocorrelation  tau_int = {st.tau_int:.3g} +- {st.tau_int_error:.1g} s "
                f"({st.tau_int / st.dt:.3g} frames; the blocking plateau gives "
                f"{st.tau_int_blocking:.3g} s)")
    state = ("steady from t = {:.3f} s, NO ERROR ESTIMATE" if res.start_is_steady else
             "NOT STEADY, mean from t = {:.3f} s").format(t_from)
    bound = res.summary.get("q_uncertainty_min") if res.summary else None
    if bound is not None:
        # the blocked error still grows at the largest block: the error is at least that;
        # independent records (Allrun -shift) give it
        state += f": at least +- {bound:.1e} by blocking"
    return (f"  transport rate   q     = {_pm(res.q_mean, None, '.4e')} m^2/s ({state}; "
            f"{len(res.t) - res.start} frames)")


def _report_standalone(args, res):
    from . import plots   # matplotlib only where a plot is drawn
    p, sm = res.params, res.summary
    out_png = os.path.join(args.case, "transport.png")
    z0, depth = p["zflow"], p["H"]

    def u_of_z(z):   # the input's channel flow, from its no-slip plane z0
        return channel.half_poiseuille((z - z0).clip(0, depth), p["g"] * p["S"], p["nu"], depth)

    frames = res.frames
    last = frames[-max(1, len(frames) // 10):]
    z = np.concatenate([fr["z"] for _, fr in last])
    vx = np.concatenate([fr["vx"] for _, fr in last])
    err = res.steady.error if res.steady else None
    plots.plot_bedload(out_png, res.t, res.q, res.q_mean, z, vx, z0, depth, u_of_z,
                       f"Theta = {sm['Theta']:.3f}, Ga = {sm['Ga']:.2f}: q = {res.q_mean:.3e} "
                       f"m^2/s, Phi = {sm['Phi']:.3e}", res.t[res.start], err,
                       res.steady is not None)
    print(f"nearbed transport: {len(res.t)} frames over t = {res.t[0]:.3f} .. {res.t[-1]:.3f} s")
    print(f"  Shields number   Theta = {sm['Theta']:.4f}")
    print(f"  Galileo number   Ga    = {sm['Ga']:.4f}")
    print(_averaging_line(res))
    print(f"  Einstein number  Phi   = {sm['Phi']:.4e}")
    print(f"  viscous scaling  q_nu  = {sm['q_nu']:.4e}")
    return [out_png]


def _report_coupled(args, res):
    from . import bedload_laws, plots   # matplotlib only where a plot is drawn
    p, sm = res.params, res.summary
    d = p["D"]
    st = res.steady
    err = st.error if st else None
    t_from = res.t[res.start]
    laws = {name: (law.label, law.function) for name, law in bedload_laws.LAWS.items()}
    law_values = {name: float(law.function(sm["Theta"]))
                  for name, law in bedload_laws.LAWS.items()}
    sm["laws_q_nu"] = law_values
    title = (f"Theta = {sm['Theta']:.3f} (force balance), {sm['Theta_cfd']:.3f} (CFD), "
             f"Ga = {sm['Ga']:.3g}\nq = {res.q_mean:.3e} m^2/s, Phi = {sm['Phi']:.3e}")
    files = [os.path.join(args.case, n) for n in
             ("transport.png", "transport_profiles.png", "transport_laws.png")]
    plots.plot_transport_series(files[0], res.t, res.q, t_from, res.q_mean, err,
                                res.start_is_steady, title, sm.get("q_uncertainty_min"))
    g, fl = res.grains, res.fluid
    plots.plot_profiles(files[1], g["zc"], g["phi"], g["phi_mobile"], g["u_p"], fl.centres,
                        fl.u, fl.eps, g["z_bed"], g["h_mobile"], d,
                        title + f", mean over t = {t_from:.3g} .. {res.t[-1]:.3g} s")
    phi_err = None if err is None else sm["Phi"] * err / res.q_mean if res.q_mean else None
    plots.plot_laws(files[2], laws, sm["Ga"],
                    {"this run, Theta from the force balance": (sm["Theta"], sm["Phi"], phi_err),
                     "this run, Theta from the CFD stress": (sm["Theta_cfd"], sm["Phi"], phi_err)},
                    title)
    drag = sm["drag_per_area_Pa"]
    print(f"nearbed transport: coupled case, {len(res.t)} frames over t = {res.t[0]:.3f} .. "
          f"{res.t[-1]:.3f} s")
    print(_averaging_line(res))
    print(f"  bed surface      z_b   = {sm['z_bed_m'] * 1e3:.4f} mm (solid fraction "
          f"{profiles.BED_SOLID_FRACTION}), {sm['bed_thickness_D']:.2f} D above the frozen grains")
    print(f"  mobile layer     h_m   = {sm['h_mobile_m'] * 1e3:.4f} mm = {sm['h_mobile_D']:.2f} D")
    print(f"  fluid depth      h_f   = {sm['h_fluid_m'] * 1e3:.4f} mm = "
          f"{sm['h_fluid_m'] / d:.2f} D")
    print(f"  bed shear stress tau_b = {sm['tau_b_balance_Pa']:.4e} Pa (force balance), "
          f"{sm['tau_b_cfd_Pa']:.4e} Pa (CFD fluid stress at z_b)")
    print(f"  Shields number   Theta = {sm['Theta']:.4f} (force balance), "
          f"{sm['Theta_cfd']:.4f} (CFD)")
    print(f"  Einstein number  Phi   = {sm['Phi']:.4e}")
    print(f"  viscous scaling  q_nu  = {sm['q_nu']:.4e}")
    print(f"  Galileo number   Ga    = {sm['Ga']:.4f}")
    print(f"  particle Reynolds Re_p = {sm['Re_p']:.4g} (shear rate at the bed times D^2 / nu)")
    print(f"  bulk Reynolds    Re_b  = {sm['Re_bulk']:.4g}, Froude number Fr = {sm['Fr']:.3g}")
    print(f"  drag on grains   {'n/a' if drag is None else f'{drag:.4e}'} Pa per bed area "
          f"(coupling record), {sm['drag_fluid_balance_Pa']:.4e} Pa (fluid momentum balance: "
          f"the drag and the pressure's force on the grains)")
    print("  laws at Theta:   " + ", ".join(f"{bedload_laws.LAWS[n].label} q_nu = {v:.3e}"
                                           for n, v in law_values.items()))
    return files


def cmd_transport(args):
    try:
        res = bedload_case.analyse(args.case, args.dump, args.steady_from)
    except bedload_case.CaseError as err:
        raise SystemExit(f"nearbed transport: {err}")
    for warning in res.warnings:
        print(f"nearbed transport: warning: {warning}", file=sys.stderr)
    if res.failure:
        print(f"nearbed transport: warning: {res.failure}; q is the mean from t = "
              f"{res.t[res.start]:.4g} s without an uncertainty", file=sys.stderr)
    out_csv = os.path.join(args.case, "transport.csv")
    write_series(out_csv, res.t, res.q)
    report = _report_coupled if res.kind == "coupled" else _report_standalone
    files = [out_csv] + report(args, res)
    summary = args.json or (os.path.join(args.case, "transport.json")
                            if res.kind == "coupled" else None)
    if summary:
        write_summary(summary, res.summary)
        files.append(summary)
    print(f"  wrote {', '.join(files)}")
    if args.require_steady and res.steady is None:
        print(f"nearbed transport: {res.failure} (--require-steady)", file=sys.stderr)
        return 1
    return 0


def cmd_bed(args):
    try:
        props = bed.bed_properties(bed.read_data(args.data), frozen_type=args.frozen_type)
    except bed.DataFileError as err:
        raise SystemExit(f"nearbed bed: {err}")
    print(f"nearbed bed: {args.data}")
    print(bed.report(props))
    if args.include:
        with open(args.include, "w") as f:
            f.write(bed.include_text(props, os.path.basename(args.data)))
        print(f"  wrote {args.include}")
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
                    help="case folder (DEM/log.liggghts and the dump; CFD/ for a coupled case)")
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
    bd.set_defaults(func=cmd_bed)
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
    bench_accuracy.add_subcommand(benches)
    bench_stability.add_subcommand(benches)
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except environment.NotFoundError as err:
        raise SystemExit(f"nearbed {args.command}: {err}")
