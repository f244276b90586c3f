"""The quantities of the laminar bedload experiments of Aussillous et al. (2013, J. Fluid Mech.
736, 594-615) in the definitions with which Biegert, Vowinckel & Meiburg (2017, J. Comput. Phys.
340, 105, sec. 6, arXiv:1608.03566) set them up and tabulated them (their Tables 3 to 5), so that
a run is read against those tables as they are (docs/transport.md, "The experiments'
definitions"):

    h_p    the top of the particle phase: above it the mean solid fraction phi < 0.05     sec. 6.1
    h_f    = z_top - h_p, the clear-fluid height                                          sec. 6.1
    Ga     = sqrt((s - 1) g D^3) / nu                                                      eq. 29
    q_f    = (1 / (Lx Lz)) integral of (1 - phi) u over the whole fluid volume             eq. 32
    Re_b   = q_f / nu                                                                      eq. 30
    Sh     = 6 Re_b / Ga^2 (D / h_f)^2                                                     eq. 31
    u_p(y) the mean velocity of the grains whose centres lie in a bin of width R_p, the bins
           arranged so that the topmost one ends at h_p                                   sec. 6.2
    q_v    = integral of u_p(y) dy (the particle velocity flux)                            eq. 34
    <q_v>  = its time average over the steady state                                        eq. 35

Eq. 31 is the wall stress of plane Poiseuille flow of the clear fluid between the bed and the
lid of their duct, tau = 6 mu q_f / h_f^2; under the free-slip top of an open channel the same
stress of the half-Poiseuille profile is 3 mu q_f / h_f^2, and shields_clear_fluid uses 3
there (the experiments are ducts: their Sh is the lid's).

Here (1 - phi) u is nearbedFoam's voidfraction times its interstitial U, the superficial
velocity, averaged cell by cell over each layer (not the product of the layers' means), and
q_f includes the pore flow inside the bed.  A bin that holds no grain centre in a frame adds 0
to that frame's q_v (no grains, no particle velocity): below the surface of a random bed every
bin of R_p holds some.

Errors are each record's own (one record's blocking error is not the error of a mean over
initial states): q_v's by blocking its per-frame series (timeseries.blocking); h_f's by batch
means, h_p of the mean profile of each block of frames as long as the plateau block of q's
blocking;
q_f's by blocking its per-time-directory series, else the standard deviation of those values
(the variance of a mean never exceeds that of its samples); derived quantities by first-order
propagation of independent relative errors.  Biegert et al.'s Table 5 gives the experiments'
band as the mean +- the standard deviation over the averaging time: q_v_sd, the standard
deviation of q_v(t), is that band's half-width for a run.
"""
import math

import numpy as np

from . import profiles, timeseries

CLEAR_FLUID_SOLID_FRACTION = 0.05   # h_f above phi < 0.05 (Biegert et al. 2017, sec. 6.1)
DUCT_STRESS, OPEN_STRESS = 6.0, 3.0  # clear-fluid wall stress, in mu q_f / h_f^2: lid, free slip
PREFIX = "exp_"                     # the summary's keys of these quantities


def particle_top(zc, phi, threshold=CLEAR_FLUID_SOLID_FRACTION):
    """h_p: the highest height where the mean solid fraction phi (slab centres zc) falls
    below threshold going up, linear between the centres; None if phi never reaches it."""
    return profiles.bed_surface(zc, phi, threshold)


def fluid_flow_rate(eps, u, layers, dz):
    """q_f of one field (eq. 32): the layer means of the cells' superficial velocity eps u
    (layers: the cell indices of each layer, profiles.cell_layers) summed over the depth."""
    superficial = np.asarray(eps, dtype=float) * np.asarray(u, dtype=float)
    return float(superficial[layers].mean(axis=1).sum() * dz)


def shields_clear_fluid(re_b, galileo, d, h_f, lid=True):
    """Sh = c Re_b / Ga^2 (D / h_f)^2 (eq. 31, c = 6, the duct's lid); c = 3 under a free-slip
    top (the half-Poiseuille wall stress 3 mu q_f / h_f^2)."""
    return (DUCT_STRESS if lid else OPEN_STRESS) * re_b / galileo ** 2 * (d / h_f) ** 2


def velocity_bins(h_p, z_floor, width):
    """Edges of the bins of u_p(y), ascending: width each, the topmost one ending at h_p, the
    lowest cut at the floor."""
    n = int(math.ceil((h_p - z_floor) / width - 1e-9))
    return np.maximum(h_p - width * np.arange(n, -1, -1), z_floor)


def velocity_flux(z, vx, edges):
    """q_v of one frame (eq. 34): the sum over the bins [edges) of the mean vx of the grains
    whose centres z lie in each, times its width; an empty bin adds 0."""
    z = np.asarray(z, dtype=float)
    k = np.searchsorted(edges, z, side="right") - 1
    inside = (k >= 0) & (k < len(edges) - 1)
    count = np.bincount(k[inside], minlength=len(edges) - 1)
    total = np.bincount(k[inside], weights=np.asarray(vx, dtype=float)[inside],
                        minlength=len(edges) - 1)
    mean = np.divide(total, count, out=np.zeros(len(count)), where=count > 0)
    return float(np.sum(mean * np.diff(edges)))


def batch_mean_error(samples, block_size, statistic, min_blocks=timeseries.MIN_BLOCKS):
    """Standard error of statistic(mean of the samples) by batch means: the statistic of each
    block of block_size consecutive samples (rows), their standard deviation over sqrt(blocks);
    None with fewer than min_blocks blocks or where a block's statistic is None."""
    samples = np.asarray(samples, dtype=float)
    blocks = len(samples) // block_size
    if blocks < min_blocks:
        return None
    values = [statistic(samples[b * block_size:(b + 1) * block_size].mean(axis=0))
              for b in range(blocks)]
    if any(v is None for v in values):
        return None
    return float(np.std(values, ddof=1) / math.sqrt(blocks))


def relative_error(*pairs):
    """Relative error of a product of powers: pairs (value, error, power); None if any error
    is None."""
    if any(e is None for _, e, _ in pairs):
        return None
    return math.sqrt(sum((p * e / v) ** 2 for v, e, p in pairs))


def series_error(x):
    """The blocking error of the mean of x and its plateau block size, or (None, None)."""
    try:
        blk = timeseries.blocking(x)
    except timeseries.RecordTooShort:
        return None, None
    return blk.error, blk.block_size


def measures(zc, phi_frames, grains, fluid_rates, z_floor, z_top, lid, d, nu, s, g, q, q_error,
             block_size):
    """The experiments' quantities of one record, the summary's keys (PREFIX) with their
    errors (None where the data give none).

    zc, phi_frames: slab centres and the solid fraction of all grains per steady frame (rows);
    grains: (z, vx) of every grain's centre per steady frame; fluid_rates: q_f of each time
    directory of the steady part; z_top: the top of the fluid (lid or free-slip); d the mean
    diameter (R_p = d/2); g the gravity normal to the bed; q, q_error: the volume flux and
    its error; block_size: frames per block of q's blocking plateau (None: no plateau), the
    batches of h_f's error.  Where q_v's blocked error reaches no plateau (q_v still drifts),
    q_v_uncertainty is None and q_v_uncertainty_min the largest blocked error, a lower
    bound, as for q."""
    phi_mean = np.asarray(phi_frames, dtype=float).mean(axis=0)
    h_p = particle_top(zc, phi_mean)
    if h_p is None:
        return {}
    h_f = z_top - h_p
    edges = velocity_bins(h_p, z_floor, d / 2)
    q_v_t = np.array([velocity_flux(z, vx, edges) for z, vx in grains])
    q_v = float(q_v_t.mean())
    q_v_error, _ = series_error(q_v_t)
    q_v_bound = None if q_v_error is not None else timeseries.blocking_lower_bound(q_v_t)
    if q_v_bound is not None and not math.isfinite(q_v_bound):
        q_v_bound = None

    def height(phi):
        top = particle_top(zc, phi)
        return None if top is None else z_top - top
    h_f_error = None if block_size is None else batch_mean_error(phi_frames, block_size, height)

    rates = np.asarray(fluid_rates, dtype=float)
    q_f = float(rates.mean())
    q_f_error, _ = series_error(rates)
    if q_f_error is None and len(rates) > 1:
        q_f_error = float(rates.std(ddof=1))        # a bound: var(mean) <= var(samples)
    ga = math.sqrt((s - 1.0) * g * d ** 3) / nu
    re_b = q_f / nu
    sh = shields_clear_fluid(re_b, ga, d, h_f, lid)

    def scaled(value, *pairs):
        rel = relative_error(*pairs)
        return None if rel is None else abs(value) * rel

    out = {"z_particle_top_m": h_p, "h_f_m": h_f, "h_f_D": h_f / d,
           "h_f_uncertainty_m": h_f_error,
           "q_f": q_f, "q_f_uncertainty": q_f_error, "fluid_fields": int(len(rates)),
           "Re_b": re_b, "Re_b_uncertainty": None if q_f_error is None else q_f_error / nu,
           "Ga": ga, "Sh": sh,
           "Sh_uncertainty": scaled(sh, (q_f, q_f_error, 1), (h_f, h_f_error, 2)),
           "Sh_at_h_f_plus_R_p": shields_clear_fluid(re_b, ga, d, h_f + d / 2, lid),
           "Sh_at_h_f_minus_R_p": shields_clear_fluid(re_b, ga, d, h_f - d / 2, lid),
           "q_v": q_v, "q_v_uncertainty": q_v_error, "q_v_uncertainty_min": q_v_bound,
           "q_v_sd": float(q_v_t.std(ddof=1)),
           "q_v_nu": q_v * nu / ((s - 1.0) * g * d ** 3),
           "q_v_over_q_f": q_v / q_f,
           "q_v_over_q_f_uncertainty": scaled(q_v / q_f, (q_v, q_v_error, 1),
                                              (q_f, q_f_error, -1)),
           "q_v_over_q_f_uncertainty_min": None if q_v_bound is None else q_v_bound / q_f,
           "q_v_over_q_f_sd": float(q_v_t.std(ddof=1)) / q_f,
           "q_over_q_f": q / q_f,
           "q_over_q_f_uncertainty": scaled(q / q_f, (q, q_error, 1), (q_f, q_f_error, -1))}
    return {PREFIX + k: v for k, v in out.items()}


# The experiments as Biegert et al. (2017) tabulate them: Re_b and h_f/D (+- R_p) with Sh and
# its +- (Table 4, "Exp."), and the measured q_v/q_f as mean - sd, mean, mean + sd over the
# averaging time (Table 5). Sh of A1 and A2 is not eq. 31 of their Re_b and h_f (0.230:
# docs/transport.md); it is given as tabulated.
EXPERIMENTS = {
    "aussillous2013-A1": dict(Re_b=0.301, h_f_D=7.05, Sh=0.24, Sh_band=0.03,
                              q_v_over_q_f=(5e-3, 1.2e-2, 1.9e-2)),
    "aussillous2013-A2": dict(Re_b=0.402, h_f_D=8.15, Sh=0.24, Sh_band=0.03,
                              q_v_over_q_f=(5e-3, 1.1e-2, 1.6e-2)),
    "aussillous2013-A9": dict(Re_b=1.01, h_f_D=10.29, Sh=0.37, Sh_band=0.04,
                              q_v_over_q_f=(4.87e-3, 8.20e-3, 1.15e-2)),
    "aussillous2013-A10": dict(Re_b=1.15, h_f_D=11.27, Sh=0.35, Sh_band=0.03,
                               q_v_over_q_f=(5.17e-3, 7.04e-3, 8.91e-3)),
}


# Table 3's Galileo number of the experiments' grains and fluid
EXPERIMENTS_GALILEO = 0.397


def velocity_flux_nu(q_v_over_q_f, re_b, galileo):
    """q_v nu / ((s - 1) g D^3) of a ratio q_v/q_f at Re_b: q_v = (q_v/q_f) Re_b nu, and
    nu^2 / ((s - 1) g D^3) = 1/Ga^2."""
    return q_v_over_q_f * re_b / galileo ** 2


def experiment_points(galileo=EXPERIMENTS_GALILEO):
    """The experiments in the plane of Sh and q_v nu / ((s - 1) g D^3): name -> (Sh, its +-,
    (q_v_nu of mean - sd, mean, mean + sd))."""
    return {name: (e["Sh"], e["Sh_band"],
                   tuple(velocity_flux_nu(r, e["Re_b"], galileo) for r in e["q_v_over_q_f"]))
            for name, e in EXPERIMENTS.items()}


# what the report prints and transport_experiments.csv lists: (key, its error's key or None,
# the definition and its source)
SOURCE = "Biegert, Vowinckel & Meiburg (2017), J. Comput. Phys. 340"
QUANTITIES = (
    ("h_f_D", None, "clear-fluid height / D above phi < 0.05 (sec. 6.1)"),
    ("h_f_m", "h_f_uncertainty_m", "clear-fluid height above phi < 0.05 [m] (sec. 6.1)"),
    ("q_f", "q_f_uncertainty", "fluid flow rate, integral of (1 - phi) u over the depth, pore "
                               "flow included [m^2/s] (eq. 32)"),
    ("Re_b", "Re_b_uncertainty", "bulk Reynolds number q_f / nu (eq. 30)"),
    ("Ga", None, "Galileo number sqrt((s-1) g D^3) / nu (eq. 29)"),
    ("Sh", "Sh_uncertainty", "Shields number 6 Re_b / Ga^2 (D / h_f)^2 (eq. 31; 3 under a "
                             "free-slip top)"),
    ("Sh_at_h_f_plus_R_p", None, "Sh at h_f + R_p (Table 4's band)"),
    ("Sh_at_h_f_minus_R_p", None, "Sh at h_f - R_p (Table 4's band)"),
    ("q_v", "q_v_uncertainty", "particle velocity flux, integral of u_p in centre bins of R_p "
                               "ending at h_p, time-averaged [m^2/s] (eq. 34, 35)"),
    ("q_v_uncertainty_min", None, "where q_v's blocked error reaches no plateau: its largest "
                                  "value, a lower bound of q_v's error [m^2/s]"),
    ("q_v_sd", None, "standard deviation of q_v(t) over the steady part [m^2/s] (Table 5's band)"),
    ("q_v_nu", None, "q_v nu / ((s-1) g D^3)"),
    ("q_v_over_q_f", "q_v_over_q_f_uncertainty", "q_v / q_f (Table 5)"),
    ("q_v_over_q_f_sd", None, "standard deviation of q_v(t) / q_f (Table 5's band)"),
    ("q_over_q_f", "q_over_q_f_uncertainty", "this project's volume flux q over q_f"),
)


def csv_rows(summary):
    """(quantity, value, uncertainty, definition) of QUANTITIES in a summary; None: not known."""
    return [(key, summary.get(PREFIX + key),
             summary.get(PREFIX + err) if err else None, what)
            for key, err, what in QUANTITIES]
