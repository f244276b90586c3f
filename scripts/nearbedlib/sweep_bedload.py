"""Shields sweep of the coupled bedload case: transport rate against the Shields number for the
drag laws, over the rough (frozen) and the smooth bottom, in the open channel and the closed duct.

Each point runs a copy of cases/bedload with its Allrun (-theta, -model, -bed, -top, -end; the
numerical settings the sweep was measured with, the case's former defaults: -mesh 8x4x17 -dt
1e-5 -couple 50, 5 for the hindered laws, bedload_runs.former_defaults) and reads the
transport analysis it writes (transport.json); the row goes to data/bedload_sweep.csv as soon
as the point is done, so an interrupted sweep resumes where it stopped (points already in the
file are not run again; the points run through ensemble.run_states, as `nearbed ensemble`'s
states, and a run left unfinished in --keep starts afresh). Columns: model, bottom,
flow, Theta (force balance), Phi, q_nu, Ga, Re_p, Re_bulk, steady_from_s, q_uncertainty,
wall_s, and Theta_target, Theta_cfd, q (m^2/s), end_s (simulated time), steady (1: the record passed the steady-state and block-averaging tests
of `nearbed transport`; 0: it did not, q is then the mean after steady_from_s without an error
bar), h_mobile_D (mobile-layer thickness in diameters), q_uncertainty_min (where the blocking
found no plateau: the largest blocked error with 8 blocks, a lower bound of the error of q),
couple (DEM steps per fluid step), shift (the initial state: Allrun -shift, the saved bed moved
by that many D along the flow; rows without it are of shift 0).

With --states N every point is run from N initial states (shifts 0, 0.5, 0.25, 0.75, ... D);
the report combines the rows of a point by inverse variance, their error scaled up where they
scatter more than their blocking errors say (timeseries.combine_estimates): between 10 s records
of one point q scatters by about +-9 %, several times one record's blocking error.

    /usr/bin/python3 scripts/nearbed sweep                  # the sweep of docs/validation.md
    /usr/bin/python3 scripts/nearbed sweep --np 1 --jobs 2  # two points at a time, one rank each
    /usr/bin/python3 scripts/nearbed sweep --models A2 --thetas 0.05 0.3 --end 3   # a part
    /usr/bin/python3 scripts/nearbed sweep --np 1 --jobs 2 --end 10 --states 4   # error bars
    /usr/bin/python3 scripts/nearbed sweep --report    # table and data/bedload_sweep.png
"""
import csv
import json
import math
import os
import tempfile

from . import bedload_runs, ensemble, environment

COLUMNS = ["model", "bottom", "flow", "Theta", "Phi", "q_nu", "Ga", "Re_p", "Re_bulk",
           "steady_from_s", "q_uncertainty", "wall_s", "Theta_target", "Theta_cfd", "q",
           "end_s", "steady", "h_mobile_D", "q_uncertainty_min", "couple", "shift"]
TEXT_COLUMNS = ("model", "bottom", "flow")
BEDS = {"rough": "bed/small", "smooth": "bed/smooth"}
FLOWS = {"open": "0", "duct": "1"}


def default_points():
    """Six Shields numbers per model over the rough bottom in the open channel (threshold about
    0.12, up to about four times it), two over the smooth bottom, one closed duct per model."""
    points = []
    for model in ("standard", "ewy", "A1", "A2"):
        for theta in (0.05, 0.1, 0.15, 0.2, 0.3, 0.5):
            points.append((model, "rough", "open", theta))
        points.append((model, "rough", "duct", 0.3))
    points += [("A2", "smooth", "open", 0.15), ("A2", "smooth", "open", 0.3)]
    return points


def done(out):
    if not os.path.isfile(out):
        return set()
    with open(out) as f:
        rows = csv.DictReader(line for line in f if not line.startswith("#"))
        return {(r["model"], r["bottom"], r["flow"], float(r["Theta_target"]),
                 float(r.get("shift") or 0.0)) for r in rows}


def add_new_columns(path):
    """Rewrite a sweep CSV written with fewer of COLUMNS (an older sweep) with all of them, the
    new ones empty (read as NaN; shift as 0), so that new rows can be appended under its header."""
    if not os.path.isfile(path):
        return
    with open(path) as f:
        lines = f.readlines()
    comments = [line for line in lines if line.startswith("#")]
    rows = list(csv.DictReader(line for line in lines if not line.startswith("#")))
    header = next((line for line in lines if not line.startswith("#")), "").strip().split(",")
    if header == COLUMNS:
        return
    unknown = [c for c in header if c not in COLUMNS]
    if unknown:
        raise SystemExit(f"{path}: columns {', '.join(unknown)} are not a sweep's ({', '.join(COLUMNS)})")
    with open(path, "w", newline="") as f:
        f.writelines(comments)
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        w.writeheader()
        for r in rows:
            w.writerow({c: r.get(c, "") for c in COLUMNS})


def point_state(root, point, end, nprocs):
    """The run of one point (model, bottom, flow, theta, shift) in root/<its name>."""
    model, bottom, flow, theta, shift = point
    name = f"{model}_{bottom}_{flow}_{theta:g}" + (f"_shift{shift:g}" if shift else "")
    args = (["-theta", repr(theta), "-model", model, "-bed", BEDS[bottom], "-top", FLOWS[flow],
             "-end", repr(end), "-np", str(nprocs)] + bedload_runs.former_defaults(model)
            + (["-shift", f"{shift:g}"] if shift else []))
    return ensemble.State(name, os.path.join(root, name), args, shift, resume=False)


def point_summary(outcome):
    """The transport summary of a point's run, or RuntimeError with the end of its log."""
    case = outcome.state.directory
    summary = os.path.join(case, "transport.json")
    if outcome.returncode != 0 or not os.path.isfile(summary):
        raise RuntimeError(f"{case}: Allrun failed ({outcome.returncode}) or wrote no "
                           f"transport.json:\n{ensemble.log_tail(outcome.log, 60)}")
    with open(summary) as f:
        return json.load(f)


def pick(summary, *names, default=math.nan):
    """A number of the transport summary under the first of names that it has."""
    for name in names:
        node = summary
        for part in name.split("."):
            if not isinstance(node, dict) or part not in node:
                node = None
                break
            node = node[part]
        if isinstance(node, (int, float)) and node is not None:
            return float(node)
    return default


def error_lower_bound(case, start):
    """Lower bound of the error of q from the case's q(t) (transport.csv) after `start` [s]:
    for summaries written before `nearbed transport` gave it (q_uncertainty_min)."""
    from . import timeseries
    path = os.path.join(case, "transport.csv")
    if not os.path.isfile(path) or math.isnan(start):
        return math.nan
    import numpy as np
    record = np.genfromtxt(path, delimiter=",", names=True)
    return timeseries.blocking_lower_bound(record["q"][record["time"] >= start - 1e-9])


def summary_row(summary, model, bottom, flow, theta, end, wall, case=None, shift=0.0):
    """The CSV row of one point from its transport summary (transport.json); the lower bound of
    the error where there is no error bar is the summary's, or from an older summary's record
    (case/transport.csv)."""
    s = summary
    start = pick(s, "steady_from", "steady_from_s")
    error = pick(s, "q_error", "q_uncertainty")
    bound = pick(s, "q_uncertainty_min") if math.isnan(error) else math.nan
    if case and math.isnan(error) and math.isnan(bound):
        bound = error_lower_bound(case, start)
    return dict(model=model, bottom=bottom, flow=flow, Theta_target=theta,
                Theta=pick(s, "Theta", "shields.force_balance"),
                Theta_cfd=pick(s, "Theta_cfd", "shields.cfd"),
                q=pick(s, "q", "transport.q"), Phi=pick(s, "Phi"), q_nu=pick(s, "q_nu"),
                Ga=pick(s, "Ga"), Re_p=pick(s, "Re_p"), Re_bulk=pick(s, "Re_bulk", "Re_b"),
                steady_from_s=start, q_uncertainty=error, wall_s=round(wall, 1),
                end_s=end, steady=int(bool(s.get("steady", False))),
                h_mobile_D=pick(s, "h_mobile_D"), q_uncertainty_min=bound,
                couple=bedload_runs.run_parameter(case, "couple"), shift=shift)


def read_rows(path):
    with open(path) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    for r in rows:
        for k in COLUMNS:
            if k not in TEXT_COLUMNS:
                v = r.get(k)
                r[k] = float(v) if v not in (None, "", "nan") else math.nan
        if math.isnan(r["shift"]):          # rows of before the column: the saved bed as it is
            r["shift"] = 0.0
    return rows


def q_error(r):
    """The error of a row's q: its blocked error, else the lower bound of it, else 5 %."""
    return next((v for v in (r["q_uncertainty"], r["q_uncertainty_min"]) if not math.isnan(v)),
                0.05 * abs(r["q"]))


def combine_states(rows):
    """One row per point (model, bottom, flow, Theta_target) in the order of first appearance:
    a point run from several initial states gets the inverse-variance mean of q (its error
    scaled up by their scatter, timeseries.combine_estimates; the errors of q_error), Phi and
    q_nu scaled with q, the plain mean of the other
    numbers; `states` counts the rows, `state_chi2` is their chi2 per degree of freedom."""
    from . import timeseries
    groups = {}
    for r in rows:
        groups.setdefault((r["model"], r["bottom"], r["flow"], r["Theta_target"]), []).append(r)
    out = []
    for rs in groups.values():
        if len(rs) == 1:
            out.append(dict(rs[0], states=1, state_chi2=math.nan))
            continue
        q, dq, chi2 = timeseries.combine_estimates([r["q"] for r in rs], [q_error(r) for r in rs])
        row = {k: (float(sum(r[k] for r in rs) / len(rs)) if k not in TEXT_COLUMNS else rs[0][k])
               for k in COLUMNS}
        scale = [r["q_nu"] / r["q"] for r in rs if r["q"]]
        row.update(q=q, q_uncertainty=dq, q_uncertainty_min=math.nan,
                   Phi=q * rs[0]["Phi"] / rs[0]["q"] if rs[0]["q"] else row["Phi"],
                   q_nu=q * (sum(scale) / len(scale)) if scale else row["q_nu"],
                   steady=min(r["steady"] for r in rs), states=len(rs), state_chi2=chi2)
        out.append(row)
    return out


def threshold_fit(theta, q_nu, sigma):
    """Least-squares fit of Ouriemi et al.'s form q_nu = a Theta (Theta^2 - Theta_c^2) to the
    moving points (errors sigma): Theta_c on a fine grid, a linear for each; the error of
    Theta_c where chi^2 rises by one (times the reduced chi^2 when that is above one).
    Returns (a, Theta_c, its error, chi^2 per degree of freedom)."""
    import numpy as np
    theta, q_nu, w = (np.asarray(v, float) for v in (theta, q_nu, 1 / np.asarray(sigma, float)))
    grid = np.linspace(0.0, 0.999 * theta.min(), 2000)
    chi2, amp = [], []
    for c in grid:
        shape = theta * (theta ** 2 - c ** 2)
        a = np.sum(w ** 2 * shape * q_nu) / np.sum(w ** 2 * shape ** 2)
        chi2.append(np.sum((w * (q_nu - a * shape)) ** 2))
        amp.append(a)
    chi2 = np.array(chi2)
    k = int(np.argmin(chi2))
    dof = max(len(theta) - 2, 1)
    scale = max(chi2[k] / dof, 1.0)
    inside = grid[chi2 <= chi2[k] + scale]
    error = 0.5 * (inside.max() - inside.min())
    return amp[k], grid[k], error, chi2[k] / dof


def report(path, plot):
    """A markdown table of the sweep (one row per point) and the plot: Phi against the
    force-balance Shields number, one series per model and bottom, the laws at the case's Ga."""
    from . import bedload_laws
    rows = combine_states(read_rows(path))
    print("| model | bottom | flow | Theta | Theta_cfd | Phi | q_nu | q_nu / cubic | "
          "q_nu / Ouriemi | mobile layer [D] | steady from [s] | end [s] | states |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        def ratio(law):
            v = float(law(r["Theta"]))
            return f"{r['q_nu'] / v:.2f}" if v > 0 else "-"
        rel = r["q_uncertainty"] / abs(r["q"]) if r["q"] else math.nan
        rel_min = r["q_uncertainty_min"] / abs(r["q"]) if r["q"] else math.nan
        if r["Phi"] < 1e-9:
            phi = f"{r['Phi']:.1e} (at rest)"
        elif math.isnan(rel) and not math.isnan(rel_min):
            phi = f"{r['Phi']:.3g} +- >= {100 * rel_min:.0f} % (no plateau)"
        elif r.get("steady") == 0 or math.isnan(rel):
            phi = f"{r['Phi']:.3g} (not steady)"
        else:
            phi = f"{r['Phi']:.3g} +- {100 * rel:.2g} %"
        steady = "-" if math.isnan(r["steady_from_s"]) else f"{r['steady_from_s']:.1f}"
        # at rest the mobile layer is that of the grains' noise, not of any transport
        mobile = ("-" if math.isnan(r["h_mobile_D"]) or r["Phi"] < 1e-9
                  else f"{r['h_mobile_D']:.2f}")
        end = "-" if math.isnan(r["end_s"]) else f"{r['end_s']:g}"
        states = (f"{r['states']} (chi2/dof {r['state_chi2']:.1f})"
                  if r["states"] > 1 and not math.isnan(r["state_chi2"]) else f"{r['states']}")
        print(f"| {r['model']} | {r['bottom']} | {r['flow']} | {r['Theta']:.3f} | "
              f"{r['Theta_cfd']:.3f} | {phi} | {r['q_nu']:.3g} | "
              f"{ratio(bedload_laws.cubic2014)} | {ratio(bedload_laws.ouriemi2009)} | {mobile} | "
              f"{steady} | {end} | {states} |")
    print("\nThreshold: Ouriemi et al.'s form q_nu = a Theta (Theta^2 - Theta_c^2) fitted to the "
          "moving points (Phi > 1e-6) of each series with three or more; error of q: its blocked "
          "error, else the lower bound, else 5 %")
    series = {}
    for r in rows:
        if r["Phi"] > 1e-6:
            series.setdefault((r["model"], r["bottom"], r["flow"]), []).append(r)
    for (model, bottom, flow), rs in sorted(series.items()):
        if len(rs) < 3:
            continue
        sigma = [q_error(r) * r["q_nu"] / r["q"] for r in rs]
        a, c, dc, chi2 = threshold_fit([r["Theta"] for r in rs], [r["q_nu"] for r in rs], sigma)
        print(f"  {model}, {bottom}, {flow}: Theta_c = {c:.3f} +- {dc:.3f}, a = {a:.2f} "
              f"(Ouriemi et al.: {1 / (6 * 0.43 ** 2 * 0.55):.2f}), chi^2/dof = {chi2:.1f}, "
              f"{len(rs)} points")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    # left: linear axes, where the threshold shows; right: log axes, the growth above it
    fig, axes = plt.subplots(1, 2, figsize=(12, 5))
    ga = rows[0]["Ga"]
    theta = np.linspace(0.04, 0.8, 400)
    floor = 1e-4                   # log panel: points below it drawn on it as open triangles
    series = {}
    for r in rows:
        series.setdefault((r["model"], r["bottom"], r["flow"]), []).append(r)
    for ax, log in zip(axes, (False, True)):
        for law, ls in zip(bedload_laws.LAWS.values(), ("--", "-.", ":")):
            phi = law.function(theta) * ga
            ok = phi > 0
            ax.plot(theta[ok], phi[ok], lw=1.2, ls=ls, color="k", label=law.label)
        for k, ((model, bottom, flow), rs) in enumerate(sorted(series.items())):
            rs.sort(key=lambda r: r["Theta"])
            th = np.array([r["Theta"] for r in rs])
            phi = np.array([r["Phi"] for r in rs])
            color = f"C{k % 10}"
            marker = "o" if flow == "open" else "s"
            ls = "-" if bottom == "rough" else ":"
            if log:
                up = phi >= floor
                ax.plot(th[up], phi[up], marker=marker, ls=ls, color=color,
                        label=f"{model}, {bottom}, {flow}")
                ax.plot(th[~up], np.full((~up).sum(), floor), marker="v", ls="none",
                        color=color, mfc="none")
            else:
                ax.plot(th, phi, marker=marker, ls=ls, color=color,
                        label=f"{model}, {bottom}, {flow}")
        ax.axvline(bedload_laws.THETA_C_FRESH, color="0.6", lw=0.8)
        ax.set_xlabel(r"Shields number $\Theta$ (force balance at the bed surface)")
    axes[0].set_xlim(0, 0.55)
    axes[0].set_ylim(-0.01, 0.45)
    axes[0].set_ylabel(r"Einstein number $\Phi = q / \sqrt{(s-1) g D^3}$")
    axes[0].legend(fontsize=7, loc="upper left")
    axes[1].set_xscale("log")
    axes[1].set_yscale("log")
    axes[1].set_ylim(0.7 * floor, None)
    axes[1].set_title(f"open triangles: Phi below {floor:g} (at rest)", fontsize=8)
    fig.suptitle(f"cases/bedload, Ga = {ga:.2f}: transport against Shields number "
                 f"(grey line: Theta_c = {bedload_laws.THETA_C_FRESH})", fontsize=9)
    fig.tight_layout()
    fig.savefig(plot, dpi=120)
    plt.close(fig)
    print(f"\nplot: {plot}")


def cmd_sweep(args):
    if args.report:
        report(args.out, args.plot)
        return 0
    points = default_points()
    if args.thetas:
        points = [(m, "rough", "open", t) for m in ("standard", "ewy", "A1", "A2")
                  for t in args.thetas]
    if args.models:
        points = [p for p in points if p[0] in args.models]
    root = args.keep or tempfile.mkdtemp(prefix="nearbed_sweep_")
    add_new_columns(args.out)
    have = done(args.out)
    new_file = not os.path.isfile(args.out)
    with open(args.out, "a", newline="") as f:
        if new_file:
            f.write("# Shields sweep of the coupled bedload case (cases/bedload): "
                    "nearbed sweep; Theta from the force balance, Theta_cfd from the "
                    "fluid stress at the bed surface; q_uncertainty empty where the record gave "
                    "no error estimate (nan)\n")
        w = csv.DictWriter(f, fieldnames=COLUMNS)
        if new_file:
            w.writeheader()
        todo = [p + (shift,) for shift in bedload_runs.STATE_SHIFTS[:args.states]
                for p in points if p + (shift,) not in have]
        runs = {}
        for p in todo:
            state = point_state(root, p, args.end, args.nprocs)
            runs[state.name] = (state, p)

        # the points are independent cases, run --jobs at a time: each row is written as soon
        # as its point is done (a run finished in --keep and not in the file is taken as it is)
        def write(outcome):
            model, bottom, flow, theta, shift = runs[outcome.state.name][1]
            wall = outcome.wall_s if outcome.ran else math.nan
            row = summary_row(point_summary(outcome), model, bottom, flow, theta, args.end,
                              wall, outcome.state.directory, shift)
            w.writerow(row)
            f.flush()
            print(f"{row['model']:8s} {row['bottom']:6s} {row['flow']:4s} Theta "
                  f"{row['Theta_target']:5g} shift {row['shift']:g}: Phi {row['Phi']:.4g}, q_nu {row['q_nu']:.4g} "
                  f"(+- {row['q_uncertainty']:.2g} m^2/s in q), Theta {row['Theta']:.3f} / "
                  f"{row['Theta_cfd']:.3f} (cfd), {row['wall_s']:.0f} s", flush=True)
        ensemble.run_states([s for s, _ in runs.values()], max(1, args.jobs), on_done=write,
                            progress=lambda line: None)
    return 0


def add_arguments(p):
    """The options of `nearbed sweep`."""
    p.add_argument("--models", nargs="+", default=None, help="only these models")
    p.add_argument("--thetas", type=float, nargs="+", default=None,
                   help="only these Shields numbers (rough bottom, open channel)")
    p.add_argument("--end", type=float, default=12.0,
                   help="simulated time per point [s] (12: the steady state starts after 2 to 4 s)")
    p.add_argument("--np", type=int, default=2, dest="nprocs", help="ranks per point (2)")
    p.add_argument("--jobs", type=int, default=1,
                   help="points run at the same time (1); --np 1 --jobs 2 uses two cores best")
    p.add_argument("--out", default=str(environment.DATA / "bedload_sweep.csv"),
                   help="the CSV (default data/bedload_sweep.csv); rows already in it are kept")
    p.add_argument("--states", type=int, default=1,
                   choices=range(1, len(bedload_runs.STATE_SHIFTS) + 1), metavar="N",
                   help="initial states per point (1): the saved bed shifted by "
                        f"{', '.join(f'{x:g}' for x in bedload_runs.STATE_SHIFTS)} D")
    p.add_argument("--keep", help="run the cases here instead of a temporary directory")
    p.add_argument("--report", action="store_true",
                   help="do not run: print the table of the CSV and write its plot")
    p.add_argument("--plot", default=str(environment.DATA / "bedload_sweep.png"),
                   help="the plot of --report (default data/bedload_sweep.png)")
    p.set_defaults(func=cmd_sweep)
