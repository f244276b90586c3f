"""The viscosity that fix nearbed/lubrication's suspension dashpots give a bed, from its fabric.

The fix (liggghts_src/nearbed_suspension_law.h) puts c_ij = w_ij (c_i + c_j)/2 between the
grains within a gap of `reach` R_eff, c_i = 30 eta_p V_i / (phi sum_j w_ij r_ij^2), so that an
isotropic arrangement sheared at gamma_dot carries eta_p gamma_dot. A real bed is not isotropic;
summed pair by pair over a slab (pairs by their midpoint, grains by their centre), with phi and
eta_p uniform, its stress over eta_p gamma_dot is

    shear xz:           sum c_ij r^2 n_x^2 n_z^2 / sum V_i          (u_x = gamma_dot z)
    pure strain xx-zz:  sum c_ij r^2 (n_x^2 - n_z^2)^2 / 4 / sum V_i  (u = (x, 0, -z) gamma_dot/2)

with c_i over eta_p/phi (both 1 for an isotropic arrangement; 5/4 and 5/8 for a face-centred
cubic lattice with its cube axes along x, y, z: tests/python/test_suspension_fabric.py).
`nearbed bed DATA --suspension-fabric` prints them.

In a run the grains do not shear affinely: `nearbed suspension-stress CASE` sums the dashpots'
forces on the dumped velocities, sigma_xz = -(1/V) sum F_x r_z slab by slab, against the
affine eta_p du_p/dz (carried_stress).
"""
import numpy as np

from .bed import solid_fraction_profile

DEFAULT_REACH = 0.5     # the fix's default, a gap over R_eff
PAIR_FACTOR = 30.0      # nearbed_suspension_law.h kIsotropicPairFactor
WHOLE_FACTOR = 6.0      # dashpots whole: nearbed_suspension_law.h kIsotropicWholeFactor


def pairs_within_reach(bed, reach=DEFAULT_REACH, periodic=(True, True, False), block=512):
    """(i, j, w, r, n) of every pair i < j with a gap below reach R_eff (overlaps included),
    n the unit vector from j to i, the minimum image along the periodic directions."""
    x = np.column_stack([bed["x"], bed["y"], bed["z"]])
    radius = 0.5 * np.asarray(bed["diameter"], dtype=float)
    lengths = np.array([hi - lo for lo, hi in bed["box"]])
    wrap = np.array(periodic, dtype=bool)
    out = {k: [] for k in ("i", "j", "w", "r", "n")}
    for start in range(0, len(x), block):
        rows = np.arange(start, min(start + block, len(x)))
        dx = x[rows, None, :] - x[None, :, :]
        dx[..., wrap] -= lengths[wrap] * np.round(dx[..., wrap] / lengths[wrap])
        r = np.linalg.norm(dx, axis=2)
        radsum = radius[rows, None] + radius[None, :]
        r_eff = radius[rows, None] * radius[None, :] / radsum
        gap = r - radsum
        ii, jj = np.nonzero((gap < reach * r_eff) & (np.arange(len(x))[None, :] > rows[:, None]))
        g, re_ = gap[ii, jj], r_eff[ii, jj]
        out["i"].append(rows[ii])
        out["j"].append(jj)
        out["w"].append(np.where(g <= 0, 1.0, 1.0 - g / (reach * re_)))
        out["r"].append(r[ii, jj])
        out["n"].append(dx[ii, jj] / r[ii, jj, None])
    return {k: np.concatenate(v) if v else np.zeros((0, 3) if k == "n" else 0)
            for k, v in out.items()}


def pair_damping(bed, pairs, eta_p=1.0, phi=1.0, factor=PAIR_FACTOR):
    """The pairs' c_ij as the fix makes them, w (c_i + c_j)/2 with c_i = factor eta_p V /
    (phi sum_j w r^2) (eta_p and phi per grain or uniform; 30 for dashpots on the normal
    relative velocity, 6 on the whole); with the defaults, c_ij over eta_p/phi."""
    n = len(bed["x"])
    weighted = np.zeros(n)
    wr2 = pairs["w"] * pairs["r"] ** 2
    np.add.at(weighted, pairs["i"], wr2)
    np.add.at(weighted, pairs["j"], wr2)
    volume = np.pi / 6 * np.asarray(bed["diameter"], dtype=float) ** 3
    eta_p = np.broadcast_to(np.asarray(eta_p, dtype=float), (n,))
    phi = np.broadcast_to(np.asarray(phi, dtype=float), (n,))
    ok = (weighted > 0) & (eta_p > 0) & (phi > 0)
    c = np.where(ok, factor * eta_p * volume / np.where(ok, phi * weighted, 1.0), 0.0)
    return pairs["w"] * 0.5 * (c[pairs["i"]] + c[pairs["j"]])


def slab_viscosities(bed, edges, reach=DEFAULT_REACH):
    """Rows for each slab [edges[k], edges[k+1]) in z: grains, pairs, neighbours per grain and
    the shear (xz) and pure-strain (xx - zz) viscosities over eta_p (1 when isotropic)."""
    pairs = pairs_within_reach(bed, reach)
    c = pair_damping(bed, pairs)
    z = np.asarray(bed["z"], dtype=float)
    mid = 0.5 * (z[pairs["i"]] + z[pairs["j"]])
    volume = np.pi / 6 * np.asarray(bed["diameter"], dtype=float) ** 3
    nx, nz = pairs["n"][:, 0], pairs["n"][:, 2]
    shear = c * pairs["r"] ** 2 * nx ** 2 * nz ** 2
    strain = c * pairs["r"] ** 2 * (nx ** 2 - nz ** 2) ** 2 / 4
    rows = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        grains = (z >= lo) & (z < hi)
        inside = (mid >= lo) & (mid < hi)
        v = volume[grains].sum()
        rows.append({"z_lo": lo, "z_hi": hi, "grains": int(grains.sum()),
                     "pairs": int(inside.sum()),
                     "neighbours": 2 * inside.sum() / max(grains.sum(), 1),
                     "shear": shear[inside].sum() / v if v > 0 else float("nan"),
                     "strain": strain[inside].sum() / v if v > 0 else float("nan")})
    return rows


def report(rows, diameter):
    lines = [f"  suspension dashpots (fix nearbed/lubrication suspension, reach "
             f"{DEFAULT_REACH} R_eff): the bed's viscosity over eta_p, pair by pair "
             "(1 when isotropic)",
             "    z/D          grains  pairs  neighbours  shear xz  pure strain xx-zz"]
    for r in rows:
        lines.append(f"    {r['z_lo'] / diameter:5.2f}-{r['z_hi'] / diameter:5.2f}  "
                     f"{r['grains']:6d} {r['pairs']:6d}  {r['neighbours']:10.2f}  "
                     f"{r['shear']:8.3f}  {r['strain']:8.3f}")
    return "\n".join(lines)


# --------------------------------------------------------------------------------------------
# the stress the dashpots carried in a run: from the grains' dumped velocities

def pair_viscosity(eta_f, phi, max_packing=0.585, cap=0.95):
    """eta_p of nearbed_suspension_law.h, elementwise."""
    phi = np.asarray(phi, dtype=float)
    x = np.minimum(phi / max_packing, cap)
    return np.where(phi > 0, eta_f * 2.5 * phi * x / (1.0 - x), 0.0)


def carried_stress(frames, edges, eta_f, area, reach=DEFAULT_REACH, max_packing=0.585,
                   cap=0.95):
    """Slab means over `frames` (dicts with x, y, z, vx, vy, vz, radius, and box) of the solid
    fraction (exact sphere segments), u_p, the dashpots' shear stress sigma_xz = -(1/V) sum over
    the pairs with their midpoint in the slab of F_x r_z (F = -c_ij (dv . n) n on the grain i,
    r = x_i - x_j), and the affine estimate eta_p(phi) du_p/dz. Each grain takes the solid
    fraction of its slab (the fix takes the coupling's void fraction at the grain). Beside it,
    `whole`: what dashpots on the whole relative velocity (dashpots whole: F = -c' dv, c' = c
    6/30 for the same isotropic viscosity, <n_z^2> = 1/3) carry on the same velocities."""
    nb = len(edges) - 1
    width = np.diff(edges)
    centres = 0.5 * (edges[1:] + edges[:-1])
    sums = {k: np.zeros(nb) for k in ("phi", "u", "sigma", "whole")}
    for f in frames:
        radius = np.asarray(f["radius"], dtype=float)
        b = {"x": f["x"], "y": f["y"], "z": f["z"], "diameter": 2 * radius, "box": f["box"]}
        phi = solid_fraction_profile(f["z"], radius, area, edges)
        slab = np.clip(np.digitize(f["z"], edges) - 1, 0, nb - 1)
        pairs = pairs_within_reach(b, reach)
        c = pair_damping(b, pairs, pair_viscosity(eta_f, phi[slab], max_packing, cap),
                         phi[slab])
        i, j, n = pairs["i"], pairs["j"], pairs["n"]
        dv = np.column_stack([f[k][i] - f[k][j] for k in ("vx", "vy", "vz")])
        force_x = -c * np.sum(dv * n, axis=1) * n[:, 0]
        mid = np.clip(np.digitize(0.5 * (f["z"][i] + f["z"][j]), edges) - 1, 0, nb - 1)
        sigma, whole = np.zeros(nb), np.zeros(nb)
        np.add.at(sigma, mid, -force_x * pairs["r"] * n[:, 2])
        np.add.at(whole, mid, c * (WHOLE_FACTOR / PAIR_FACTOR) * dv[:, 0] * pairs["r"] * n[:, 2])
        u, count = np.zeros(nb), np.zeros(nb)
        np.add.at(u, slab, f["vx"])
        np.add.at(count, slab, 1)
        sums["phi"] += phi
        sums["u"] += np.where(count > 0, u / np.maximum(count, 1), 0.0)
        sums["sigma"] += sigma / (area * width)
        sums["whole"] += whole / (area * width)
    k = max(len(frames), 1)
    phi, u, sigma, whole = (sums[q] / k for q in ("phi", "u", "sigma", "whole"))
    rate = np.gradient(u, centres) if nb > 1 else np.zeros(nb)
    affine = pair_viscosity(eta_f, phi, max_packing, cap) * rate
    return {"z": centres, "phi": phi, "u_p": u, "rate": rate, "sigma": sigma, "affine": affine,
            "whole": whole}


def stress_report(profile, diameter, dense=0.4, moving=0.01, whole=False):
    """The table of carried_stress and the ratios summed over the dense sheared slabs (phi >=
    `dense`, u_p >= `moving` of its largest there); `whole`: the run's dashpots were on the
    whole relative velocity."""
    run = "whole" if whole else "normal"
    lines = [f"  suspension dashpots (the run's: dashpots {run}): the shear stress that dashpots on "
             "the normal and on the whole relative velocity carry on its grains' velocities, "
             "against eta_p du_p/dz (affine)",
             "    z/D     phi     u_p [m/s]   du_p/dz [1/s]  sigma_n [Pa] eta_p du_p/dz [Pa]  "
             "normal   whole"]
    p = profile
    for k in range(len(p["z"])):
        if p["phi"][k] < 0.05:
            continue
        ratio = p["sigma"][k] / p["affine"][k] if p["affine"][k] != 0 else float("nan")
        whole = p["whole"][k] / p["affine"][k] if p["affine"][k] != 0 else float("nan")
        lines.append(f"    {p['z'][k] / diameter:6.2f}  {p['phi'][k]:.3f}  {p['u_p'][k]:10.3e}  "
                     f"{p['rate'][k]:12.4g}  {p['sigma'][k]:10.3e}  {p['affine'][k]:12.3e}  "
                     f"{ratio:6.2f}  {whole:8.2f}")
    dense_moving = (p["phi"] >= dense) & (p["u_p"] >= moving * np.max(
        np.where(p["phi"] >= dense, p["u_p"], 0.0)))
    if np.any(dense_moving) and np.sum(p["affine"][dense_moving]) != 0:
        affine = np.sum(p["affine"][dense_moving])
        lines.append(f"  over the {int(dense_moving.sum())} sheared slabs with phi >= {dense}: "
                     f"sigma / (eta_p du_p/dz) = {np.sum(p['sigma'][dense_moving]) / affine:.3f} "
                     f"on the normal relative velocity, "
                     f"{np.sum(p['whole'][dense_moving]) / affine:.3f} on the whole")
    return "\n".join(lines)
