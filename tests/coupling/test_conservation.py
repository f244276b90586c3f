"""Conservation of the two-way coupling: over a run the fluid receives exactly minus the drag
impulse the particles received in the DEM (the last step's open part of the implicit split
aside), and the solid volume in the void-fraction field is the particles' volume, every
coupling step, for both void-fraction models and across processor boundaries; with
`interpolation shares` too, where each share of a particle's drag is given at its own cell's
velocity (the particle read the mean of its shares: the moved drag sums to zero only if what it
read, in this rank's cells and in the other's, is what it gave).

Reference: the definitions themselves (momentum and volume balances of the coupling scheme,
docs/coupling.md); checked to round-off, 1e-12 relative.
"""
import math

import numpy as np
import pytest

from nearbedlib import coupled_case as cc

D, RHO_P, NU = 1e-3, 2500.0, 1e-4
BOX = (0.01, 0.005, 0.01)


def positions(seed=3, n=24):
    """Random centres, plus particles astride the x = L/2 processor face, the periodic faces
    and the bed (overlapping it, as a contact does)."""
    rng = np.random.default_rng(seed)
    lx, ly, lz = BOX
    pts = [tuple(p) for p in rng.uniform((0, 0, 0.002), (lx, ly, 0.008), size=(n, 3))]
    pts += [(0.5 * lx + 1e-4, 0.3 * ly, 0.004), (0.5 * lx - 2e-4, 0.7 * ly, 0.006),
            (1e-4, 0.5 * ly, 0.005), (lx - 3e-4, 1e-4, 0.003), (0.3 * lx, 0.5 * ly, 0.00045)]
    return pts


def coupled(tmp_path, name, model, nprocs, cfd=(1, 1, 1), dem="", end=0.02,
            interpolation="cellPoint"):
    pts = positions()
    body = cc.particle_lines(pts, D, RHO_P)
    body += "\ndump d all custom 100 dump.particles id x y z vx vy vz\ndump_modify d sort id"
    body += '\ndump_modify d format "%d %.17g %.17g %.17g %.17g %.17g %.17g"'
    if dem:
        body = dem + "\n" + body
    coupling = {"voidFraction": model, "interpolation": interpolation}
    if dem:
        coupling["demProcessors"] = "script"
    case = cc.make_case(tmp_path / name, box=BOX, cells=(4, 2, 4), nu=NU, end=end,
                        dem_body=body, coupling=coupling, decompose=cfd)
    if dem:   # the processors command goes before the box
        path = tmp_path / name / "DEM" / "in.coupled"
        text = path.read_text().replace(dem + "\n", "")
        path.write_text(text.replace("region box", dem + "\nregion box"))
    cc.run(case, np_=nprocs)
    return case, len(pts)


@pytest.mark.parametrize("model,nprocs,interpolation",
                         [("centre", 1, "cellPoint"), ("divided", 1, "cellPoint"),
                          ("divided", 2, "cellPoint"), ("divided", 1, "shares"),
                          ("divided", 2, "shares")])
def test_momentum_and_volume_balance(tmp_path, model, nprocs, interpolation):
    case, n = coupled(tmp_path, f"{model}{nprocs}{interpolation}", model, nprocs,
                      cfd=(nprocs, 1, 1), interpolation=interpolation)
    rec = cc.read_record(case)
    impulse, fluid, open_ = cc.momentum_vectors(rec)
    scale = np.abs(impulse).max()
    assert scale > 0
    # every step: fluid = -impulse + open part, to round-off
    closure = np.abs(fluid + impulse - open_).max() / scale
    print(f"{model} {interpolation} np {nprocs}: momentum closes to {closure:.2e}, open part "
          f"{np.abs(open_[-1]).max() / scale:.2e} of the impulse, volume error "
          f"{rec['volume_error'].max():.2e}")
    assert closure < 1e-12
    assert np.all(rec["particles"] == n)
    assert rec["volume_error"].max() < 1e-12

    # the written field holds the particles' volume
    nc = 4 * 2 * 4
    cell = BOX[0] * BOX[1] * BOX[2] / nc
    eps = cc.internal_field(case, "0.02", "voidfraction")
    assert eps.size == nc
    solid = np.sum((1 - eps) * cell)
    assert abs(solid - n * math.pi / 6 * D ** 3) < 1e-12 * solid
    assert eps.min() < 1      # the particles are there


@pytest.mark.parametrize("interpolation", ["cellPoint", "shares"])
def test_decompositions_agree(tmp_path, interpolation):
    """np 1; np 2 with the DEM's sub-domains the CFD's (x split); np 2 with the CFD split across
    the depth and the DEM along y: the particles end where the serial run puts them (round-off
    grows through the coupled steps; the bound is 1e-12 of the distance they moved). With
    shares, the particles astride the processor faces read their parts on the other rank."""
    run = dict(interpolation=interpolation)
    ref, _ = coupled(tmp_path, "np1", "divided", 1, **run)
    same, _ = coupled(tmp_path, "np2x", "divided", 2, cfd=(2, 1, 1), **run)
    other, _ = coupled(tmp_path, "np2zy", "divided", 2, cfd=(1, 1, 2), dem="processors 1 2 1",
                       **run)
    _, a = cc.last_frame(ref)
    moved = np.abs(a["z"] - np.array([p[2] for p in positions()])).max()
    assert moved > 1e-5
    for case in (same, other):
        _, b = cc.last_frame(case)
        for col in ("x", "y", "z"):
            assert np.abs(a[col] - b[col]).max() < 1e-12 * moved, (case, col)
        for col in ("vx", "vy", "vz"):
            assert np.abs(a[col] - b[col]).max() < 1e-10 * np.abs(a["vz"]).max(), (case, col)


def test_a_rank_without_particles(tmp_path):
    """One sphere on 2 ranks: the rank whose half holds none takes part in every exchange with
    nothing to send, and the balances hold."""
    body = cc.particle_lines([(0.0021, 0.0023, 0.006)], D, RHO_P)
    case = cc.make_case(tmp_path / "one", box=BOX, cells=(4, 2, 4), nu=NU, end=0.01,
                        dem_body=body, decompose=(2, 1, 1))
    cc.run(case, np_=2)
    rec = cc.read_record(case)
    assert np.all(rec["particles"] == 1)
    assert rec["particles_min"].max() == 0 and rec["particles_max"].min() == 1
    impulse, fluid, open_ = cc.momentum_vectors(rec)
    assert np.abs(fluid + impulse - open_).max() < 1e-12 * np.abs(impulse).max()
