"""The viscosity that fix nearbed/lubrication's suspension dashpots give a bed, from its fabric.

The fix (liggghts_src/nearbed_suspension_law.h) puts c_ij = w_ij (c_i + c_j)/2 between the
grains within a gap of `reach` R_eff, c_i = 30 eta_p V_i / (phi sum_j w_ij r_ij^2), so that an
isotropic arrangement sheared at gamma_dot carries eta_p gamma_dot. A real bed is not isotropic;
summed pair by pair over a slab (pairs by their midpoint, grains by their centre), with phi and
eta_p uniform, its stress over eta_p gamma_dot is

    shear xz:           sum c_ij r^2 n_x^2 n_z^2 / sum V_i          (u_x = gamma_dot z)
    pure strain xx-zz:  sum c_ij r^2 (n_x^2 - n_z^2)^2 / 4 / sum V_i  (u = (x, 0, -z) gamma_dot/2)

with c_i over eta_p/phi (both 1 for an isotropic arrangement; 5/4 and 5/8 for a face-centred
cubic lattice with its cube axes along x, y, z: tests/python/test_suspension_fabric.py). `nearbed bed DATA --suspension-fabric` prints them.
"""
import numpy as np

DEFAULT_REACH = 0.5     # the fix's default, a gap over R_eff
PAIR_FACTOR = 30.0      # nearbed_suspension_law.h kIsotropicPairFactor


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


def pair_damping(bed, pairs):
    """c_ij over eta_p/phi (uniform): w (c_i + c_j)/2, c_i = 30 V_i / sum_j w r^2."""
    n = len(bed["x"])
    weighted = np.zeros(n)
    wr2 = pairs["w"] * pairs["r"] ** 2
    np.add.at(weighted, pairs["i"], wr2)
    np.add.at(weighted, pairs["j"], wr2)
    volume = np.pi / 6 * np.asarray(bed["diameter"], dtype=float) ** 3
    c = np.where(weighted > 0, PAIR_FACTOR * volume / np.where(weighted > 0, weighted, 1.0), 0.0)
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
