"""The report of `nearbed transport`: the printed summary, the plots and the files written
(transport.csv, transport.json) of what bedload_case.analyse found. It prints and draws the
summary; it does not add to it.
"""
import json
import os
import sys

import numpy as np

from . import bedload_case, channel, experiment_measures, profiles, rheology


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


def write_experiment_measures(path, summary):
    """The experiments' quantities: quantity,value,uncertainty,definition (empty: not known)."""
    with open(path, "w") as f:
        f.write("quantity,value,uncertainty,definition\n")
        for key, value, err, what in experiment_measures.csv_rows(summary):
            cells = ["" if v is None else f"{v:.9e}" for v in (value, err)]
            f.write(f"{key},{cells[0]},{cells[1]},\"{what}\"\n")


def write_rheology(path, prof):
    """The grains' rheology per slab (rheology.profile); empty cells where it is not defined."""
    keys = list(prof)
    with open(path, "w") as f:
        f.write(",".join(keys) + "\n")
        for row in zip(*(prof[k] for k in keys)):
            f.write(",".join("" if not np.isfinite(v) else f"{v:.9e}" for v in row) + "\n")


def _rheology_line(sm):
    """The grains' mu(J) and phi(J) against Boyer et al. (2011) in the dense mobile layer."""
    if sm.get("rheology_mu_over_boyer") is None:
        return ("  rheology         no slab of the mobile layer with solid fraction >= "
                f"{rheology.DENSE_SOLID_FRACTION} shears: not compared with mu(J)")
    return (f"  rheology         mu / mu(J) = {sm['rheology_mu_over_boyer']:.3f}, phi / phi(J) = "
            f"{sm['rheology_phi_over_boyer']:.3f} (Boyer et al. 2011; mean over "
            f"{sm['rheology_slabs']} slabs of the mobile layer with solid fraction >= "
            f"{rheology.DENSE_SOLID_FRACTION}, J = {sm['rheology_J_min']:.2g} .. "
            f"{sm['rheology_J_max']:.2g})\n"
            f"                   mu / (mu_c(J) + J) = {sm['rheology_mu_over_boyer_contacts']:.3f} "
            f"(the law's contacts and fluid; its suspension's part 5/2 phi_m J^1/2, which cells "
            f"of a grain do not resolve, is {sm['rheology_suspension_share']:.2f} of mu(J); "
            f"Allrun -suspension 1 puts it between the grains)")


def _experiment_lines(sm):
    """The experiments' quantities (Biegert et al. 2017, sec. 6) beside the project's own."""
    e = {k[len(experiment_measures.PREFIX):]: v for k, v in sm.items()
         if k.startswith(experiment_measures.PREFIX)}
    if not e:
        return ["  the experiments' definitions: no level where the solid fraction falls below "
                f"{experiment_measures.CLEAR_FLUID_SOLID_FRACTION}"]

    def flux(name, unit):
        if e[name + "_uncertainty"] is not None:
            return _pm(e[name], e[name + "_uncertainty"], ".4e") + unit
        bound = e[name + "_uncertainty_min"]
        return (f"{e[name]:.4e}{unit}, NO ERROR ESTIMATE" +
                ("" if bound is None else f": at least +- {bound:.1e} by blocking"))
    h_err = e["h_f_uncertainty_m"]
    lid = "eq. 31" if sm["parameters"]["top"] == 1.0 else "eq. 31 with 3 for the free-slip top"
    return [
        f"  the experiments' definitions ({experiment_measures.SOURCE}, sec. 6, for "
        f"Aussillous et al. 2013):",
        f"  clear fluid      h_f   = {e['h_f_D']:.3f} D"
        + ("" if h_err is None else f" +- {h_err / sm['parameters']['D']:.1e} D")
        + f" above phi < {experiment_measures.CLEAR_FLUID_SOLID_FRACTION} (sec. 6.1)",
        f"  fluid flow rate  q_f   = {_pm(e['q_f'], e['q_f_uncertainty'], '.4e')} m^2/s, pore "
        f"flow included (eq. 32; {e['fluid_fields']} fields); Re_b = "
        f"{_pm(e['Re_b'], e['Re_b_uncertainty'], '.4g')} (eq. 30)",
        f"  Shields number   Sh    = {_pm(e['Sh'], e['Sh_uncertainty'], '.4f')} ({lid}; at "
        f"h_f +- R_p {e['Sh_at_h_f_plus_R_p']:.3f} .. {e['Sh_at_h_f_minus_R_p']:.3f}, Table 4)",
        f"  velocity flux    q_v   = {flux('q_v', ' m^2/s')} (eq. 34, 35: centre bins of R_p "
        f"ending at h_p; sd over time {e['q_v_sd']:.2e})",
        f"  flux ratios      q_v/q_f = {flux('q_v_over_q_f', '')} (Table 5; mean +- sd "
        f"{e['q_v_over_q_f'] - e['q_v_over_q_f_sd']:.3e} .. "
        f"{e['q_v_over_q_f'] + e['q_v_over_q_f_sd']:.3e}), volume flux q/q_f = "
        f"{_pm(e['q_over_q_f'], e['q_over_q_f_uncertainty'], '.4e')}"]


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
    # the laws along Theta at the case's geometry: the pressure gradient grows with Theta
    per_theta = sm["laws_pressure_gradient"] / sm["Theta"] if sm["Theta"] > 0 else 0.0
    laws = {name: (law.label, (lambda th, n=name: bedload_laws.at_case(th, per_theta * th)[n]))
            for name, law in bedload_laws.LAWS.items()}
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
    if sm.get("z_flow_origin_m") is not None:
        print(f"  flow's origin    z_0   = {sm['z_flow_origin_m'] * 1e3:.4f} mm, "
              f"{sm['flow_origin_below_bed_D']:.2f} D below z_b at solid fraction "
              f"{sm['phi_at_flow_origin']:.2f} (the clear fluid's parabola at u = 0)")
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
                                           for n, v in sm["laws_q_nu"].items()))
    for line in _experiment_lines(sm):
        print(line)
    if res.rheology is not None:
        print(_rheology_line(sm))
        files.append(os.path.join(args.case, "transport_rheology.csv"))
        write_rheology(files[-1], res.rheology)
        files.append(os.path.join(args.case, "transport_rheology.png"))
        plots.plot_rheology(files[-1], res.rheology,
                            rheology.compared_layer(res.rheology, g["z_bed"], g["h_mobile"]),
                            g["z_bed"], d, rheology.boyer_friction,
                            rheology.boyer_solid_fraction, title,
                            law_mu_contacts=rheology.boyer_friction_without_suspension)
    files.append(os.path.join(args.case, "transport_experiments.csv"))
    write_experiment_measures(files[-1], sm)
    if sm.get(experiment_measures.PREFIX + "Sh") and sm.get(experiment_measures.PREFIX + "q_v"):
        files.append(os.path.join(args.case, "transport_experiments.png"))
        plot_experiments(files[-1], sm, title)
    return files


def plot_experiments(path, sm, title, points=None):
    """The run (or points: label -> summary) in the experiments' plane, beside them and the
    laws in their definitions."""
    from . import bedload_laws, plots
    e = lambda s, k: s.get(experiment_measures.PREFIX + k)     # noqa: E731
    points = points or {"this run": sm}
    marks = {}
    for label, s in points.items():
        q_v_nu, q_v = e(s, "q_v_nu"), e(s, "q_v")
        err = e(s, "q_v_uncertainty") or e(s, "q_v_uncertainty_min")
        marks[label] = (e(s, "Sh"), e(s, "Sh_uncertainty"), q_v_nu,
                        None if not err or not q_v else q_v_nu * err / q_v)
    lid = (sm.get("tau_lid_Pa") or 0) > 0
    plots.plot_experiments(path, experiment_measures.experiment_points(), marks,
                           bedload_laws.velocity_flux_laws(e(sm, "h_f_D"), lid), title)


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
