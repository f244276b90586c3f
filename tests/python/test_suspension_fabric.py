"""scripts/nearbedlib/suspension_fabric.py: the suspension dashpots' viscosity from a bed's
fabric, against closed forms of a face-centred cubic lattice (12 neighbours at one gap, the cube
axes along x, y, z: 5/4 of the isotropic value in shear xz and 5/8 in pure strain xx - zz,
worked in the test), as tests/liggghts/test_suspension.py checks the fix's shear on the same
lattice; the factor 30 over random directions; and the pair search against pairs set by hand."""
import math

import numpy as np
import pytest

from nearbedlib import suspension_fabric as sf

D = 1e-3


def fcc(cells=(4, 4, 4), gap=0.2):
    """A periodic FCC lattice of diameter D at a gap of `gap` R_eff, as a bed dict."""
    nn = D + gap * D / 4
    a = nn * math.sqrt(2)
    basis = [(0, 0, 0), (0.5, 0.5, 0), (0.5, 0, 0.5), (0, 0.5, 0.5)]
    x = np.array([((i + b[0]) * a, (j + b[1]) * a, (k + b[2]) * a)
                  for i in range(cells[0]) for j in range(cells[1]) for k in range(cells[2])
                  for b in basis])
    n = len(x)
    return {"x": x[:, 0], "y": x[:, 1], "z": x[:, 2], "diameter": np.full(n, D),
            "box": ((0, cells[0] * a), (0, cells[1] * a), (0, cells[2] * a))}


def test_lattice_has_twelve_neighbours_of_one_weight():
    bed = fcc()
    pairs = sf.pairs_within_reach(bed, periodic=(True, True, True))
    assert len(pairs["i"]) == 6 * len(bed["x"])
    np.testing.assert_allclose(pairs["w"], 1 - 0.2 / 0.5)
    np.testing.assert_allclose(np.linalg.norm(pairs["n"], axis=1), 1)


def test_lattice_shear_and_pure_strain_against_the_closed_form(monkeypatch):
    # over the 12 neighbours (+-1,+-1,0), (+-1,0,+-1), (0,+-1,+-1)/sqrt2:
    #   shear xz: n_x^2 n_z^2 = 1/4 for the 4 of (+-1,0,+-1): sum 1, isotropic 12/15 -> 5/4
    #   strain: (n_x^2 - n_z^2)^2/4 = 1/16 for the 8 with one of n_x, n_z zero: sum 1/2;
    #   isotropic <(n_x^2 - n_z^2)^2>/4 = (2/5 - 2/15)/4 = 1/15, 12/15 -> (1/2)/(4/5) = 5/8
    bed = fcc()
    original = sf.pairs_within_reach
    monkeypatch.setattr(sf, "pairs_within_reach",
                        lambda b, reach: original(b, reach, periodic=(True, True, True)))
    rows = sf.slab_viscosities(bed, np.array([-1.0, 1.0]))   # one slab holding all
    assert rows[0]["neighbours"] == pytest.approx(12)
    assert rows[0]["shear"] == pytest.approx(5 / 4, rel=1e-12)
    assert rows[0]["strain"] == pytest.approx(5 / 8, rel=1e-12)


def test_isotropic_gas_carries_the_viscosity():
    # many pairs at random directions (a grain at the origin, its neighbours on a sphere
    # around it, one pair each): the sums approach the isotropic 1 as 1/sqrt(pairs)
    rng = np.random.default_rng(7)
    m = 200000
    n = rng.normal(size=(m, 3))
    n /= np.linalg.norm(n, axis=1)[:, None]
    w = np.ones(m)
    r = np.full(m, D)
    c_over = sf.PAIR_FACTOR * (math.pi / 6 * D ** 3) / np.sum(w * r ** 2)   # c_i, one grain
    shear = 0.5 * c_over * np.sum(r ** 2 * n[:, 0] ** 2 * n[:, 2] ** 2) / (math.pi / 6 * D ** 3)
    assert shear == pytest.approx(1, rel=0.02)


def test_pairs_by_hand():
    # two grains at a gap of 0.25 R_eff (inside the reach: w 0.5) across the periodic x
    # boundary, a third at 0.6 R_eff (outside), a fourth overlapping the first (w 1)
    r_eff = D / 4
    bed = {"x": np.array([0.1e-3, 10e-3 - 0.9e-3 - 0.25 * r_eff, 5e-3, 0.1e-3]),
           "y": np.array([1e-3, 1e-3, 1e-3, 1e-3 + 0.99 * D]),
           "z": np.array([1e-3, 1e-3, 1e-3 + D + 0.6 * r_eff, 1e-3]),
           "diameter": np.full(4, D), "box": ((0, 10e-3), (0, 10e-3), (0, 10e-3))}
    bed["x"][2] = bed["x"][0]
    pairs = sf.pairs_within_reach(bed)
    found = {(int(i), int(j)): w for i, j, w in zip(pairs["i"], pairs["j"], pairs["w"])}
    assert set(found) == {(0, 1), (0, 3)}
    assert found[(0, 1)] == pytest.approx(0.5)
    assert found[(0, 3)] == 1.0


def test_affine_shear_of_the_lattice_carries_five_quarters():
    # the lattice sheared affinely, u_x = gamma_dot z: each slab of one lattice period holds the
    # same grains, so its solid fraction and eta_p are the lattice's, and the dashpots carry
    # 5/4 of eta_p gamma_dot (the lattice's fabric, above) in every slab away from the ends
    bed = fcc(cells=(4, 4, 6))
    a = bed["box"][2][1] / 6
    rate = 3.0
    frame = dict(bed, radius=bed["diameter"] / 2, vx=rate * bed["z"], vy=0 * bed["z"],
                 vz=0 * bed["z"])
    # (periodic along x and y only: the slabs at the ends lack the neighbours beyond them)
    edges = np.arange(0, 6.5) * a - 0.25 * a
    area = bed["box"][0][1] * bed["box"][1][1]
    p = sf.carried_stress([frame], edges, 0.36, area)
    inner = slice(1, 5)
    np.testing.assert_allclose(p["rate"][inner], rate, rtol=1e-12)
    np.testing.assert_allclose(p["sigma"][inner] / p["affine"][inner], 5 / 4, rtol=1e-9)
    # dashpots on the whole dv = gamma_dot r_z x carry sum_j n_z^2 = 8 (1/2) = 4 of the lattice
    # against the isotropic 12/3 = 4: exactly 1
    np.testing.assert_allclose(p["whole"][inner] / p["affine"][inner], 1.0, rtol=1e-9)
