"""Plots of a bedload run (matplotlib, Agg backend: no display needed)."""
import itertools
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def _save(fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def _errorbar_points(ax, points):
    """points: label -> (x, x error or None, y, y error or None), each its own marker (they
    cycle with the colours' 10 at a different period: every point is drawn); the lower bar
    kept above 0 for log axes."""
    markers = itertools.cycle("o^vD<>p*hXPd")
    for (label, (x, xerr, y, yerr)), marker in zip(points.items(), markers):
        ax.errorbar([x], [y], xerr=None if xerr is None else [[xerr], [xerr]],
                    yerr=None if yerr is None else [[min(yerr, 0.99 * y)], [yerr]],
                    fmt=marker, ms=7, capsize=3, label=label)


def _legend_beside(ax):
    """The legend beside the axes: with many points one inside would hide what they show."""
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=7, borderaxespad=0)


def _q_panel(ax, t, q, t_from, q_mean, q_err, steady, q_err_min=None):
    """q(t) with the averaging window, its mean and (steady) its uncertainty, or the lower
    bound of it where blocking finds no plateau."""
    ax.plot(t, q, lw=1, label="q(t)")
    label = "steady from" if steady else "averaged from (not steady)"
    ax.axvline(t_from, color="g" if steady else "r", ls=":", lw=1.5,
               label=f"{label} t = {t_from:.3g} s")
    window = t >= t_from
    ax.plot(t[window], np.full(window.sum(), q_mean), "k--", lw=1,
            label=f"mean {q_mean:.3e}" + (f" $\\pm$ {q_err:.1e}" if q_err is not None else
                                          f" (error at least {q_err_min:.1e})"
                                          if q_err_min is not None else ""))
    if q_err is not None:
        ax.fill_between(t[window], q_mean - q_err, q_mean + q_err, color="k", alpha=0.2, lw=0)
    ax.set_xlabel("time t (s)")
    ax.set_ylabel("transport rate q (m$^2$/s)")
    ax.legend(loc="best", fontsize=8)


def plot_bedload(path, t, q, q_mean, z, vx, zflow, depth, u_of_z, title, t_from=None,
                 q_err=None, steady=True):
    """Left: transport rate q(t) with its averaging window and mean. Right: grain velocity
    against height, with the fluid velocity profile that drove them (the standalone case)."""
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4))
    _q_panel(ax1, np.asarray(t), np.asarray(q), t[0] if t_from is None else t_from, q_mean,
             q_err, steady)
    ax2.plot(vx, z * 1e3, ".", ms=2, alpha=0.4, label="grains (last frames)")
    zz = np.linspace(zflow, zflow + depth, 200)
    ax2.plot(u_of_z(zz), zz * 1e3, "r-", lw=1, label="fluid (analytic)")
    ax2.set_xlabel("streamwise velocity (m/s)")
    ax2.set_ylabel("z (mm)")
    ax2.set_ylim(0, (zflow + 0.4 * depth) * 1e3)
    # the grains set the scale: the fluid above them is much faster
    ax2.set_xlim(min(0.0, float(np.min(vx))), 3.0 * max(float(np.max(vx)), 1e-12))
    ax2.legend(loc="best")
    fig.suptitle(title)
    _save(fig, path)


def plot_transport_series(path, t, q, t_from, q_mean, q_err, steady, title, q_err_min=None):
    """q(t) of a coupled run with the detected steady start, the mean and its uncertainty."""
    fig, ax = plt.subplots(figsize=(7, 4))
    _q_panel(ax, np.asarray(t), np.asarray(q), t_from, q_mean, q_err, steady, q_err_min)
    ax.set_title(title, fontsize=9)
    _save(fig, path)


def plot_profiles(path, zc, phi, phi_mobile, u_p, z_fluid, u_fluid, eps, z_bed, h_mobile,
                  d, title, above=5.0):
    """Solid fraction, grain and fluid velocity against height (in grain diameters from the
    bed surface, up to `above` diameters over it), with the bed surface and the base of the
    mobile layer."""
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 5), sharey=True)
    zz = (np.asarray(zc) - z_bed) / d
    zf = (np.asarray(z_fluid) - z_bed) / d
    u_fluid = np.asarray(u_fluid)
    ax1.plot(phi, zz, "k-", lw=1.2, label="solid fraction (all grains)")
    ax1.plot(phi_mobile, zz, "b--", lw=1, label="mobile grains")
    ax1.plot(1.0 - np.asarray(eps), zf, "c:", lw=1.2, label="1 - void fraction (CFD)")
    ax1.set_xlabel("solid fraction")
    ax1.set_ylabel("(z - z$_b$) / D")
    ax2.plot(u_p, zz, "b.-", ms=3, lw=1, label="grains (mobile)")
    ax2.plot(u_fluid, zf, "r-", lw=1, label="fluid (CFD, interstitial)")
    ax2.set_xlabel("streamwise velocity (m/s)")
    shown = zf <= above
    top = max(float(np.nanmax(u_p)) if np.any(np.isfinite(u_p)) else 0.0,
              float(u_fluid[shown].max()) if shown.any() else 0.0)
    ax2.set_xlim(min(0.0, float(np.nanmin(u_p)) if np.any(np.isfinite(u_p)) else 0.0),
                 1.05 * top if top > 0 else 1.0)
    ax1.set_ylim(float(min(zz[0], zf[0])), above)
    for ax in (ax1, ax2):
        ax.axhline(0.0, color="g", lw=1, label="bed surface (solid fraction 0.3)")
        ax.axhline(-h_mobile / d, color="m", ls="--", lw=1, label="base of the mobile layer")
        ax.legend(loc="best", fontsize=7)
    fig.suptitle(title, fontsize=9)
    _save(fig, path)


def plot_laws(path, laws, galileo, points, title):
    """Phi against Theta: the laws (name -> (label, function)) at the case's Galileo number
    and the measured points (label -> (Theta, Phi, Phi uncertainty or None))."""
    fig, ax = plt.subplots(figsize=(6.5, 5))
    thetas = [p[0] for p in points.values() if p[0] > 0]
    top = max([0.6] + [2.0 * th for th in thetas])
    theta = np.linspace(0.0, top, 400)[1:]
    for label, fn in laws.values():
        phi = fn(theta) * galileo
        ok = phi > 0
        ax.plot(theta[ok], phi[ok], lw=1.2, label=label)
    for (label, (th, phi, err)), marker in zip(points.items(), "os^v"):
        if phi > 0:
            ax.errorbar([th], [phi], yerr=None if err is None else [[min(err, 0.99 * phi)],
                                                                       [err]],
                        fmt=marker, ms=7, capsize=3, label=label)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlim(0.05, top)
    measured = [p[1] for p in points.values() if p[1] > 0]
    if measured:
        ax.set_ylim(bottom=min(measured) / 100.0)
    ax.set_xlabel(r"Shields number $\Theta$")
    ax.set_ylabel(r"Einstein number $\Phi = q / \sqrt{(s-1) g D^3}$")
    ax.legend(loc="best", fontsize=8)
    ax.set_title(title, fontsize=9)
    _save(fig, path)


def plot_experiments(path, experiments, points, laws, title):
    """The laminar experiments' plane: the particle velocity flux q_v nu / ((s-1) g D^3) against
    their Shields number Sh. experiments: name -> (Sh, its +-, (q_v_nu low, mean, high)), drawn
    as boxes of their bands; points: label -> (Sh, Sh error or None, q_v_nu, its error or
    None); laws: label -> function of Sh giving q_v_nu."""
    fig, ax = plt.subplots(figsize=(6.5, 5))
    for k, (name, (sh, band, (lo, mid, hi))) in enumerate(experiments.items()):
        ax.errorbar([sh], [mid], xerr=[[band], [band]], yerr=[[mid - lo], [hi - mid]], fmt="s",
                    color="0.35", mfc="white", ms=6, capsize=3, lw=1)
        ax.annotate(name.split("-")[-1], (sh, mid), textcoords="offset points",
                    xytext=(6, 4 if k % 2 else -10), fontsize=7, color="0.35")
    sh_all = [e[0] for e in experiments.values()] + [p[0] for p in points.values()]
    sh = np.linspace(0.1, 1.4 * max(sh_all), 300)
    for label, fn in laws.items():
        q = np.asarray(fn(sh), dtype=float)
        ok = np.isfinite(q) & (q > 0)
        ax.plot(sh[ok], q[ok], lw=1.2, label=label)
    _errorbar_points(ax, points)
    ax.plot([], [], "s", color="0.35", mfc="white", label="experiments (Biegert et al. 2017, "
                                                           "Tables 4, 5: mean +- sd)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ys = [e[2][0] for e in experiments.values()] + [e[2][2] for e in experiments.values()] \
        + [p[2] for p in points.values() if p[2] and p[2] > 0]
    ax.set_ylim(min(ys) / 5, max(ys) * 5)
    ax.set_xlabel(r"Shields number $Sh = 6 Re_b / Ga^2 (D/h_f)^2$")
    ax.set_ylabel(r"velocity flux $q_v \nu / ((s-1) g D^3)$")
    _legend_beside(ax)
    ax.set_title(title, fontsize=9)
    fig.set_size_inches(9.5, 5)
    _save(fig, path)


def plot_rheology(path, prof, layer, z_bed, d, law_mu, law_phi, title, dilute=0.05,
                  law_mu_contacts=None):
    """The grains' stress ratio mu and solid fraction phi against the viscous number J of
    their shear, slab by slab where phi >= dilute (colour: height over the bed surface in D),
    the compared layer (layer: mask) larger, beside the laws law_mu(J), law_phi(J) (and
    law_mu_contacts(J), the law without the suspension's part, dashed)."""
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4.5))
    J, height = prof["J"], (prof["z_m"] - z_bed) / d
    shown = np.isfinite(J) & (J > 0) & np.isfinite(prof["mu"]) & (prof["phi"] >= dilute)
    if shown.any():
        norm = matplotlib.colors.Normalize(height[shown].min(), height[shown].max())
        jj = np.logspace(np.log10(J[shown].min()) - 0.5, np.log10(J[shown].max()) + 0.5, 200)
        rest = shown & ~layer
        for ax, key, law, label in ((ax1, "mu", law_mu, r"$\mu = \tau / P$"),
                                    (ax2, "phi", law_phi, r"solid fraction $\phi$")):
            ax.plot(jj, law(jj), "k-", lw=1.2, label="Boyer et al. (2011)")
            if key == "mu" and law_mu_contacts is not None:
                ax.plot(jj, law_mu_contacts(jj), "k--", lw=1.0,
                        label=r"its contacts and fluid, $\mu_c(J) + J$")
            ax.scatter(J[rest], prof[key][rest], c=height[rest], cmap="viridis", norm=norm,
                       s=7, alpha=0.6, label="other slabs")
            sc = ax.scatter(J[layer], prof[key][layer], c=height[layer], cmap="viridis",
                            norm=norm, s=22, edgecolors="k", linewidths=0.4,
                            label=r"mobile layer, $\phi \geq$ 0.4")
            ax.set_xscale("log")
            ax.set_xlabel(r"viscous number $J = \eta_f \dot\gamma_p / P$")
            ax.set_ylabel(label)
            ax.legend(loc="best", fontsize=7)
        ax1.set_yscale("log")
        fig.colorbar(sc, ax=ax2, label=r"(z - z$_b$) / D")
    fig.suptitle(title, fontsize=9)
    _save(fig, path)


def plot_flux_against_rheology(path, points, band, title):
    """Each variant's flux against the measured one (y, log) at the stress its grains carry
    against the law's, mu / mu(J) (x); points: label -> (x, x error or None, y, y error or
    None); band: the measured band of y (low, high) drawn across."""
    fig, ax = plt.subplots(figsize=(9.5, 5))
    ax.axhspan(band[0], band[1], color="0.85", lw=0, label="measured band (mean +- sd)")
    ax.axhline(1.0, color="0.5", lw=1, ls="--")
    ax.axvline(1.0, color="0.5", lw=1, ls=":", label="the law's stress")
    _errorbar_points(ax, points)
    ax.set_yscale("log")
    ax.yaxis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
    ax.yaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    ax.set_yticks([0.5, 1, 2, 3, 5])
    ax.set_xlabel(r"stress the grains carry against Boyer et al.'s, $\mu / \mu(J)$ "
                  r"(mobile layer, $\phi \geq$ 0.4)")
    ax.set_ylabel(r"$q_v / q_f$ against the measured mean")
    _legend_beside(ax)
    ax.set_title(title, fontsize=9)
    _save(fig, path)
