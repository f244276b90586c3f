"""The coupled answer against the fluid cells, with the particle filter (couplingProperties
filterWidth, filterHeight; docs/coupling.md, "The particle filter").

Two parts, each with a ledger of its runs (a run in it is not run again: an interrupted study
resumes; --report prints the tables from the ledger without running):

- fixed: the drag on one sphere held near the bed (`nearbed study fixed-particle`'s runs) at the
  12 points of the resolved reference, on cells of 1.43 D and 3.33 D, per filter width and law:
  A against the resolved A (data/filter_fixed_particle.csv);
- settling: one sphere settling far from walls (`nearbed study settling`'s runs) on cells of
  1.5, 3 and 5 D, at two places in its cells (box widths 30 D and 60 D), with and without the
  self-induced velocity estimated through the filter's kernel: U/U_t against the force balance
  (data/filter_settling.csv);
- bedload: the transport rate of cases/bedload (A2, Theta 0.3, 10 s, one rank) over the cells,
  at one filter, from several initial states (Allrun -shift): the mean q per mesh with the
  standard error between states, and each mesh against the cells of 1 D
  (data/filter_bedload_runs.csv).

    nice scripts/nearbed study filter --part fixed --widths 0 2 3
    nice scripts/nearbed study filter --part settling --widths 2 --height 2
    nice scripts/nearbed study filter --part bedload --width 2 --states 4
    scripts/nearbed study filter --report
    scripts/nearbed study filter --refresh     # the bedload runs on disk read again
"""
import contextlib
import csv
import json
import math
import os

import numpy as np

from . import bedload_runs
from . import coupled_case as cc
from . import ensemble, environment
from . import study_fixed_particle as fixed
from . import study_settling as settling
from .bench_accuracy import finished_run

FIXED_LEDGER = environment.DATA / "filter_fixed_particle.csv"
BEDLOAD_LEDGER = environment.DATA / "filter_bedload_runs.csv"
SETTLING_LEDGER = environment.DATA / "filter_settling.csv"
SETTLING_COLUMNS = ["width", "height", "cell_D", "box_D", "self_induced", "U_over_Ut", "min",
                    "max", "from_s", "to_s"]
# the averaging window of the settling rows from before the ledger took it
FORMER_SETTLING_WINDOW = (0.2, 0.5)
FIXED_COLUMNS = ["width", "height", "cell_D", "model", "hd", "Re_p", "A", "A_resolved", "error",
                 "cpu_s"]
BEDLOAD_COLUMNS = ["width", "height", "mesh", "shift", "end_s", "q", "q_error", "steady_from_s",
                   "cpu_s", "wall_s", "case", "origin_below_bed_D", "theta_cfd_over_theta",
                   "couple"]
# the case's box in grain diameters (cases/bedload: 16 D x 8 D x 17 D)
BOX_D = (16, 8, 17)


def read_ledger(path):
    if not os.path.isfile(path):
        return []
    with open(path) as f:
        return list(csv.DictReader(l for l in f if not l.startswith("#")))


def write_ledger(path, columns, rows, header):
    """The whole ledger: its comment line, the columns and the rows ("nan" where a row lacks
    a column)."""
    with open(path, "w", newline="") as f:
        f.write(header)
        w = csv.DictWriter(f, fieldnames=columns, restval="nan", extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)


def append_row(path, columns, row, header):
    """Adds a row.  A ledger written before columns were added at the end takes them ("nan"
    in its rows); a ledger written since, by a newer study beside a running one, takes the row
    with "nan" in the columns it does not know; any other difference of its columns is refused
    (the rows would shift)."""
    if os.path.isfile(path):
        with open(path) as f:
            names = next(csv.reader(l for l in f if not l.startswith("#")), [])
        if names != columns:
            if names == columns[:len(names)]:
                write_ledger(path, columns, read_ledger(path), header)
            elif columns == names[:len(columns)]:
                columns = names
            else:
                raise ValueError(f"{path}: its columns ({', '.join(names)}) are not these "
                                 f"({', '.join(columns)}), nor their beginning, nor begin with "
                                 f"them")
    new = not os.path.isfile(path)
    with open(path, "a", newline="") as f:
        if new:
            f.write(header)
            csv.DictWriter(f, fieldnames=columns).writeheader()
        csv.DictWriter(f, fieldnames=columns, restval="nan").writerow(row)


def outcome_results(outcome, failures):
    """A study state's (summary, CPU, wall) as the ensemble's runner ends it (finished_run), or
    None after adding its failure to failures."""
    if outcome.returncode != 0:
        failures.append(f"{outcome.state.directory}: Allrun failed ({outcome.returncode}): see "
                        f"{outcome.log}")
        return None
    return finished_run(outcome.state.directory)


@contextlib.contextmanager
def filtered_cases(width, height):
    """Within it, the studies' coupled cases (coupled_case.make_case) take the filter's
    entries."""
    make = cc.make_case

    def make_case(*args, **kwargs):
        kwargs["coupling"] = dict(kwargs.get("coupling") or {}, filterWidth=f"{width:g}",
                                  filterHeight=f"{height:g}")
        return make(*args, **kwargs)
    cc.make_case = make_case
    try:
        yield
    finally:
        cc.make_case = make


def run_fixed(args):
    ref = fixed.reference()
    done = {(float(r["width"]), float(r["height"]), r["cell_D"], r["model"], float(r["hd"]),
             float(r["Re_p"])) for r in read_ledger(args.fixed_ledger)}
    root = os.path.abspath(args.keep)
    header = ("# The drag of a sphere held near the bed with the particle filter against "
              "data/resolved_sphere.csv; A = F_x/(3 pi mu D u(h)). Regenerate: nearbed study "
              "filter --part fixed\n")
    for width in args.widths:
        with filtered_cases(width, args.height):
            for nz in args.cells:
                for model in args.models:
                    for re_p in (0.1, 1, 10):
                        for hd in (0.52, 1, 2.5, 5):
                            key = (width, args.height, f"{10 / nz:.3g}", model, hd, float(re_p))
                            if key in done:
                                continue
                            r = fixed.fixed_particle(
                                os.path.join(root, f"fixed_w{width:g}_h{args.height:g}"),
                                hd, re_p, nz, model)
                            a_ref = ref[(hd, re_p)]
                            row = dict(width=width, height=args.height, cell_D=key[2],
                                       model=model, hd=hd, Re_p=re_p, A=f"{r['A']:.6g}",
                                       A_resolved=a_ref, error=f"{r['A'] / a_ref - 1:.5f}",
                                       cpu_s=r["execution_s"])
                            append_row(args.fixed_ledger, FIXED_COLUMNS, row, header)
                            print(f"width {width:g} cells {key[2]} D {model:9s} h/D {hd:<5g} "
                                  f"Re_p {re_p:<4g} A {r['A']:.4f} resolved {a_ref:.4f} "
                                  f"{100 * (r['A'] / a_ref - 1):+.1f} %", flush=True)


def settling_window(row):
    """A settling row's averaging window [s] (the former one for rows from before the ledger
    took it)."""
    if (row.get("from_s") or "nan") == "nan":
        return FORMER_SETTLING_WINDOW
    return float(row["from_s"]), float(row["to_s"])


def run_settling(args):
    window = settling.WINDOW
    done = {(float(r["width"]), float(r["height"]), float(r["cell_D"]), float(r["box_D"]),
             r["self_induced"], settling_window(r)) for r in read_ledger(args.settling_ledger)}
    root = os.path.abspath(args.keep)
    header = ("# A sphere settling far from walls with the particle filter: U/U_t over the window "
              "from_s-to_s (0.2-0.5 s where blank) against the force balance with Cheng's drag. "
              "Regenerate: nearbed study filter --part settling\n")
    for width in args.widths:
        with filtered_cases(width, args.height):
            for cell in (1.5, 3.0, 5.0):
                for box in (30.0, 60.0):
                    if box / cell != round(box / cell):
                        continue
                    for self_induced in ("none", "stokeslet"):
                        key = (width, args.height, cell, box, self_induced, window)
                        if key in done:
                            continue
                        mean, lo, hi = settling.settle(
                            os.path.join(root, f"settling_w{width:g}_h{args.height:g}_"
                                               f"t{window[1]:g}"), cell, box, self_induced,
                            window)
                        row = dict(width=width, height=args.height, cell_D=cell, box_D=box,
                                   self_induced=self_induced, U_over_Ut=f"{mean:.5f}",
                                   min=f"{lo:.5f}", max=f"{hi:.5f}", from_s=window[0],
                                   to_s=window[1])
                        append_row(args.settling_ledger, SETTLING_COLUMNS, row, header)
                        print(f"width {width:g} x {args.height:g} cells {cell:g} D box {box:g} D "
                              f"{self_induced:9s} U/U_t {mean:.3f} ({lo:.3f}-{hi:.3f})",
                              flush=True)


def settling_table(rows):
    lines = ["| filter width x height [D] | averaged over [s] | cells [D] | box [D] | "
             "self-induced velocity | U/U_t (min-max while crossing cells) |",
             "|---|---|---:|---:|---|---|"]
    for r in sorted(rows, key=lambda r: (settling_window(r), float(r["width"]),
                                         float(r["height"]), r["self_induced"],
                                         float(r["cell_D"]), float(r["box_D"]))):
        w0, w1 = settling_window(r)
        lines.append(f"| {float(r['width']):g} x {float(r['height']):g} | {w0:g}-{w1:g} | "
                     f"{float(r['cell_D']):g} | {float(r['box_D']):g} | {r['self_induced']} | "
                     f"{float(r['U_over_Ut']):.3f} ({float(r['min']):.3f}-{float(r['max']):.3f}) |")
    return "\n".join(lines)


def bedload_arguments(width, height, mesh, shift, end, couple=None):
    args = ["-np", "1", "-end", f"{end:g}", "-mesh", mesh, "-filter", f"{width:g}"]
    if couple:
        args += ["-couple", str(couple)]
    if height:
        args += ["-filterheight", f"{height:g}"]
    if shift:
        args += ["-shift", f"{shift:g}"]
    return args


def bedload_measures(summary):
    """The ledger's measures of a finished bedload run (its transport.json): q with its record's
    error, where its steady part began, how far below the bed surface the clear flow's profile
    starts (the flow's origin, in D) and the share of the Shields number the fluid's own stress
    still carries at the bed surface."""
    def value(key):
        v = summary.get(key)
        return "nan" if v is None else v
    theta, theta_cfd = summary.get("Theta"), summary.get("Theta_cfd")
    return dict(q=summary["q"], q_error=value("q_uncertainty"),
                steady_from_s=summary.get("steady_from_s") or "nan",
                origin_below_bed_D=value("flow_origin_below_bed_D"),
                theta_cfd_over_theta="nan" if not theta or theta_cfd is None
                else theta_cfd / theta)


def couple_of(row):
    """A bedload row's coupling interval (DEM steps per fluid step), None where the case chose
    it (the rows from before the ledger took it included)."""
    v = row.get("couple") or "nan"
    return None if v == "nan" else int(float(v))


def refresh_bedload(path):
    """The bedload ledger's measures read again from each row's run where it is still on disk
    (measures added to the ledger since); the rows of runs no longer kept stay as they are.
    Returns the number of rows read again."""
    rows, again = read_ledger(path), 0
    for row in rows:
        summary = os.path.join(row.get("case") or "", "transport.json")
        if os.path.isfile(summary):
            with open(summary) as f:
                row.update(bedload_measures(json.load(f)))
            again += 1
    if rows:
        with open(path) as f:
            header = f.readline()
        write_ledger(path, BEDLOAD_COLUMNS, rows, header)
    return again


def run_bedload(args):
    """The bedload states not in the ledger, through the ensemble's runner (a finished run of
    the same options is taken as it is, an unfinished one started afresh: its cost is of a
    whole run), --jobs at once; a row of the ledger as each ends."""
    done = {(float(r["width"]), float(r["height"]), r["mesh"], float(r["shift"]),
             float(r["end_s"]), couple_of(r)) for r in read_ledger(args.bedload_ledger)}
    root = os.path.abspath(args.keep)
    header = ("# cases/bedload (A2, Theta 0.3, one rank) with the particle filter over the "
              "cells; q from nearbed transport. Regenerate: nearbed study filter --part bedload\n")
    shifts = args.shifts if args.shifts else bedload_runs.STATE_SHIFTS[:args.states]
    states, meshes = [], {}
    for shift in shifts:
        for mesh in args.meshes:
            if (args.width, args.height, mesh, shift, args.end, args.couple) in done:
                continue
            name = (f"bedload_w{args.width:g}_h{args.height:g}_{mesh}_shift{shift:g}"
                    + (f"_couple{args.couple}" if args.couple else ""))
            states.append(ensemble.State(name, os.path.join(root, name),
                                         bedload_arguments(args.width, args.height, mesh,
                                                           shift, args.end, args.couple),
                                         shift, resume=False))
            meshes[name] = mesh
    failures = []

    def write(outcome):
        results = outcome_results(outcome, failures)
        if results is None:
            return
        s, cpu, wall = results
        state, case = outcome.state, outcome.state.directory
        row = dict(width=args.width, height=args.height, mesh=meshes[state.name],
                   shift=state.shift, end_s=args.end, cpu_s=f"{cpu:.1f}", wall_s=f"{wall:.1f}",
                   case=case, couple=args.couple or "nan", **bedload_measures(s))
        append_row(args.bedload_ledger, BEDLOAD_COLUMNS, row, header)
        print(f"width {args.width:g} mesh {meshes[state.name]} shift {state.shift:g}: q = "
              f"{s['q']:.4e} m^2/s (CPU {cpu / args.end:.1f} s per simulated s)", flush=True)
    ensemble.run_states(states, args.jobs, on_done=write)
    if failures:
        raise SystemExit("nearbed study filter: " + "; ".join(failures))


def fixed_table(rows):
    """Per (width, height, cells, model): the mean, mean absolute and largest absolute error of
    A against the resolved drag over the points run."""
    groups = {}
    for r in rows:
        groups.setdefault((float(r["width"]), float(r["height"]), r["cell_D"], r["model"]),
                          []).append(float(r["error"]))
    lines = ["| filter width [D] | filter height [D] | cells [D] | model | points | mean error "
             "| mean abs. error | largest abs. error |", "|---:|---:|---:|---|---:|---:|---:|---:|"]
    for (w, h, cell, model), e in sorted(groups.items(), key=lambda kv: (kv[0][3], kv[0][2],
                                                                          kv[0][0], kv[0][1])):
        e = np.array(e)
        lines.append(f"| {w:g} | {h:g} | {cell} | {model} | {len(e)} | {100 * e.mean():+.1f} % "
                     f"| {100 * np.abs(e).mean():.1f} % | {100 * np.abs(e).max():.1f} % |")
    return "\n".join(lines)


def free_space_share(width, cell_d, a_resolved, d=1.0, height=0.0):
    """The free-space Stokes estimate of the share a of its relative velocity that a held
    sphere's own disturbance takes through the kernel (fluidVelocity.H: the Gaussian of
    variances 2 sigma^2 + h^2/4 + R^2/5 along x and y, 2 sigma_z^2 + h^2/4 + R^2/5 along z, in
    D), at the resolved drag coefficient A: a = 3 pi mu D A c_h, no wall image, Re -> 0."""
    own = cell_d ** 2 / 4 + (d / 2) ** 2 / 5
    sh, sz = math.sqrt(own + 2 * width ** 2), math.sqrt(own + 2 * height ** 2)
    big, diff = sh * sh, sh * sh - sz * sz
    r = diff / big
    if abs(r) < 1e-3:
        i0, i2 = (1 + r / 6) / sh, (1 / 3 + r / 10) / sh
    else:
        i0 = (math.asin(math.sqrt(r)) / math.sqrt(diff) if diff > 0
              else math.asinh(math.sqrt(-r)) / math.sqrt(-diff))
        i2 = (big * i0 - sz) / (2 * diff)
    c_h = math.sqrt(math.pi / 2) * (i0 + i2) / (4 * math.pi ** 2)     # per unit viscosity
    return 3 * math.pi * d * a_resolved * c_h


def fixed_points_table(rows, model="A2"):
    """Per point: A against the resolved drag, the free-space estimate of the disturbance's
    share a and the share measured (1 - A/A_resolved) over it: what a wall image and the
    finite-Re reduction would have to give."""
    lines = ["| filter width [D] | filter height [D] | cells [D] | h/D | Re_p | A coupled | "
             "A resolved | error | free-space a | measured a / free-space a |",
             "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        if r["model"] != model or float(r["width"]) == 0:
            continue
        w, cell, a_res = float(r["width"]), float(r["cell_D"]), float(r["A_resolved"])
        a_free = free_space_share(w, cell, a_res, height=float(r["height"]))
        measured = 1 - float(r["A"]) / a_res
        lines.append(f"| {w:g} | {float(r['height']):g} | {r['cell_D']} | {float(r['hd']):g} | "
                     f"{float(r['Re_p']):g} | "
                     f"{float(r['A']):.4f} | {a_res:.4f} | {100 * float(r['error']):+.1f} % | "
                     f"{a_free:.3f} | {measured / a_free:.2f} |")
    return "\n".join(lines)


def bedload_table(rows, end):
    """Per (width, height, mesh, coupling interval): q from the states run, against the mesh of
    1 D (16x8x17) at the same filter and the case's own interval, and the states' mean of the
    flow's origin below the bed surface (blank where no state of the group has it: rows from
    before the ledger took it)."""
    groups = {}
    for r in rows:
        if float(r["end_s"]) != end:
            continue
        groups.setdefault((float(r["width"]), float(r["height"]), r["mesh"],
                           couple_of(r) or 0), []).append(
            (float(r["q"]), float(r["cpu_s"]), float(r.get("origin_below_bed_D") or "nan")))
    lines = ["| filter width [D] | filter height [D] | mesh | cells [D] (x, y, z) | DEM steps "
             "per fluid step | states | q [m^2/s] | against 16x8x17 | flow's origin below the "
             "bed [D] | CPU s per s |",
             "|---:|---:|---|---|---:|---:|---:|---:|---:|---:|"]
    for (w, h, mesh, couple), runs in sorted(groups.items()):
        q, q_err = ensemble.mean_and_error([x[0] for x in runs])
        base = groups.get((w, h, "16x8x17", 0))
        against = ""
        if base and (mesh, couple) != ("16x8x17", 0):
            qb, qb_err = ensemble.mean_and_error([x[0] for x in base])
            rel = q / qb - 1
            rel_err = (q / qb) * math.sqrt((q_err / q) ** 2 + (qb_err / qb) ** 2)
            against = f"{100 * rel:+.1f} +- {100 * rel_err:.1f} %"
        n = [int(v) for v in mesh.split("x")]
        cells = ", ".join(f"{b / k:.2g}" for b, k in zip(BOX_D, n))
        cpu = np.mean([x[1] for x in runs]) / end
        origins = [x[2] for x in runs if math.isfinite(x[2])]
        origin = f"{np.mean(origins):.2f}" if origins else ""
        interval = couple or "the case's"
        lines.append(f"| {w:g} | {h:g} | {mesh} | {cells} | {interval} | "
                     f"{len(runs)} | {q:.4e} +- "
                     f"{q_err:.1e} | {against} | {origin} | {cpu:.1f} |")
    return "\n".join(lines)


def halving_limit(q, q_err, samples=20000, seed=1):
    """Richardson's extrapolation of a series of q on cells halved each time (the last three
    of q): the steps d1 = q2 - q1 and d2 = q3 - q2 shrink by r = d2/d1, the observed order is
    log2(1/r), and where 0 < r < 1 the limit is q3 + d2 r/(1 - r). Its error is sampled from
    the states' standard errors (normal, independent): returns r, the order and the limit at
    the means (None where the steps do not shrink), the share of the samples whose steps
    shrink, and the 16th, 50th and 84th percentiles of the limit over those."""
    q = np.asarray(q[-3:], dtype=float)
    e = np.nan_to_num(np.asarray(q_err[-3:], dtype=float))
    if len(q) < 3:
        raise ValueError("three values of the series are needed")

    def limit(a, b, c):
        d1, d2 = b - a, c - b
        with np.errstate(divide="ignore", invalid="ignore"):
            r = d2 / d1
            lim = c + d2 * r / (1 - r)
        return r, np.where((r > 0) & (r < 1), lim, np.nan)

    r, lim = limit(*q)
    r, lim = float(r), float(lim)
    converging = 0 < r < 1
    rng = np.random.default_rng(seed)
    draws = q[:, None] + e[:, None] * rng.standard_normal((3, samples))
    _, sampled = limit(*draws)
    ok = np.isfinite(sampled)
    share = float(ok.mean())
    percentiles = tuple(float(x) for x in np.percentile(sampled[ok], [16, 50, 84])) \
        if ok.any() else (math.nan,) * 3
    return dict(ratio=r, order=math.log2(1 / r) if converging else None,
                limit=lim if converging else None, converging_share=share,
                percentiles=percentiles)


def halving_series(rows, end):
    """Per (width, height, cells across the flow): the states' mean q and error on the cells
    of 1 D along z and those halved along z (nx x ny x 17, 34, 68, 136), whatever their
    coupling interval (the fluid step moves q within the states' scatter: bench_accuracy.md),
    where each has two states or more; the meshes in order."""
    heights = [17, 34, 68, 136]
    groups = {}
    for r in rows:
        nx, ny, nz = (int(v) for v in r["mesh"].split("x"))
        if float(r["end_s"]) == end and nz in heights:
            groups.setdefault((float(r["width"]), float(r["height"]), f"{nx}x{ny}"), {}
                              ).setdefault(nz, []).append(float(r["q"]))
    series = {}
    for key, by_height in sorted(groups.items()):
        run = []
        for nz in heights:
            if len(by_height.get(nz, [])) < 2:
                break
            run.append((f"{key[2]}x{nz}", *ensemble.mean_and_error(by_height[nz])))
        if len(run) >= 3:
            series[key] = run
    return series


def halving_report(rows, end):
    lines = []
    for (w, h, _), run in halving_series(rows, end).items():
        meshes = [m for m, _, _ in run]
        x = halving_limit([v for _, v, _ in run], [e for _, _, e in run])
        lo, mid, hi = x["percentiles"]
        if x["limit"] is not None:
            at = (f"limit {x['limit']:.4e} m^2/s (order {x['order']:.2f}, steps shrinking by "
                  f"{x['ratio']:.2f})")
        elif x["ratio"] < 0:
            at = f"steps of opposite signs (ratio {x['ratio']:.2f}): no order to extrapolate by"
        else:
            at = f"steps not shrinking (ratio {x['ratio']:.2f}): no limit"
        lines.append(f"filter {w:g} x {h:g} D, {' '.join(meshes[-3:])}: {at}; over the states' "
                     f"errors the steps shrink in {100 * x['converging_share']:.0f} % of samples,"
                     f" limit {mid:.3e} (16-84 %: {lo:.3e} .. {hi:.3e})")
    return "\n".join(lines)


def cmd_filter(args):
    if args.couple is not None and args.couple < 1:
        raise SystemExit(f"nearbed study filter: --couple {args.couple}: expected a whole "
                         "number of DEM steps per fluid step, 1 or more")
    if args.refresh:
        print(f"{args.bedload_ledger}: {refresh_bedload(args.bedload_ledger)} rows read again "
              "from their runs")
    elif not args.report:
        os.makedirs(args.keep, exist_ok=True)
        if args.part in ("fixed", "all"):
            run_fixed(args)
        if args.part in ("settling", "all"):
            run_settling(args)
        if args.part in ("bedload", "all"):
            run_bedload(args)
    print("The fixed sphere near the bed against the resolved drag:")
    print(fixed_table(read_ledger(args.fixed_ledger)))
    print("\nPer point (A2), with the free-space estimate of the disturbance's share:")
    print(fixed_points_table(read_ledger(args.fixed_ledger)))
    print("\nThe settling sphere against the force balance:")
    print(settling_table(read_ledger(args.settling_ledger)))
    print(f"\nThe bedload case's q over the cells ({args.end:g} s records, one rank):")
    print(bedload_table(read_ledger(args.bedload_ledger), args.end))
    report = halving_report(read_ledger(args.bedload_ledger), args.end)
    if report:
        print("\nRichardson's limit of q over the cells halved along z (the last three):")
        print(report)
    return 0


def add_arguments(p):
    """The options of `nearbed study filter`."""
    p.add_argument("--part", choices=["fixed", "settling", "bedload", "all"], default="all")
    p.add_argument("--widths", type=float, nargs="+", default=[0, 2, 3],
                   help="fixed, settling: filter widths [D] (default 0 2 3)")
    p.add_argument("--width", type=float, default=2.0, help="bedload: the filter width [D] "
                                                            "(default 2)")
    p.add_argument("--height", type=float, default=0.0, help="the filter height [D] (default 0)")
    p.add_argument("--cells", type=int, nargs="+", default=[7, 3],
                   help="fixed: cells over the depth of 10 D (default 7 3: 1.43 D and 3.33 D)")
    p.add_argument("--models", nargs="+", default=["A2"], choices=list(fixed.VARIANTS),
                   help="fixed: the laws (default A2)")
    p.add_argument("--meshes", nargs="+", default=["16x8x17", "16x8x34", "8x4x17", "5x3x6"],
                   help="bedload: the cells (default 16x8x17 16x8x34 8x4x17 5x3x6)")
    p.add_argument("--states", type=int, default=4,
                   help="bedload: initial states per mesh (default 4)")
    p.add_argument("--shifts", type=float, nargs="+",
                   help="bedload: these initial states (Allrun -shift, in this order) instead of "
                        "the first --states of the sweep's")
    p.add_argument("--end", type=float, default=10.0, help="bedload: record length [s]")
    p.add_argument("--couple", type=int, default=None,
                   help="bedload: DEM steps per fluid step (Allrun -couple; default: the case's "
                        "choice from the relaxation number)")
    p.add_argument("--jobs", type=int, default=1,
                   help="bedload: states run at once, one rank each (default 1)")
    p.add_argument("--report", action="store_true", help="the tables of the ledgers, no runs")
    p.add_argument("--refresh", action="store_true",
                   help="bedload: the ledger's measures read again from the runs still on disk "
                        "(then the tables, no runs)")
    p.add_argument("--keep", default=os.path.join(os.getcwd(), "study_filter"),
                   help="the runs' folder (default ./study_filter)")
    p.add_argument("--fixed-ledger", default=str(FIXED_LEDGER))
    p.add_argument("--bedload-ledger", default=str(BEDLOAD_LEDGER))
    p.add_argument("--settling-ledger", default=str(SETTLING_LEDGER))
    p.set_defaults(func=cmd_filter)
