"""A laminar experiment against the case, one change at a time: the velocity flux q_v/q_f and
the Shields number Sh in the experiment's own definitions (experiment_measures; Biegert,
Vowinckel & Meiburg 2017, sec. 6) for the preset (`Allrun -experiment NAME`) and for each
variant of it, from several initial states (Allrun -shift), against the measured band
(Table 5: mean +- the standard deviation over the averaging time).

The bed of the experiment is made once (`Allrun -only bed`, in KEEP/source) and every state is
a copy of that case, so that all variants start from the same saved bed. A ledger row per
finished state (data/experiment_runs.csv): a state in it is not run again, an interrupted
study resumes its unfinished states through Allrun's own resume. --report prints the table
from the ledger without running.

    nice scripts/nearbed study experiment --variants A2 standard lubrication --states 2 --jobs 2
    scripts/nearbed study experiment --report
    scripts/nearbed study experiment --report --compare A2 np2-loose --compare converged converged-np2

Variants (VARIANTS): the preset's law A2 as it is, and one change each.
"""
import json
import math
import os
import signal
import subprocess
import sys

from . import bedload_runs, ensemble, environment, experiment_measures
from .study_filter import append_row, outcome_results, read_ledger, write_ledger

LEDGER = environment.DATA / "experiment_runs.csv"
COLUMNS = ["experiment", "variant", "shift", "end_s", "Sh", "Sh_error", "h_f_D", "Re_b", "q_f",
           "q_v", "q_v_over_q_f", "q_v_over_q_f_error", "q_over_q_f", "q", "cpu_s", "wall_s",
           "case", "mu_over_boyer", "phi_over_boyer", "mu_over_boyer_contacts"]
HEADER = ("# Laminar experiments against cases/bedload (Allrun -experiment, one rank unless the "
          "variant says otherwise; the rows before the variant converged with the final pressure "
          "corrector at relTol 0.01), one change "
          "at a time; the experiments' quantities from nearbed transport. Regenerate: nearbed "
          "study experiment\n")
# name: (Allrun options beside the preset's and bedload_runs.FORMER_CELLS, the cells the
# variants were measured on, which a variant's own -mesh or -filter replaces; what the change is)
# the case's defaults since (the filter on the layers, the converged corrector), beside the
# former cubes: what the layers' variants start from
LAYERS = ["-prel", "0", "-mesh", "layers", "-filter", "2"]
VARIANTS = {
    "A2": ([], "the preset: law A2, wet restitution 0.1, friction 0.4, cells of 1 D, no filter"),
    "standard": (["-model", "standard"], "the free sphere's drag (no wall correction)"),
    "ewy": (["-model", "ewy"], "the hindered drag of Ergun and Wen & Yu (the bed's solid "
                               "fraction, no wall correction)"),
    "lubrication": (["-lubrication", "1"], "the squeeze film (fix nearbed/lubrication, the "
                                           "implicit step at the roughness 1e-3 R_eff) with "
                                           "the dry restitution 0.97"),
    "filter": (["-filter", "2"], "the particle filter, 2 D along x and y"),
    "filter-stokeslet": (["-filter", "2", "-selfinduced", "stokeslet"],
                         "the filter and the grains' own disturbance taken out"),
    "cells-z2": (["-mesh", "16x8x45"], "cells of half the height (1 D x 1 D x 0.5 D)"),
    "lubrication-standard": (["-lubrication", "1", "-model", "standard"],
                             "the squeeze film and the free sphere's drag"),
    "lubrication-origin": (["-lubrication", "1", "-bedlevel", "0.5"],
                           "the squeeze film, and the law's bed surface at the solid fraction "
                           "0.5, about the level where the fluid's velocity over the bed "
                           "extrapolates to zero (0.6 D below the 0.3 level)"),
    "lubrication-dt": (["-lubrication", "1", "-dt", "1e-5"],
                       "the squeeze film at half the DEM step (1e-5 s): the step's convergence"),
    "lubrication-exponential": (["-lubrication", "1", "-lubstep", "exponential"],
                                "the squeeze film through the exponential step (the exact step "
                                "of a lone film) at the roughness 1e-3 R_eff"),
    "lubrication-rough": (["-lubrication", "1", "-roughness", "0.0322"],
                          "the squeeze film (implicit step) at the roughness the explicit step "
                          "needs at 2e-5 s, 0.0322 R_eff"),
    "lubrication-cutoff": (["-lubrication", "1", "-lubcutoff", "1"],
                           "the squeeze film out to gaps of R_eff (cut-off 1 R_eff against "
                           "0.1): the cells of 1 D resolve none of the gaps that the "
                           "grain-resolved references' mesh does beyond their cut-off"),
    "lubrication-friction": (["-lubrication", "1", "-friction", "0.15"],
                             "the squeeze film with the contact friction 0.15, the kinetic "
                             "coefficient of glass in a liquid that Biegert et al. (2017, sec. "
                             "5.3, after Joseph & Hunt 2004) take (one Coulomb coefficient "
                             "here; their static one, 0.8, is not modelled)"),
    "lubrication-friction-static": (["-lubrication", "1", "-friction", "0.8"],
                                    "the squeeze film with the contact friction 0.8, the static "
                                    "coefficient Biegert et al. (2017, sec. 5.3, after "
                                    "Dieterich 1972) take while a contact sticks: with 0.15 the "
                                    "bracket of their stick-slip friction"),
    "lubrication-shear": (["-lubrication", "1", "-lubshear", "1"],
                          "the squeeze film and the shear film beside it (the tangential "
                          "resistance on the grains' relative surface velocity, Jeffrey & "
                          "Onishi 1984, with its torques), implicit step"),
    "lubrication-shear-standard": (["-lubrication", "1", "-lubshear", "1", "-model", "standard"],
                                   "the squeeze and shear films and the free sphere's drag"),
    "lubrication-shear-friction-static": (["-lubrication", "1", "-lubshear", "1", "-friction",
                                           "0.8"],
                                          "the squeeze and shear films with the contact "
                                          "friction 0.8 (the references' static coefficient)"),
    "lubrication-shear-cutoff": (["-lubrication", "1", "-lubshear", "1", "-lubcutoff", "1"],
                                 "the squeeze and shear films out to gaps of R_eff (cut-off 1 "
                                 "R_eff against 0.1: the shear film's logarithm ln(h_cut/h) "
                                 "grows by ln 10)"),
    "np2-loose": (["-np", "2", "-prel", "0.01"],
                  "the preset on 2 ranks (the fluid and the grains split along the flow) with the "
                  "final pressure corrector at relTol 0.01 (the case's former default)"),
    "lubrication-shear-np2-loose": (["-lubrication", "1", "-lubshear", "1", "-np", "2", "-prel",
                                     "0.01"],
                                    "the squeeze and shear films on 2 ranks, the final "
                                    "corrector at relTol 0.01"),
    "converged": (["-prel", "0"], "the preset with the final pressure corrector to the "
                                  "absolute 1e-9 (relTol 0, the case's default since; the "
                                  "ledger's other rows ran at relTol 0.01)"),
    "converged-np2": (["-prel", "0", "-np", "2"], "the converged corrector on 2 ranks: the "
                                                  "check of the answer against the ranks"),
    "shares": (["-prel", "0", "-interp", "shares"],
               "the grains read the fluid through their volume's shares, each share's drag "
               "given at its own cell's velocity (what a grain reads is what it gives; the "
               "converged corrector)"),
    "shares-cells-z2": (["-prel", "0", "-interp", "shares", "-mesh", "16x8x45"],
                        "the shares on cells of half the height (1 D x 1 D x 0.5 D)"),
    "filter-z": (["-prel", "0", "-filter", "2", "-filterheight", "1"],
                 "the particle filter, 2 D along x and y and 1 D along z: the open channel's q "
                 "within 3 % from the cubes to cells of 0.25 D (docs/coupling.md; the "
                 "converged corrector)"),
    "layers": (LAYERS,
               "the case's defaults since: the particle filter of 2 D across the flow on cells "
               "of about 2 D x 2 D x 0.25 D (the open channel's q within 4 % of its value on "
               "cells of 0.125 D, where it converges: docs/coupling.md; the converged corrector)"),
    "layers-lubrication-shear": (LAYERS + ["-lubrication", "1", "-lubshear", "1"],
                                 "the case's defaults (the filter on layers) with the squeeze and "
                                 "shear films"),
    "layers-lubrication-shear-cutoff": (LAYERS + ["-lubrication", "1", "-lubshear", "1",
                                                  "-lubcutoff", "1"],
                                        "the case's defaults with both films out to gaps of "
                                        "R_eff (the shear film's logarithm grows by ln 10: the "
                                        "films' reach into the suspension's stress)"),
    "layers-poly": (LAYERS + ["-poly", "0.1"],
                    "the case's defaults on a bed of diameters D (1 +- 0.1), five sizes (the "
                    "monodisperse bed layers under the flow)"),
    "layers-suspension": (LAYERS + ["-suspension", "1"],
                          "the case's defaults with the suspension's stress between neighbours "
                          "(Boyer et al. less Einstein's term, fix nearbed/lubrication "
                          "suspension), no films"),
    "layers-suspension-whole": (LAYERS + ["-suspension", "whole"],
                                "the case's defaults with the suspension's dashpots on the "
                                "whole relative velocity of the neighbours (dashpots whole), "
                                "no films"),
    "layers-lubrication-shear-suspension": (LAYERS + ["-lubrication", "1", "-lubshear", "1",
                                                      "-suspension", "1"],
                                            "the case's defaults with both films and the "
                                            "suspension's stress"),
    "layers-lubrication-shear-standard": (LAYERS + ["-lubrication", "1", "-lubshear", "1",
                                                    "-model", "standard"],
                                          "the same with the free sphere's drag"),
    "lubrication-explicit": (["-lubrication", "1", "-lubstep", "explicit"],
                             "the squeeze film through the explicit step, whose stable roughness "
                             "at 2e-5 s is 0.0322 R_eff"),
    "lubrication-explicit-standard": (["-lubrication", "1", "-lubstep", "explicit", "-model",
                                       "standard"],
                                      "the explicit film (roughness 0.0322 R_eff) and the free "
                                      "sphere's drag"),
    "lubrication-explicit-fine": (["-lubrication", "1", "-lubstep", "explicit", "-dt", "6e-6"],
                                  "the explicit film at a DEM step of 6e-6 s, whose stable "
                                  "roughness is 0.0125 R_eff"),
}


# q_v/q_f of a run taken to the experiment's Sh as the flux grows, the third power of the
# Shields number above the threshold (Kidanemariam & Uhlmann 2014, abstract: bedload_laws.
# cubic2014): a reading aid where the run's Sh is not the experiment's, not a measurement
SHIELDS_POWER = 3.0


class StudyError(Exception):
    """What the study cannot do, said to the user."""


def variant_options(name):
    if name not in VARIANTS:
        raise StudyError(f"variant {name}: expected one of {', '.join(VARIANTS)}")
    return VARIANTS[name][0]


def state_arguments(experiment, variant, shift, end):
    """Allrun's options of a state: one rank unless the variant says otherwise, on the cells
    and filter the study was measured on (bedload_runs.FORMER_CELLS) unless the variant says
    otherwise."""
    options = variant_options(variant)
    ranks = [] if "-np" in options else ["-np", "1"]
    args = ["-experiment", experiment] + ranks + ["-end", f"{end:g}"] + bedload_runs.FORMER_CELLS + options
    if shift:
        args += ["-shift", f"{shift:g}"]
    return args


def state_ranks(args):
    return int(args[args.index("-np") + 1])


def ledger_row(experiment, variant, shift, end, summary, cpu, wall, case):
    """The ledger's row of a finished state from its transport summary (transport.json)."""
    e = lambda key: summary.get(experiment_measures.PREFIX + key)     # noqa: E731
    def text(x):
        return "nan" if x is None else f"{x:.6g}"
    return dict(experiment=experiment, variant=variant, shift=f"{shift:g}", end_s=f"{end:g}",
                Sh=text(e("Sh")), Sh_error=text(e("Sh_uncertainty")), h_f_D=text(e("h_f_D")),
                Re_b=text(e("Re_b")), q_f=text(e("q_f")), q_v=text(e("q_v")),
                q_v_over_q_f=text(e("q_v_over_q_f")),
                q_v_over_q_f_error=text(e("q_v_over_q_f_uncertainty")),
                q_over_q_f=text(e("q_over_q_f")), q=text(summary.get("q")),
                cpu_s=f"{cpu:.1f}", wall_s=f"{wall:.1f}", case=case,
                mu_over_boyer=text(summary.get("rheology_mu_over_boyer")),
                phi_over_boyer=text(summary.get("rheology_phi_over_boyer")),
                mu_over_boyer_contacts=text(summary.get("rheology_mu_over_boyer_contacts")))


def prepare_source(root, experiment, case=bedload_runs.CASE):
    """KEEP/source_<experiment>: a copy of the case whose bed of the experiment is made (the
    states are copies of it). A source made before takes the case's files again (its scripts
    and dictionaries may have changed since; the beds it made stay). Returns its folder."""
    source = os.path.join(root, f"source_{experiment}")
    bed_made = os.path.join(source, "bed_made")
    if os.path.isfile(bed_made):
        bedload_runs.copy_case_files(source, source=case)
    else:
        bedload_runs.fresh_copy(source, source=case)
        log = os.path.join(source, "Allrun.log")
        print(f"study experiment: making the bed of {experiment} in {source} (log: {log})",
              flush=True)
        out = bedload_runs.run_allrun(source, ["-experiment", experiment, "-np", "1", "-only",
                                               "bed"], log=log)
        if out.returncode != 0:
            raise StudyError(f"{source}: Allrun -only bed failed ({out.returncode}): see {log}")
        open(bed_made, "w").close()
    return source


def run(args):
    done = {(r["experiment"], r["variant"], float(r["shift"]), float(r["end_s"]))
            for r in read_ledger(args.ledger)}
    root = os.path.abspath(args.keep)
    shifts = args.shifts if args.shifts else bedload_runs.STATE_SHIFTS[:args.states]
    todo = [(v, s) for s in shifts for v in args.variants
            if (args.experiment, v, float(s), args.end) not in done]
    if not todo:
        return
    source = prepare_source(root, args.experiment, args.case)
    states, which = [], {}
    for variant, shift in todo:
        name = f"{args.experiment}_{variant}_shift{shift:g}"
        states.append(ensemble.State(name, os.path.join(root, name),
                                     state_arguments(args.experiment, variant, shift, args.end),
                                     shift, source=source))
        which[name] = variant
    failures = []

    def write(outcome):
        results = outcome_results(outcome, failures)
        if results is None:
            return
        summary, cpu, wall = results
        state, case = outcome.state, outcome.state.directory
        row = ledger_row(args.experiment, which[state.name], state.shift, args.end, summary,
                         cpu, wall, case)
        append_row(args.ledger, COLUMNS, row, HEADER)
        print(f"{args.experiment} {which[state.name]} shift {state.shift:g}: Sh {row['Sh']}, "
              f"q_v/q_f {row['q_v_over_q_f']} (CPU {cpu / args.end:.0f} s per simulated s)",
              flush=True)
    # --jobs is the cores: states of several ranks run fewer at once
    for ranks in sorted({state_ranks(s.args) for s in states}):
        group = [s for s in states if state_ranks(s.args) == ranks]
        ensemble.run_states(group, max(1, args.jobs // ranks), on_done=write)
    if failures:
        raise StudyError("; ".join(failures))


def refresh(args):
    """Analyses each finished state of the ledger again where its run is still on disk
    (`nearbed transport` in it: the measures added since it ran) and rewrites its row; the
    states whose runs are gone keep their rows."""
    rows = read_ledger(args.ledger)
    nearbed = [sys.executable, str(environment.REPO / "scripts" / "nearbed"), "transport"]
    for k, r in enumerate(rows):
        if r["experiment"] != args.experiment or not os.path.isdir(r["case"]):
            continue
        out = subprocess.run(nearbed + [r["case"]], capture_output=True, text=True)
        if out.returncode != 0:
            raise StudyError(f"{r['case']}: nearbed transport failed ({out.returncode}): "
                             f"{out.stderr.strip()}")
        with open(os.path.join(r["case"], "transport.json")) as f:
            summary = json.load(f)
        rows[k] = ledger_row(r["experiment"], r["variant"], float(r["shift"]),
                             float(r["end_s"]), summary, float(r["cpu_s"]),
                             float(r["wall_s"]), r["case"])
        print(f"study experiment: {r['case']} analysed again: q_v/q_f {rows[k]['q_v_over_q_f']}"
              f", mu/mu(J) {rows[k]['mu_over_boyer']}", flush=True)
    write_ledger(args.ledger, COLUMNS, rows, HEADER)


def _states(rows, experiment, variant, end):
    """The ledger's rows of one variant of an experiment at one record length."""
    return [r for r in rows if r["experiment"] == experiment and r["variant"] == variant
            and float(r["end_s"]) == end]


def _finite(rows, key):
    """The rows' finite values of a ledger column (an empty or nan cell left out)."""
    values = [float(r.get(key) or "nan") for r in rows]
    return [v for v in values if math.isfinite(v)]


def _mean(rows, key):
    values = _finite(rows, key)
    if not values:
        return math.nan, math.nan
    return ensemble.mean_and_error(values)


def table(rows, experiment, end):
    """Per variant: the states, Sh, h_f/D, Re_b, q_v/q_f (mean +- standard error between the
    states), against the measured mean, whether inside the measured band, and taken to the
    experiment's Sh by (Sh_exp/Sh)^SHIELDS_POWER against the measured mean; the experiment's
    own row first."""
    ref = experiment_measures.EXPERIMENTS[experiment]
    lo, mid, hi = ref["q_v_over_q_f"]
    lines = [f"| {experiment} | states | Sh | h_f/D | Re_b | q_v/q_f | against the measured "
             f"mean | in the band | at the measured Sh, against its mean | q/q_f (volume "
             f"flux) | mu/mu(J) | mu/(mu_c(J) + J) |",
             "|---|---:|---|---|---|---|---:|---|---:|---|---|---|",
             f"| measured | | {ref['Sh']:g} +- {ref['Sh_band']:g} | {ref['h_f_D']:g} +- 0.5 | "
             f"{ref['Re_b']:g} | {mid:.3g} ({lo:.3g} .. {hi:.3g}) | 1 | | 1 | | | |"]
    order = list(VARIANTS)
    groups = {}
    for r in rows:
        if r["experiment"] == experiment and float(r["end_s"]) == end:
            groups.setdefault(r["variant"], []).append(r)
    for variant in sorted(groups, key=lambda v: order.index(v) if v in order else len(order)):
        g = groups[variant]

        def pm(key, fmt, err_fmt=None):
            m, e = _mean(g, key)
            if not math.isfinite(m):
                return "n/a"
            return f"{m:{fmt}}" + ("" if not math.isfinite(e) else f" +- {e:{err_fmt or fmt}}")
        ratio, _ = _mean(g, "q_v_over_q_f")
        sh, _ = _mean(g, "Sh")
        inside = "yes" if lo <= ratio <= hi else ("above" if ratio > hi else "below")
        lines.append(f"| {variant} | {len(g)} | {pm('Sh', '.3f')} | {pm('h_f_D', '.2f')} | "
                     f"{pm('Re_b', '.3f')} | {pm('q_v_over_q_f', '.3g', '.2g')} | "
                     f"{ratio / mid:.2f} | {inside} | "
                     f"{ratio * (ref['Sh'] / sh) ** SHIELDS_POWER / mid:.2f} | "
                     f"{pm('q_over_q_f', '.3g', '.2g')} | {pm('mu_over_boyer', '.2f')} | "
                     f"{pm('mu_over_boyer_contacts', '.2f')} |")
    return "\n".join(lines)


# the quantities a comparison of two variants gives: (ledger column, label)
COMPARED = [("q_v_over_q_f", "q_v/q_f"), ("q_over_q_f", "q/q_f"), ("Sh", "Sh"),
            ("h_f_D", "h_f/D")]


def comparison(rows, experiment, end, first, second):
    """Variant second against variant first, their states independent: per quantity of COMPARED
    the relative difference of the means with its standard error, Welch's t and its two-sided
    p (ensemble.welch_difference); a line that says why where either has fewer than 2 states."""
    a, b = _states(rows, experiment, first, end), _states(rows, experiment, second, end)
    head = f"{second} ({len(b)} states) against {first} ({len(a)})"
    if len(a) < 2 or len(b) < 2:
        return f"{head}: needs 2 states or more of each"
    parts = []
    for key, label in COMPARED:
        va, vb = _finite(a, key), _finite(b, key)
        if len(va) < 2 or len(vb) < 2:
            continue
        d = ensemble.welch_difference(va, vb)
        parts.append(f"{label} {100 * d['difference']:+.1f} % +- {100 * d['error']:.1f} % "
                     f"(t {d['t']:.2f}, {d['dof']:.1f} dof, p {d['p']:.2g})")
    return f"{head}: " + "; ".join(parts)


def plot(path, rows, experiment, end):
    """The variants' mean (Sh, q_v nu / ((s-1) g D^3)) with the standard errors between their
    states, in the experiments' plane beside the experiments and the laws."""
    from . import bedload_laws, plots
    ga = experiment_measures.EXPERIMENTS_GALILEO
    points, h_f = {}, []
    for variant in VARIANTS:
        g = _states(rows, experiment, variant, end)
        if not g:
            continue
        sh, sh_err = _mean(g, "Sh")
        ratio, ratio_err = _mean(g, "q_v_over_q_f")
        re_b, _ = _mean(g, "Re_b")
        h_f.append(_mean(g, "h_f_D")[0])
        q = experiment_measures.velocity_flux_nu(ratio, re_b, ga)
        points[f"{variant} ({len(g)} state{'s' if len(g) != 1 else ''})"] = (
            sh, sh_err if math.isfinite(sh_err) else None, q,
            q * ratio_err / ratio if math.isfinite(ratio_err) else None)
    if not points:
        return None
    plots.plot_experiments(path, experiment_measures.experiment_points(ga), points,
                           bedload_laws.velocity_flux_laws(sum(h_f) / len(h_f)),
                           f"{experiment} against the case ({end:g} s, mean +- standard error "
                           f"between states)")
    return path


def plot_rheology(path, rows, experiment, end):
    """Each variant's q_v/q_f against the measured mean at its grains' mu / mu(J), with the
    standard errors between its states; None when no state has the rheology."""
    from . import plots
    lo, mid, hi = experiment_measures.EXPERIMENTS[experiment]["q_v_over_q_f"]
    points = {}
    for variant in VARIANTS:
        g = _states(rows, experiment, variant, end)
        mu, mu_err = _mean(g, "mu_over_boyer")
        ratio, ratio_err = _mean(g, "q_v_over_q_f")
        if not (math.isfinite(mu) and math.isfinite(ratio)):
            continue
        points[f"{variant} ({len(g)} state{'s' if len(g) != 1 else ''})"] = (
            mu, mu_err if math.isfinite(mu_err) else None, ratio / mid,
            ratio_err / mid if math.isfinite(ratio_err) else None)
    if not points:
        return None
    plots.plot_flux_against_rheology(path, points, (lo / mid, hi / mid),
                                     f"{experiment}: the flux against the grains' rheology "
                                     f"({end:g} s, mean +- standard error between states)")
    return path


def cmd_experiment(args):
    if args.experiment not in experiment_measures.EXPERIMENTS:
        raise SystemExit(f"nearbed study experiment: --experiment {args.experiment}: expected "
                         f"one of {', '.join(experiment_measures.EXPERIMENTS)}")
    def terminate(signum, frame):       # a kill stops the states' runs as well
        raise KeyboardInterrupt
    try:
        if args.refresh:
            refresh(args)
        elif not args.report:
            os.makedirs(args.keep, exist_ok=True)
            signal.signal(signal.SIGTERM, terminate)
            run(args)
    except (StudyError, ensemble.EnsembleError) as e:
        raise SystemExit(f"nearbed study experiment: {e}")
    except KeyboardInterrupt:
        raise SystemExit("nearbed study experiment: stopped, and the states' runs with it: the "
                         "same command resumes them")
    print(f"{args.experiment} against the case ({args.end:g} s records, one rank unless the "
          f"variant says otherwise; mean +- the standard error between the states):")
    rows = read_ledger(args.ledger)
    print(table(rows, args.experiment, args.end))
    for first, second in args.compare or []:
        print("\n" + comparison(rows, args.experiment, args.end, first, second))
    print("\nVariants: " + "; ".join(f"{k}: {v[1]}" for k, v in VARIANTS.items()))
    path = args.plot or str(environment.DATA / f"experiment_{args.experiment}.png")
    if plot(path, rows, args.experiment, args.end):
        print(f"wrote {path}")
    path = str(environment.DATA / f"experiment_{args.experiment}_rheology.png")
    if plot_rheology(path, rows, args.experiment, args.end):
        print(f"wrote {path}")
    return 0


def add_arguments(p):
    """The options of `nearbed study experiment`."""
    p.add_argument("--experiment", default="aussillous2013-A9",
                   help="the preset of Allrun -experiment (default aussillous2013-A9)")
    p.add_argument("--variants", nargs="+", default=["A2", "standard"],
                   help=f"the changes, one at a time: {', '.join(VARIANTS)} (default A2 standard)")
    p.add_argument("--states", type=int, default=2, help="initial states per variant (default 2)")
    p.add_argument("--shifts", type=float, nargs="+",
                   help="these initial states (Allrun -shift) instead of the first --states")
    p.add_argument("--end", type=float, default=12.0,
                   help="the end of each run [s], the preparation included (default 12)")
    p.add_argument("--jobs", type=int, default=1,
                   help="the cores the states share: as many states at once as fit, one rank "
                        "each (the variants of 2 ranks take 2)")
    p.add_argument("--case", default=str(bedload_runs.CASE),
                   help="the case copied (default the repository's cases/bedload)")
    p.add_argument("--report", action="store_true", help="the table of the ledger, no runs")
    p.add_argument("--compare", nargs=2, action="append", metavar=("FIRST", "SECOND"),
                   help="after the table, SECOND's states against FIRST's: the relative "
                        "difference of q_v/q_f, q/q_f, Sh and h_f/D with its error, Welch's t "
                        "and p (repeatable)")
    p.add_argument("--refresh", action="store_true",
                   help="analyse the ledger's finished states again where their runs are on "
                        "disk (the measures added since), then the table; no runs")
    p.add_argument("--keep", default=os.path.join(os.getcwd(), "study_experiment"),
                   help="the runs' folder (default ./study_experiment)")
    p.add_argument("--ledger", default=str(LEDGER))
    p.add_argument("--plot", type=os.path.abspath, default=None,
                   help="the plot of the variants in the experiments' plane (default "
                        "data/experiment_<experiment>.png)")
    p.set_defaults(func=cmd_experiment)
