"""Run time against error (`nearbed bench accuracy`): the coupled bedload case (transport rate)
and one fixed sphere near the bed (drag force), each against a reference, over the cells, the
particle filter's width, the coupling interval, the DEM time step and the drag model.

The bedload reference is the converged answer: the filter of 2 D across the flow on cells of
1 D x 1 D x 0.125 D at a fluid step of 2e-4 s, where the transport rate stops moving with the
cells (docs/coupling.md, "Measured: the coupled answer against the cells"), not the finest
settings that happen to be affordable. A run of the same Allrun options made by `nearbed study
filter` is the same run: its folder linked into the benchmark's (`--keep`) is taken as it is.
The former study (without the filter, against the cubes of 1 D at the finest steps) is the
ledger data/bench_accuracy_former_runs.csv (`--runs ... --report`).

Bedload. Every run is the case's own `Allrun` on one rank (`-np 1`: the solver's CPU time is
then the whole cost, and no rank spins in MPI waiting for a descheduled partner on a shared
machine) in a copy of cases/bedload, from the saved bed, for `end` simulated seconds. Its
transport rate is what `nearbed transport` gives: the mean over the steady part (start by
MSER-5) with the blocking standard error (docs/transport.md). A setting may be run from
several initial states (`Allrun -shift`: the saved bed moved against the cells), whose means
are combined by inverse variance; where they scatter more than their blocking errors say (the
bed drifts slowly: about +-3 % between 10 s records at Theta 0.3), the scatter sets the error.
A setting run once has as its error the spread between states pooled over the settings run
from three or more (state_spread), where its record gives less. The error of a
setting is q / q_ref - 1 with the uncertainty of both means (independent runs); it is
"within" 5 % when |error| + 2 sigma < 5 %, "beyond" when |error| - 2 sigma > 5 %. Cost: the
solver's ExecutionTime (CPU) and ClockTime (wall) from its log over its time steps (the start-up
and the first step left out), per simulated second. The cost is set by the settings, not by the
state of the bed, so short runs (`--end 0.2`) measure it; the error needs the full length.

Fixed particle. `nearbed study fixed-particle`'s held sphere (A = F_x / (3 pi mu D u(h))) at a
few h/D at Re_p = 1, the same settings as axes; the error of a setting is the mean over the
points of |A / A_ref - 1| against the finest settings, and beside it against the resolved
reference (data/resolved_sphere.csv), the physical truth. The fluid there is steady, so the
error has no statistical part.

Every run appends a row to the ledger (data/bench_accuracy_runs.csv) as soon as it is done;
runs already in it are not run again, so an interrupted benchmark resumes. The table
(data/bench_accuracy.csv), the Pareto plot (data/bench_accuracy.png) and the printed table
are made from the ledger (`--report` makes them without running).

    nice -n 10 scripts/nearbed bench accuracy                    # everything (hours)
    scripts/nearbed bench accuracy --part fixed                  # the fixed sphere (minutes)
    scripts/nearbed bench accuracy --only default base couple100 # some settings
    scripts/nearbed bench accuracy --part bedload --end 0.2 --states 1   # bedload costs only
    scripts/nearbed bench accuracy --report                      # table and plot only
    scripts/nearbed bench accuracy --quick --out-dir /tmp/x      # smoke test (a minute)
"""
import csv
import math
import os
import re
import shutil
import sys
import threading
from dataclasses import dataclass, field

import numpy as np

from . import bedload_runs, ensemble, environment
from . import study_fixed_particle as sfp
from .timeseries import combine_estimates as combine

SHIFTS = bedload_runs.STATE_SHIFTS     # the initial states of --states N
TOLERANCE = 0.05        # the error criterion of the issue: within 5 % of the reference
COVERAGE = 2.0          # an error is resolved against TOLERANCE at this many standard errors

# Allrun's defaults on the committed bed (cases/bedload/Allrun: -mesh layers, -filter 2, the
# coupling interval chosen for A2). The cells and the filter are always passed (as `nearbed
# study filter` passes them, so that its runs are this benchmark's); the others only where a
# setting differs, so that the default setting is the case's default run
ALLRUN_DEFAULTS = {"couple": 25, "dt": 2e-5, "mesh": "8x4x68", "filter": 2.0,
                   "voidfraction": "divided", "model": "A2"}
BOX_D = (16, 8, 17)     # the case's box in grain diameters (blockMeshDict, D = 1 mm)


@dataclass
class Setting:
    """One point of the benchmark: a label, the axis it varies, and its settings."""
    label: str
    axis: str
    options: dict
    shifts: tuple = (0.0,)      # initial states (Allrun -shift, in D)

    def value(self, name):
        return self.options.get(name, ALLRUN_DEFAULTS.get(name))


STATES = (0.0, 0.5)      # the initial states of a setting unless it says otherwise


def bedload_settings():
    """The reference (the converged answer: the filter of 2 D across on cells of 1 x 1 x 0.125 D,
    10 DEM steps per fluid step: dt_f = 2e-4 s), the case's defaults (the filter on cells of
    2 x 2 x 0.25 D, 25 DEM steps of tHertz/14: dt_f = 5e-4 s), the former defaults (cubes of
    1 D without the filter), one factor at a time from the defaults: the cells, the filter's
    width, the coupling interval, the DEM step at the same fluid step, the drag law."""
    def vary(label, axis, shifts=STATES, **change):
        return Setting(label, axis, change, shifts)

    def mesh(m, shifts=STATES, **change):
        return vary(f"mesh{m}", "cells", shifts, mesh=m, **change)
    # in the order they run: the reference and the defaults, then by axis
    return [vary("reference", "reference", mesh="16x8x136", couple=10),
            vary("default", "default", (0.0, 0.5, 0.25, 0.75)),
            vary("cubes", "former default", mesh="16x8x17", filter=0.0),
            vary("unfiltered", "filter width", filter=0.0),
            vary("filter1", "filter width", filter=1.0),
            vary("filter3", "filter width", filter=3.0),
            vary("couple10", "coupling interval", couple=10),
            # its first two states differed by 12 %: two more
            vary("dt1e-05", "DEM time step", (0.0, 0.5, 0.25, 0.75), dt=1e-5, couple=50),
            vary("standard", "drag model", model="standard"),
            mesh("8x4x136", couple=10), mesh("16x8x68"),
            mesh("8x4x34", (0.0, 0.5, 0.25, 0.75)), mesh("8x4x17", (0.5, 0.0)), mesh("16x8x17")]


AXES = ("reference", "default", "former default", "base", "cells", "cells per diameter",
        "filter width", "coupling interval", "DEM time step", "void fraction", "drag model",
        "combination")


def by_axis(summaries):
    """The table's order: the bedload settings, then the fixed sphere's; each grouped by axis,
    in the order of AXES, then as they came."""
    rank = {a: k for k, a in enumerate(AXES)}
    return sorted(summaries, key=lambda s: (s.kind != "bedload", rank.get(s.axis, len(AXES))))


def quick_bedload_settings():
    """Smoke test: two settings on the default mesh, one initial state each."""
    return [Setting("reference", "reference", {"couple": 10}),
            Setting("default", "default", {})]


def allrun_arguments(setting, shift, end):
    args = ["-np", "1", "-end", f"{end:g}", "-mesh", setting.value("mesh"),
            "-filter", f"{setting.value('filter'):g}"]
    for name in ("couple", "dt", "voidfraction", "model"):
        if setting.value(name) != ALLRUN_DEFAULTS[name]:
            args += [f"-{name}", f"{setting.value(name):g}" if name == "dt" else
                     str(setting.value(name))]
    if shift:
        args += ["-shift", f"{shift:g}"]
    return args


def cells_per_diameter(mesh):
    """(horizontal, vertical) cells per grain diameter of an NXxNYxNZ mesh of the case's box;
    horizontal: the geometric mean of x and y."""
    nx, ny, nz = (int(v) for v in mesh.split("x"))
    return math.sqrt(nx / BOX_D[0] * ny / BOX_D[1]), nz / BOX_D[2]


# --------------------------------------------------------------------------- statistics

def relative_error(value, error, ref, ref_error):
    """value / ref - 1 and its standard error, the two means independent (first-order
    propagation); NaN errors propagate."""
    ratio = value / ref
    spread = math.hypot(error / value if value else math.inf, ref_error / ref)
    return ratio - 1.0, abs(ratio) * spread


def verdict(err, sigma, tolerance=TOLERANCE, k=COVERAGE):
    """'within' when |err| + k sigma < tolerance, 'beyond' when |err| - k sigma > tolerance,
    else 'unresolved' (also without an uncertainty)."""
    if not math.isfinite(sigma):
        return "unresolved"
    if abs(err) + k * sigma < tolerance:
        return "within"
    if abs(err) - k * sigma > tolerance:
        return "beyond"
    return "unresolved"


def pareto_front(costs, errors):
    """Indices of the points that no other point beats in both cost and |error| (lower or
    equal in both, lower in one), sorted by cost."""
    c = np.asarray(costs, dtype=float)
    e = np.abs(np.asarray(errors, dtype=float))
    front = []
    for i in range(len(c)):
        dominated = np.any((c <= c[i]) & (e <= e[i]) & ((c < c[i]) | (e < e[i])))
        if not dominated:
            front.append(i)
    return sorted(front, key=lambda i: (c[i], e[i]))


# --------------------------------------------------------------------------- the ledger

RUN_COLUMNS = ["kind", "label", "axis", "shift", "point", "couple", "dt", "mesh", "filter",
               "cells_h", "cells_z", "voidfraction", "model", "end_s", "value", "value_error",
               "steady_from_s", "reference_value", "cpu_s", "wall_s", "case"]


def read_ledger(path):
    if not os.path.isfile(path):
        return []
    with open(path) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    for r in rows:
        for k in ("shift", "dt", "cells_h", "cells_z", "end_s", "value", "value_error",
                  "steady_from_s", "reference_value", "cpu_s", "wall_s"):
            r[k] = float(r[k]) if r[k] not in ("", "nan", "None") else math.nan
        r["couple"] = int(r["couple"])
        # the filter's width [D]; rows of the former study (no such column) ran without it
        r["filter"] = float(r.get("filter") or 0.0)
    return rows


def run_key(row):
    end = round(row["end_s"], 9) if row["kind"] == "bedload" else None
    return (row["kind"], row["label"], row["shift"], row["point"], end)


class Ledger:
    """The per-run CSV, appended to by several worker threads."""

    def __init__(self, path):
        self.path = path
        self.lock = threading.Lock()
        if not os.path.isfile(path):
            os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
            with open(path, "w", newline="") as f:
                f.write("# runs of `nearbed bench accuracy` "
                        "(scripts/nearbedlib/bench_accuracy.py): "
                        "value is q [m^2/s] (bedload) or A (fixed particle), cpu_s and wall_s the "
                        "solver's ExecutionTime and ClockTime\n")
                csv.DictWriter(f, fieldnames=RUN_COLUMNS).writeheader()

    def keys(self):
        """What identifies a run: a bedload run's length too (runs of another --end are other
        runs; a held sphere's length follows from its cells)."""
        return {run_key(r) for r in read_ledger(self.path)}

    def add(self, row):
        with self.lock, open(self.path, "a", newline="") as f:
            csv.DictWriter(f, fieldnames=RUN_COLUMNS).writerow(row)


# --------------------------------------------------------------------------- runs

def solver_times(log):
    """The solver's ExecutionTime and ClockTime [s] over its time steps: the last step's less
    the first's (the start-up, reading the bed and building the DEM, is left out: it is not a
    cost per simulated second, and would weigh most on the cheapest settings)."""
    with open(log, errors="replace") as f:
        found = re.findall(r"^ExecutionTime = (\S+) s\s+ClockTime = (\S+) s", f.read(), re.M)
    if len(found) < 2:
        raise RuntimeError(f"{log}: fewer than two ExecutionTime lines (time steps)")
    return (float(found[-1][0]) - float(found[0][0]),
            float(found[-1][1]) - float(found[0][1]))


def finished_run(case):
    """A finished run of the bedload case: its transport summary (transport.json) and the
    solver's CPU and wall time over its time steps (solver_times)."""
    import json
    with open(os.path.join(case, "transport.json")) as f:
        summary = json.load(f)
    return (summary,) + solver_times(os.path.join(case, "CFD", "log.nearbedFoam"))


def bedload_state(root, setting, shift, end):
    """The run of a setting from one initial state in root/<label>_shift<shift>: a finished
    one with the same arguments is taken as it is, an unfinished one started afresh (the cost
    is of a whole run)."""
    name = f"{setting.label}_shift{shift:g}"
    return ensemble.State(name, os.path.join(root, name), allrun_arguments(setting, shift, end),
                          shift, resume=False)


def coupling_interval_run(case):
    """The DEM steps per fluid step a finished run of the case used (its runParameters):
    Allrun chooses them from the law where -couple is not given (38 for standard, 25 for A2)."""
    couple = bedload_runs.run_parameter(case, "couple")
    if not math.isfinite(couple):
        raise RuntimeError(f"{case}: no couple in CFD/constant/runParameters")
    return int(couple)


def bedload_row(root, setting, shift, end, case):
    """The ledger row of a finished run in case (the coupling interval the run used)."""
    s, cpu, wall = finished_run(case)
    ch, cz = cells_per_diameter(setting.value("mesh"))
    err = s.get("q_uncertainty")
    return dict(kind="bedload", label=setting.label, axis=setting.axis, shift=shift, point="",
                couple=coupling_interval_run(case), dt=setting.value("dt"),
                mesh=setting.value("mesh"), filter=setting.value("filter"), cells_h=ch,
                cells_z=cz,
                voidfraction=setting.value("voidfraction"), model=setting.value("model"),
                end_s=end, value=s["q"], value_error=math.nan if err is None else err,
                steady_from_s=s.get("steady_from_s") or math.nan, reference_value=math.nan,
                cpu_s=cpu, wall_s=wall, case=os.path.relpath(case, os.path.dirname(root)))


def fixed_settings():
    """The held sphere: reference on cells of 1 D (10 over the depth), one DEM step per fluid
    step, divided, A2; cells of 1.43, 2 and 3.33 D, 10 and 100 DEM steps per fluid step (a held
    sphere has no DEM time step of its own: dt_DEM = dt_f / N), the centre void fraction and
    the standard and ewy laws and A2 with the self-induced velocity removed (stokeslet), on
    1 D and 2 D cells. A held sphere in a steady flow tests the fluid's side only: the
    coupling interval changes nothing but the DEM steps between two identical drags."""
    ref = {"nz": 10, "couple": 1, "voidfraction": "divided", "model": "A2"}

    def s(label, axis, **kw):
        return Setting(label, axis, dict(ref, **kw))
    out = [s("reference", "reference")]
    out += [s(f"cells{nz}", "cells per diameter", nz=nz) for nz in (7, 5, 3)]
    out += [s(f"couple{n}", "coupling interval", couple=n) for n in (10, 100)]
    for nz in (10, 5):
        tag = "" if nz == 10 else f"_cells{nz}"
        out += [s(f"centre{tag}", "void fraction", nz=nz, voidfraction="centre"),
                s(f"standard{tag}", "drag model", nz=nz, model="standard"),
                s(f"ewy{tag}", "drag model", nz=nz, model="ewy"),
                s(f"stokeslet{tag}", "drag model", nz=nz, model="A2+stokeslet")]
    return out


def quick_fixed_settings():
    ref = {"nz": 4, "couple": 1, "voidfraction": "divided", "model": "A2"}
    return [Setting("reference", "reference", dict(ref)),
            Setting("cells3", "cells per diameter", dict(ref, nz=3))]


FIXED_POINTS = ((0.52, 1.0), (1.0, 1.0), (2.5, 1.0), (5.0, 1.0))


def run_fixed(root, setting, point, resolved):
    """One held-sphere run (`nearbed study fixed-particle`); the ledger row."""
    hd, re_p = point
    o = setting.options
    folder = os.path.join(root, setting.label, f"h{hd:g}_Re{re_p:g}")
    shutil.rmtree(folder, ignore_errors=True)       # a case left there would be resumed
    r = sfp.fixed_particle(folder, hd, re_p, o["nz"], o["model"], dem_steps=o["couple"],
                           void_fraction=o["voidfraction"])
    cell = 10.0 / o["nz"]
    return dict(kind="fixed", label=setting.label, axis=setting.axis, shift=0.0,
                point=f"{hd:g}:{re_p:g}", couple=o["couple"], dt=math.nan,
                mesh=f"nz{o['nz']}", filter=0.0, cells_h=1 / cell, cells_z=1 / cell,
                voidfraction=o["voidfraction"], model=o["model"], end_s=r["end_s"],
                value=r["A"], value_error=0.0, steady_from_s=math.nan,
                reference_value=resolved.get((hd, re_p), math.nan),
                # over the time steps, as for the bedload case (solver_times)
                cpu_s=r["execution_s"] - r["execution_first_s"],
                wall_s=r["clock_s"] - r["clock_first_s"],
                case=os.path.relpath(r["case"], os.path.dirname(root)))


# --------------------------------------------------------------------------- the table

@dataclass
class Summary:
    """One setting of the table."""
    kind: str
    label: str
    axis: str
    runs: list
    value: float = math.nan
    value_error: float = math.nan
    chi2: float = math.nan
    error: float = math.nan
    error_uncertainty: float = math.nan
    error_resolved: float = math.nan
    cpu_per_s: float = math.nan
    wall_per_s: float = math.nan
    speedup_cpu: float = math.nan
    speedup_wall: float = math.nan
    verdict: str = ""
    extra: dict = field(default_factory=dict)


def speedup(reference_cost, cost):
    """reference_cost / cost; NaN where a cost is not measured: the solver's ClockTime counts
    whole seconds, so a short run on an idle machine can take 0."""
    if not (cost > 0 and math.isfinite(cost) and math.isfinite(reference_cost)):
        return math.nan
    return reference_cost / cost


MIN_STATES_FOR_SPREAD = 3   # runs of a setting from which its scatter between states is taken


def state_spread(groups):
    """The relative standard deviation of q between the initial states of one setting, pooled
    over the settings run from at least MIN_STATES_FOR_SPREAD states (each weighted by its n - 1
    degrees of freedom): the error of a single run of any setting, where its record gives none
    or a smaller one (the bed drifts between states more than within a record). NaN without
    such settings."""
    num = dof = 0.0
    for values in groups:
        v = np.asarray(values, float)
        if len(v) >= MIN_STATES_FOR_SPREAD and v.mean() != 0:
            num += (len(v) - 1) * (v.std(ddof=1) / abs(v.mean())) ** 2
            dof += len(v) - 1
    return math.sqrt(num / dof) if dof else math.nan


def summarise_bedload(rows):
    """One Summary per label (in the order of first appearance), the reference first. A setting
    run once gets as its error the larger of its record's and the pooled spread between states
    (state_spread) times q; `extra["spread"]` says which."""
    labels = list(dict.fromkeys(r["label"] for r in rows))
    spread = state_spread([[r["value"] for r in rows if r["label"] == label] for label in labels])
    out = []
    for label in labels:
        rs = [r for r in rows if r["label"] == label]
        mean, err, chi2 = combine([r["value"] for r in rs], [r["value_error"] for r in rs])
        extra = {}
        if len(rs) == 1 and math.isfinite(spread) and not spread * abs(mean) <= err:
            err, extra["spread"] = spread * abs(mean), spread
        sim = sum(r["end_s"] for r in rs)
        out.append(Summary("bedload", label, rs[0]["axis"], rs, mean, err, chi2,
                           cpu_per_s=sum(r["cpu_s"] for r in rs) / sim,
                           wall_per_s=sum(r["wall_s"] for r in rs) / sim, extra=extra))
    ref = next((s for s in out if s.label == "reference"), None)
    if ref is None:
        return out
    for s in out:
        s.error, s.error_uncertainty = relative_error(s.value, s.value_error, ref.value,
                                                      ref.value_error)
        if s is ref:            # against itself: no error
            s.error, s.error_uncertainty = 0.0, 0.0
        s.verdict = "reference" if s is ref else verdict(s.error, s.error_uncertainty)
        s.speedup_cpu = speedup(ref.cpu_per_s, s.cpu_per_s)
        s.speedup_wall = speedup(ref.wall_per_s, s.wall_per_s)
    return out


def summarise_fixed(rows):
    """Per label: the mean over the points of |A / A_ref - 1| against the finest settings
    (points where both ran), its largest, and the mean |A / A_resolved - 1|; cost: the sum
    over the points per simulated second (the runs last ten viscous times of a cell, longer on
    coarser cells)."""
    labels = list(dict.fromkeys(r["label"] for r in rows))
    ref = {r["point"]: r for r in rows if r["label"] == "reference"}
    out = []
    for label in labels:
        rs = [r for r in rows if r["label"] == label]
        s = Summary("fixed", label, rs[0]["axis"], rs, value_error=0.0)
        s.value = float(np.mean([r["value"] for r in rs]))
        s.error_resolved = float(np.mean([abs(r["value"] / r["reference_value"] - 1)
                                          for r in rs]))
        s.cpu_per_s = sum(r["cpu_s"] for r in rs) / sum(r["end_s"] for r in rs)
        s.wall_per_s = sum(r["wall_s"] for r in rs) / sum(r["end_s"] for r in rs)
        both = [r for r in rs if r["point"] in ref]
        if both:
            e = [abs(r["value"] / ref[r["point"]]["value"] - 1) for r in both]
            s.error, s.error_uncertainty = float(np.mean(e)), 0.0
            s.extra["max_error"] = float(np.max(e))
            base = [ref[r["point"]] for r in both]

            def rate(runs, key):
                return sum(r[key] for r in runs) / sum(r["end_s"] for r in runs)
            s.speedup_cpu = speedup(rate(base, "cpu_s"), rate(both, "cpu_s"))
            s.speedup_wall = speedup(rate(base, "wall_s"), rate(both, "wall_s"))
            s.verdict = "reference" if label == "reference" else verdict(s.error, 0.0)
        out.append(s)
    return out


TABLE_COLUMNS = ["kind", "label", "axis", "couple", "dt", "mesh", "filter", "cells_h", "cells_z",
                 "voidfraction", "model", "runs", "simulated_s", "value", "value_error",
                 "chi2", "error", "error_uncertainty", "verdict", "error_resolved",
                 "max_error", "cpu_per_s", "wall_per_s", "speedup_cpu", "speedup_wall"]


def table_rows(summaries):
    out = []
    for s in summaries:
        r = s.runs[0]
        out.append(dict(kind=s.kind, label=s.label, axis=s.axis, couple=r["couple"], dt=r["dt"],
                        mesh=r["mesh"], filter=r["filter"], cells_h=r["cells_h"],
                        cells_z=r["cells_z"],
                        voidfraction=r["voidfraction"], model=r["model"], runs=len(s.runs),
                        simulated_s=sum(x["end_s"] for x in s.runs), value=s.value,
                        value_error=s.value_error, chi2=s.chi2, error=s.error,
                        error_uncertainty=s.error_uncertainty, verdict=s.verdict,
                        error_resolved=s.error_resolved,
                        max_error=s.extra.get("max_error", math.nan), cpu_per_s=s.cpu_per_s,
                        wall_per_s=s.wall_per_s, speedup_cpu=s.speedup_cpu,
                        speedup_wall=s.speedup_wall))
    return out


def write_table(path, rows):
    with open(path, "w", newline="") as f:
        f.write("# `nearbed bench accuracy`: per setting, bedload: q [m^2/s] (inverse-variance "
                "mean of its runs), error = q/q_ref - 1 with its standard error; cpu_per_s and "
                "wall_per_s the solver's CPU and wall time per simulated second; fixed: A "
                "(mean over the points), error = mean |A/A_ref - 1|, error_resolved = mean "
                "|A/A_resolved - 1|, cpu_per_s over all its points and their simulated time; "
                "speedup: reference cost / cost\n")
        w = csv.DictWriter(f, fieldnames=TABLE_COLUMNS)
        w.writeheader()
        w.writerows(rows)


def _pct(x, digits=1):
    return "-" if not math.isfinite(x) else f"{100 * x:+.{digits}f} %"


def markdown(summaries):
    lines = []
    bed = [s for s in summaries if s.kind == "bedload"]
    if bed:
        lines += ["| setting | axis | couple | dt [s] | mesh | filter [D] | void fraction | "
                  "model | runs | q [m^2/s] | error vs reference | verdict (5 %, 2 sigma) | "
                  "CPU s / s | wall s / s | speed-up CPU | speed-up wall |",
                  "|---|---|---:|---:|---|---:|---|---|---:|---:|---:|---|---:|---:|---:|---:|"]
        for s in bed:
            r = s.runs[0]
            q = (f"{s.value:.4e} +- {s.value_error:.1e}" if math.isfinite(s.value_error)
                 else f"{s.value:.4e} +- n/a")
            if "spread" in s.extra:
                q += " (spread of states)"
            e = (f"{_pct(s.error)} +- {100 * s.error_uncertainty:.1f} %"
                 if math.isfinite(s.error_uncertainty) else _pct(s.error))
            lines.append(f"| {s.label} | {s.axis} | {r['couple']} | {r['dt']:g} | {r['mesh']} | "
                         f"{r['filter']:g} | {r['voidfraction']} | {r['model']} | "
                         f"{len(s.runs)} | {q} | {e} | "
                         f"{s.verdict} | {s.cpu_per_s:.1f} | {s.wall_per_s:.1f} | "
                         f"{s.speedup_cpu:.2f} | {s.speedup_wall:.2f} |")
    fixed = [s for s in summaries if s.kind == "fixed"]
    if fixed:
        if lines:
            lines.append("")
        lines += ["| setting | axis | cells/D | couple | void fraction | model | points | "
                  "mean A | mean abs. error vs reference (largest) | mean abs. error vs "
                  "resolved | CPU s / s | speed-up CPU |",
                  "|---|---|---:|---:|---|---|---:|---:|---:|---:|---:|---:|"]
        for s in fixed:
            r = s.runs[0]
            e = (f"{100 * s.error:.2f} % ({100 * s.extra.get('max_error', math.nan):.2f} %)"
                 if math.isfinite(s.error) else "-")
            lines.append(f"| {s.label} | {s.axis} | {r['cells_h']:.2f} | {r['couple']} | "
                         f"{r['voidfraction']} | {r['model']} | {len(s.runs)} | {s.value:.4f} | "
                         f"{e} | {100 * s.error_resolved:.1f} % | {s.cpu_per_s:.1f} | "
                         f"{s.speedup_cpu:.2f} |")
    return "\n".join(lines)


def cost_markdown(summaries):
    """The bedload settings' cost alone (the table of short runs, whose q is not the answer)."""
    lines = ["| setting | axis | couple | DEM dt [s] | mesh | filter [D] | void fraction | model "
             "| CPU s / simulated s | speed-up over the reference (CPU) |",
             "|---|---|---:|---:|---|---:|---|---|---:|---:|"]
    for s in summaries:
        if s.kind != "bedload":
            continue
        r = s.runs[0]
        lines.append(f"| {s.label} | {s.axis} | {r['couple']} | {r['dt']:g} | {r['mesh']} | "
                     f"{r['filter']:g} | {r['voidfraction']} | {r['model']} | "
                     f"{s.cpu_per_s:.1f} | "
                     f"{s.speedup_cpu:.2f} |")
    return "\n".join(lines)


def replica_check(summaries):
    """Lines on the settings run from several initial states: their chi2 per degree of
    freedom against the blocking errors (about 1 when the errors are right)."""
    out = []
    for s in summaries:
        if s.kind == "bedload" and len(s.runs) > 1:
            qs = ", ".join(f"{r['value']:.4e} +- {r['value_error']:.1e} (shift {r['shift']:g})"
                           for r in s.runs)
            out.append(f"  {s.label}: {qs}; chi2/dof = {s.chi2:.2f}")
    return out


def fastest_within(summaries, tolerance=TOLERANCE):
    """Per kind, the cheapest setting (CPU) whose error is within the tolerance at COVERAGE
    standard errors, with its speed-up over the reference."""
    out = []
    for kind in ("bedload", "fixed"):
        ok = [s for s in summaries if s.kind == kind and s.verdict == "within"]
        if any(s.kind == kind for s in summaries) and not any(
                s.kind == kind and s.verdict == "reference" for s in summaries):
            out.append(f"{kind}: no reference run yet: no errors (run the setting 'reference')")
            continue
        if not ok:
            if any(s.kind == kind for s in summaries):
                out.append(f"{kind}: no setting is resolved within {100 * tolerance:g} % of the "
                           f"reference")
            continue
        best = min(ok, key=lambda s: s.cpu_per_s)
        ref = next((s for s in summaries if s.kind == kind and s.verdict == "reference"), None)
        if ref is not None and ref.cpu_per_s <= best.cpu_per_s:
            out.append(f"{kind}: no setting within {100 * tolerance:g} % of the reference is "
                       f"cheaper than the reference (the cheapest: {best.label}, "
                       f"{best.speedup_cpu:.2f} x its speed, CPU)")
            continue
        out.append(f"{kind}: cheapest within {100 * tolerance:g} % of the reference "
                   f"({COVERAGE:g} standard errors): {best.label}, error {_pct(best.error)} +- "
                   f"{100 * best.error_uncertainty:.1f} %, {best.speedup_cpu:.2f} x faster (CPU), "
                   f"{best.speedup_wall:.2f} x (wall)")
    # the held sphere's finest settings are not its truth (on cells of D and below it sees
    # its own disturbance): the setting nearest the resolved drag, and the Pareto front there
    fixed = [s for s in summaries if s.kind == "fixed" and math.isfinite(s.error_resolved)]
    if fixed:
        near = min(fixed, key=lambda s: s.error_resolved)
        front = pareto_front([s.cpu_per_s for s in fixed], [s.error_resolved for s in fixed])
        out.append(f"fixed: nearest the resolved drag: {near.label}, mean |A/A_resolved - 1| "
                   f"{100 * near.error_resolved:.1f} %, {near.speedup_cpu:.2f} x the reference's "
                   f"speed (CPU); Pareto front against the resolved drag: " + ", ".join(
                       f"{fixed[i].label} ({100 * fixed[i].error_resolved:.1f} %, "
                       f"{fixed[i].cpu_per_s:.1f} CPU s/s)" for i in front))
    return out


def plot(path, summaries, time_kind="cpu"):
    """Error against cost per setting, log axes, one panel per kind, the Pareto front joined."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    kinds = [k for k in ("bedload", "fixed") if any(s.kind == k for s in summaries)]
    fig, axes = plt.subplots(1, len(kinds), figsize=(6.5 * len(kinds), 5), squeeze=False)
    floor = 1e-4            # |error| shown on a log axis: the reference (0) and smaller at this
    for ax, kind in zip(axes[0], kinds):
        ss = [s for s in summaries if s.kind == kind and math.isfinite(s.error)]
        if not ss:          # no reference in the ledger yet: costs in the table only
            ax.text(0.5, 0.5, f"{kind}: no errors yet (the reference has not been run)",
                    ha="center", va="center", transform=ax.transAxes)
            ax.set_axis_off()
            continue
        cost = np.array([s.cpu_per_s if time_kind == "cpu" else s.wall_per_s for s in ss])
        err = np.array([max(abs(s.error), floor) for s in ss])
        sig = np.array([s.error_uncertainty if math.isfinite(s.error_uncertainty) else 0.0
                        for s in ss])
        axes_names = list(dict.fromkeys(s.axis for s in ss))
        colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
        for s, c, e, u in zip(ss, cost, err, sig):
            col = colours[axes_names.index(s.axis) % len(colours)]
            lo = min(u, e - floor)
            ax.errorbar([c], [e], yerr=[[lo], [u]], fmt="o", color=col, ms=5, capsize=2)
            ax.annotate(s.label, (c, e), fontsize=7, xytext=(4, 3), textcoords="offset points")
        for name in axes_names:
            ax.plot([], [], "o", color=colours[axes_names.index(name) % len(colours)],
                    label=name)
        front = pareto_front(cost, err)
        if kind == "fixed":
            # open: against the resolved drag (the truth the finest settings miss)
            res = np.array([max(s.error_resolved, floor) for s in ss])
            ax.plot(cost, res, "o", mfc="none", color="0.3", ms=6,
                    label="against the resolved drag")
            fr = pareto_front(cost, res)
            ax.plot(cost[fr], res[fr], ":", color="0.3", lw=1, label="Pareto front, resolved")
        if any(s.label == "reference" for s in ss):
            ax.text(0.99, 0.01, f"the reference (error 0) is drawn at {floor:g}",
                    transform=ax.transAxes, ha="right", va="bottom", fontsize=7)
        ax.plot(cost[front], err[front], "-", color="0.4", lw=1, label="Pareto front")
        ax.axhline(TOLERANCE, color="r", lw=0.8, ls="--", label=f"{100 * TOLERANCE:g} %")
        ax.set_xscale("log")
        ax.set_yscale("log")
        unit = "CPU" if time_kind == "cpu" else "wall"
        ax.set_xlabel(f"solver {unit} time per simulated second [s]")
        ax.set_ylabel("|q / q_ref - 1| (error bars: 1 standard error)" if kind == "bedload"
                      else "mean |A / A_ref - 1| over the points\n(filled: against the "
                           "finest settings; open: the resolved drag)")
        ax.set_title("bedload case: transport rate" if kind == "bedload"
                     else "fixed sphere near the bed: drag", fontsize=9)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


# --------------------------------------------------------------------------- command

def cmd_accuracy(args):
    quick = args.quick
    # a smoke test's rows must not join the measured ledger of data/
    tmp = os.environ.get("TMPDIR", "/tmp")
    out_dir = args.out_dir or (os.path.join(tmp, "nearbed_accuracy_quick") if quick
                               else str(environment.DATA))
    os.makedirs(out_dir, exist_ok=True)
    ledger_path = args.runs or os.path.join(out_dir, "bench_accuracy_runs.csv")
    table_path = args.out or os.path.join(out_dir, "bench_accuracy.csv")
    plot_path = args.plot or os.path.join(out_dir, "bench_accuracy.png")
    end = args.end if args.end is not None else (0.02 if quick else 10.0)
    parts = ("bedload", "fixed") if args.part == "both" else (args.part,)
    bed = quick_bedload_settings() if quick else bedload_settings()
    fixed = quick_fixed_settings() if quick else fixed_settings()
    if args.only:
        known = {s.label for s in bed + fixed}
        unknown = [x for x in args.only if x not in known]
        if unknown:
            raise SystemExit(f"nearbed bench accuracy: --only {' '.join(unknown)}: unknown; "
                             f"settings: {', '.join(sorted(known))}")
        bed = [s for s in bed if s.label in args.only]
        fixed = [s for s in fixed if s.label in args.only]
    points = (tuple(tuple(float(v) for v in p.split(":")) for p in args.points) if args.points
              else ((1.0, 1.0),) if quick else FIXED_POINTS)
    ledger = Ledger(ledger_path)

    if not args.report:
        root = args.keep or os.path.join(tmp, "nearbed_accuracy_quick/cases" if quick
                                         else "nearbed_accuracy")
        have = ledger.keys()
        failures = []
        if "fixed" in parts:
            resolved = sfp.reference()
            for s in fixed:
                for p in points:
                    if ("fixed", s.label, 0.0, f"{p[0]:g}:{p[1]:g}", None) in have:
                        continue
                    row = run_fixed(os.path.join(root, "fixed"), s, p, resolved)
                    ledger.add(row)
                    print(f"fixed {s.label:14s} h/D {p[0]:g} Re_p {p[1]:g}: A = {row['value']:.4f}"
                          f" (resolved {row['reference_value']:.4f}), CPU {row['cpu_s']:.1f} s",
                          flush=True)
        if "bedload" in parts:
            # interleaved: one initial state of every setting, then the next
            todo = [(s, sh) for s in bed for sh in (SHIFTS[:args.states] if args.states
                                                    else s.shifts)
                    if ("bedload", s.label, float(sh), "", round(end, 9)) not in have]
            bedload_root = os.path.join(root, "bedload")
            states = [bedload_state(bedload_root, s, sh, end) for s, sh in todo]
            runs = {state.name: item for state, item in zip(states, todo)}

            def work(outcome):
                s, sh = runs[outcome.state.name]
                case = outcome.state.directory
                try:
                    if outcome.returncode != 0:
                        raise RuntimeError(f"{case}: Allrun {' '.join(outcome.state.args)} "
                                           f"failed ({outcome.returncode}):\n"
                                           + ensemble.log_tail(outcome.log, 60))
                    row = bedload_row(bedload_root, s, sh, end, case)
                except Exception as err:      # the others go on; reported at the end
                    failures.append(str(err))
                    print(f"bedload {s.label} shift {sh:g}: FAILED\n{err}", file=sys.stderr,
                          flush=True)
                    return
                ledger.add(row)
                print(f"bedload {s.label:12s} shift {sh:g}: q = {row['value']:.4e} +- "
                      f"{row['value_error']:.1e} m^2/s (steady from {row['steady_from_s']:.2f} s)"
                      f", CPU {row['cpu_s']:.0f} s, wall {row['wall_s']:.0f} s "
                      f"({outcome.wall_s:.0f} s with Allrun)", flush=True)
            ensemble.run_states(states, args.jobs, on_done=work, progress=lambda line: None)
        if failures:
            print(f"nearbed bench accuracy: {len(failures)} run(s) failed (above)",
                  file=sys.stderr)

    rows = read_ledger(ledger_path)
    rows = [r for r in rows if r["kind"] in parts]
    # the bedload table is of one run length: q of a shorter run has a different spin-up share
    ends = sorted({r["end_s"] for r in rows if r["kind"] == "bedload"})
    if ends and not any(abs(e - end) < 1e-9 for e in ends):
        print(f"nearbed bench accuracy: the ledger's bedload runs are of "
              f"{', '.join(f'{e:g}' for e in ends)} s, none of --end {end:g} s", file=sys.stderr)
    rows = [r for r in rows if r["kind"] != "bedload" or abs(r["end_s"] - end) < 1e-9]
    summaries = []
    if "bedload" in parts:
        summaries += summarise_bedload([r for r in rows if r["kind"] == "bedload"])
    if "fixed" in parts:
        summaries += summarise_fixed([r for r in rows if r["kind"] == "fixed"])
    if not summaries:
        raise SystemExit(f"nearbed bench accuracy: no runs in {ledger_path}")
    summaries = by_axis(summaries)
    write_table(table_path, table_rows(summaries))
    plot(plot_path, summaries, args.time)
    print(markdown(summaries))
    if "bedload" in parts:
        print("\nthe cost alone:")
        print(cost_markdown(summaries))
    check = replica_check(summaries)
    if check:
        print("\nsettings run from several initial states (chi2/dof of their means against "
              "the blocking errors):")
        print("\n".join(check))
    for line in fastest_within(summaries):
        print(line)
    print(f"\nwrote {table_path}, {plot_path} (runs: {ledger_path})")
    return 1 if not args.report and failures else 0


def add_arguments(p):
    """The options of `nearbed bench accuracy`."""
    p.add_argument("--part", choices=("both", "bedload", "fixed"), default="both",
                   help="the bedload case, the fixed sphere or both (default)")
    p.add_argument("--only", nargs="+", metavar="LABEL",
                   help="only these settings (labels of the table; the reference is needed "
                        "for the errors)")
    p.add_argument("--end", type=float, default=None,
                   help="simulated seconds per bedload run (default 10, the records of "
                        "nearbed study filter: the steady state starts within about 2 s)")
    p.add_argument("--states", type=int, choices=range(1, len(SHIFTS) + 1), metavar="N",
                   help="initial states per bedload setting, the bed shifted by "
                        f"{', '.join(f'{x:g}' for x in SHIFTS)} D (default: each setting's, "
                        "2 to 4)")
    p.add_argument("--points", nargs="+", metavar="H:RE",
                   help="h/D:Re_p points of the fixed sphere (default 0.52:1 1:1 2.5:1 5:1)")
    p.add_argument("--jobs", type=int, default=2,
                   help="bedload runs at a time, one rank each (default 2)")
    p.add_argument("--keep", help="run the cases here (default $TMPDIR/nearbed_accuracy)")
    p.add_argument("--out-dir", help="folder of the outputs (default data/; with --quick "
                                      "$TMPDIR/nearbed_accuracy_quick)")
    p.add_argument("--runs", help="the ledger of runs (default OUT_DIR/bench_accuracy_runs.csv)")
    p.add_argument("--out", help="the table (default OUT_DIR/bench_accuracy.csv)")
    p.add_argument("--plot", help="the Pareto plot (default OUT_DIR/bench_accuracy.png)")
    p.add_argument("--time", choices=("cpu", "wall"), default="cpu",
                   help="the cost axis of the plot (default cpu: robust on a shared machine)")
    p.add_argument("--report", action="store_true",
                   help="do not run: the table and the plot of the ledger")
    p.add_argument("--quick", action="store_true",
                   help="smoke test: two bedload settings of 0.02 s, one fixed point on "
                        "coarse cells")
    p.set_defaults(func=cmd_accuracy)
