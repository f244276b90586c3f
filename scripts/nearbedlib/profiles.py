"""Horizontally averaged profiles of a bedload case against the height z (docs/transport.md).

Grains.  The box is cut into horizontal slabs [z0 + k dz, z0 + (k+1) dz]; each sphere's volume
is split exactly between the slabs it crosses (the spherical segments, as the fix's `bed
particles` does in each column, liggghts_src/nearbed_bed_surface.h), so that

    phi(z_k)    = sum_p V_p,k / (Lx Ly dz)              solid fraction
    flux(z_k)   = sum_p V_p,k u_p,x / (Lx Ly dz)        solid flux, sum_k flux_k dz = q
    u_p(z_k)    = flux(z_k) / phi(z_k)                  mean grain velocity (volume weighted)

Bed surface: the highest z where phi crosses the threshold (0.3, the fix's default) going up,
by linear interpolation between slab centres, as the fix does per column.

Mobile layer: the grains below the bed surface whose mean velocity is at least 1 % of that at
the surface (the definition of Biegert, Vowinckel & Meiburg 2017, J. Comput. Phys. 340, 105,
sec. 6.1): h_m = z_b - z_m, z_m the first height below z_b where u_p falls below
0.01 u_p(z_b).

Fluid.  The mesh is a uniform box whose cells lie in horizontal layers; the layer means of the
interstitial velocity u and of the void fraction eps are the profiles.  The fluid shear stress
of the volume-averaged equations (the eps nu grad U stress of nearbedFoam's model A) of the
mean profile is, on the face between layers k and k+1 (the solver's own discretisation),

    tau_k+1/2 = rho_f nu eps_k+1/2 (u_k+1 - u_k) / dz,   eps_k+1/2 = (eps_k + eps_k+1) / 2,

on the floor (no-slip wall) rho_f nu eps_1 u_1 / (dz/2), on the top 0 (free slip) or
-rho_f nu eps_N u_N / (dz/2) (no-slip lid); tau at the bed surface is interpolated linearly
between the faces.

Flow's origin: where the clear fluid's profile extrapolates to zero velocity. Above the bed the
laminar flow of a uniform drive is a parabola in z (Poiseuille: a no-slip lid or a free-slip
top alike); over a porous bed it vanishes at a level z_0 inside the bed (the slip of the flow
over it), below the bed surface. z_0 is where the least-squares parabola through the layers of
clear fluid (eps >= 0.99, at least 3 of them) that meets the top's condition (no slip under a
lid, no shear under a free-slip top) vanishes.
"""
import math

import numpy as np

BED_SOLID_FRACTION = 0.3    # threshold of the bed surface (the fix's `bed particles` default)
CLEAR_FLUID_VOID_FRACTION = 0.99   # the layers whose profile the flow's origin is fitted to
MOBILE_FRACTION = 0.01      # mobile layer: u_p >= 1 % of u_p at the bed surface


def sphere_volume_below(r, h):
    """Volume of a sphere of radius r below the plane at height h above its centre."""
    h = np.minimum(np.maximum(h, -r), r)
    return math.pi * (r * r * (h + r) - (h * h * h + r * r * r) / 3.0)


def slab_volumes(z, radius, z0, dz, nslab):
    """(slab index, volume) of every piece of every sphere in the slabs k = 0 .. nslab-1 of
    height dz above z0, one row per sphere (pieces outside the slabs have volume 0)."""
    z = np.asarray(z, dtype=float)
    r = np.asarray(radius, dtype=float)[:, None]
    reach = int(math.ceil(2.0 * r.max() / dz)) + 2          # slabs one sphere can touch
    k = np.floor((z - r[:, 0] - z0) / dz).astype(int)[:, None] + np.arange(reach + 1)[None, :]
    below = sphere_volume_below(r, z0 + k * dz - z[:, None])    # volume below each edge
    v = np.diff(below, axis=1)
    k = k[:, :-1]
    v[(k < 0) | (k >= nslab)] = 0.0
    return k.clip(0, nslab - 1), v


def deposit(z, radius, weights, z0, dz, nslab):
    """sum_p w_p V_p,k for the slabs k = 0 .. nslab-1 of height dz above z0 (volume outside
    them is dropped).  z, radius, weights: one value per sphere."""
    if len(z) == 0:
        return np.zeros(nslab)
    k, v = slab_volumes(z, radius, z0, dz, nslab)
    w = v * np.asarray(weights, dtype=float)[:, None]
    return np.bincount(k.ravel(), weights=w.ravel(), minlength=nslab)


def grain_profiles(z, radius, vx, mobile, z0, dz, nslab, area):
    """(phi of all grains, phi of the mobile grains, solid flux of the mobile grains) per slab."""
    vol = area * dz
    k, v = slab_volumes(z, radius, z0, dz, nslab)
    k, vm = k.ravel(), (v * mobile[:, None]).ravel()
    phi = np.bincount(k, weights=v.ravel(), minlength=nslab) / vol
    phi_m = np.bincount(k, weights=vm, minlength=nslab) / vol
    flux = np.bincount(k, weights=vm * np.repeat(vx, v.shape[1]), minlength=nslab) / vol
    return phi, phi_m, flux


def mean_velocity(flux, phi, floor=1e-6):
    """u_p = flux / phi where phi > floor, NaN where there are (almost) no grains."""
    flux = np.asarray(flux, dtype=float)
    phi = np.asarray(phi, dtype=float)
    out = np.full(phi.shape, np.nan)
    ok = phi > floor
    out[ok] = flux[ok] / phi[ok]
    return out


def bed_surface(zc, phi, threshold=BED_SOLID_FRACTION):
    """Highest z where phi crosses threshold going up (from >= to <), linear between the
    centres zc; None when phi never reaches the threshold."""
    phi = np.asarray(phi, dtype=float)
    dense = phi >= threshold
    k = np.nonzero(dense[:-1] & ~dense[1:])[0]
    if len(k) == 0:
        return float(zc[-1]) if dense[-1] else None
    k = k[-1]
    w = (phi[k] - threshold) / (phi[k] - phi[k + 1])
    return float(zc[k] + w * (zc[k + 1] - zc[k]))


def flow_origin(centres, u, eps, z_top, lid, clear=CLEAR_FLUID_VOID_FRACTION):
    """z_0: where the least-squares Poiseuille profile through the layers with eps >= clear
    vanishes, with the top's own condition at z_top: u = a (z - z_0)(z_top - z) under a no-slip
    lid, u = a ((z_top - z_0)^2 - (z_top - z)^2) under a free-slip top (both linear in two
    coefficients). None with fewer than 3 such layers or a profile that is not a flow in +x
    curving as a drive makes it (a > 0)."""
    z, u, eps = (np.asarray(a, dtype=float) for a in (centres, u, eps))
    clear_layers = eps >= clear
    if np.count_nonzero(clear_layers) < 3:
        return None
    zc, uc = z[clear_layers], u[clear_layers]
    depth = z_top - zc
    if lid:
        # u = a z (z_top - z) - (a z_0)(z_top - z)
        basis = np.column_stack([zc * depth, -depth])
    else:
        # u = a (z_top - z_0)^2 - a (z_top - z)^2
        basis = np.column_stack([np.ones_like(zc), -depth * depth])
    (c_first, c_second), *_ = np.linalg.lstsq(basis, uc, rcond=None)
    if lid:
        a, b = c_first, c_second
        if not a > 1e-12 * float(np.max(np.abs(uc))) / float(np.max(depth)) ** 2:
            return None
        return float(b / a)
    a, top_speed = c_second, c_first
    if not (a > 0 and top_speed > 0):
        return None
    return float(z_top - math.sqrt(top_speed / a))


def mobile_layer(zc, u, z_bed, z_min, fraction=MOBILE_FRACTION):
    """Thickness z_bed - z_m of the mobile layer: z_m is the first height below z_bed where the
    grain velocity u (NaN: no grains, taken as 0) falls below fraction * u(z_bed), linear
    between the centres zc; z_min (the floor, or the top of the frozen grains) if it never
    does.  0 when the grains at the surface do not move downstream."""
    zc = np.asarray(zc, dtype=float)
    u = np.nan_to_num(np.asarray(u, dtype=float), nan=0.0)
    u_bed = float(np.interp(z_bed, zc, u))
    if not u_bed > 0.0:
        return 0.0
    limit = fraction * u_bed
    k = int(np.searchsorted(zc, z_bed)) - 1                  # highest centre below z_bed
    upper_z, upper_u = z_bed, u_bed
    while k >= 0 and zc[k] >= z_min:
        if u[k] < limit:
            w = (upper_u - limit) / (upper_u - u[k])
            return float(z_bed - (upper_z + w * (zc[k] - upper_z)))
        upper_z, upper_u = zc[k], u[k]
        k -= 1
    return float(z_bed - z_min)


def integral_above(edges, values, z):
    """Integral from z to the top of a slab profile (values per slab [edges]): exact on the
    edges (the slabs above), between them a cubic through the four nearest edges: exact for
    the caps of a layer of grains (their volume is cubic in z) when those edges cut it."""
    edges = np.asarray(edges, dtype=float)
    above = np.concatenate([np.cumsum((np.asarray(values, dtype=float) * np.diff(edges))[::-1])
                            [::-1], [0.0]])
    if z <= edges[0]:
        return float(above[0])
    if z >= edges[-1]:
        return 0.0
    k = int(np.searchsorted(edges, z))
    near = np.arange(k - 2, k + 2).clip(0, len(edges) - 1)
    near = np.unique(near)
    x = edges[near] - z
    weights = [np.prod([(0.0 - x[j]) / (x[i] - x[j]) for j in range(len(x)) if j != i])
               for i in range(len(x))]
    return float(np.dot(weights, above[near]))


def cell_layers(cz, rel_tol=1e-6):
    """Cells of a layered mesh: (index array (nz, cells per layer), layer centres, dz).

    Raises ValueError unless the cell centres lie in horizontal layers of equal cell count and
    uniform spacing."""
    cz = np.asarray(cz, dtype=float)
    order = np.argsort(cz, kind="stable")
    zs = cz[order]
    span = max(zs[-1] - zs[0], abs(zs[-1]), 1e-300)
    breaks = np.nonzero(np.diff(zs) > rel_tol * span)[0] + 1
    groups = np.split(order, breaks)
    counts = sorted({len(g) for g in groups})
    if len(counts) != 1:
        raise ValueError(f"the cell centres are not in horizontal layers of equal size "
                         f"({len(groups)} heights with {counts[0]} to {counts[-1]} cells)")
    centres = np.array([cz[g].mean() for g in groups])
    if len(centres) < 2:
        raise ValueError("the mesh has a single layer of cells")
    spacing = np.diff(centres)
    if np.ptp(spacing) > 1e-3 * spacing.mean():
        raise ValueError(f"the layers are not evenly spaced (dz from {spacing.min():.6g} to "
                         f"{spacing.max():.6g})")
    return np.array(groups), centres, float(spacing.mean())


def fluid_shear_stress(centres, dz, u, eps, rho_f, nu, lid):
    """(face heights z_0 .. z_N, tau_xz on them) of the layer-mean profiles u, eps; the floor
    is a no-slip wall, the top free-slip or, with lid, a no-slip wall."""
    centres = np.asarray(centres, dtype=float)
    u = np.asarray(u, dtype=float)
    eps = np.asarray(eps, dtype=float)
    mu = rho_f * nu
    faces = np.concatenate([[centres[0] - dz / 2], 0.5 * (centres[1:] + centres[:-1]),
                            [centres[-1] + dz / 2]])
    inner = mu * 0.5 * (eps[1:] + eps[:-1]) * np.diff(u) / dz
    floor = mu * eps[0] * u[0] / (dz / 2)
    top = -mu * eps[-1] * u[-1] / (dz / 2) if lid else 0.0
    return faces, np.concatenate([[floor], inner, [top]])
