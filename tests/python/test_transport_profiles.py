"""nearbedlib.profiles against geometry and arithmetic done by hand.

Sphere segments: the volume of a cap of height h of a sphere of radius r is pi h^2 (3 r - h) / 3.
A layer of spheres of radius r, one per D^2 (square lattice, D = 2 r), at zc has the solid
fraction phi(z) = pi (r^2 - (z - zc)^2) / D^2; its mean over [zc, zc + dz] is
pi (r^2 - dz^2 / 3) / D^2, and it crosses 0.3 at zc + sqrt(r^2 - 0.3 D^2 / pi) = zc + 0.3931 D
(liggghts_src/nearbed_bed_surface.h).
"""
import math

import numpy as np
import pytest

from nearbedlib import profiles


def cap(r, h):
    return math.pi * h * h * (3 * r - h) / 3


def test_a_sphere_is_split_exactly_between_slabs():
    """r = 0.5 at z = 0.5 over ten slabs of 0.1 from 0: the slabs hold the caps and their
    differences, symmetric about the centre, and add up to the sphere."""
    v = profiles.deposit([0.5], [0.5], [1.0], 0.0, 0.1, 10)
    assert v[0] == pytest.approx(cap(0.5, 0.1), rel=1e-12)
    assert v[1] == pytest.approx(cap(0.5, 0.2) - cap(0.5, 0.1), rel=1e-12)
    assert np.allclose(v, v[::-1], rtol=1e-12)
    assert v.sum() == pytest.approx(4 / 3 * math.pi * 0.125, rel=1e-12)


def test_volume_outside_the_slabs_is_dropped():
    """The sphere's lower half is below z0: what is left is the upper hemisphere; weights
    multiply."""
    v = profiles.deposit([0.0], [0.5], [3.0], 0.0, 0.1, 10)
    assert v.sum() == pytest.approx(3.0 * 2 / 3 * math.pi * 0.125, rel=1e-12)
    assert profiles.deposit([], [], [], 0.0, 0.1, 4).tolist() == [0, 0, 0, 0]


def test_layer_solid_fraction_and_bed_surface():
    d, dz = 1e-3, 1e-5
    xs = (np.arange(4) + 0.5) * d
    x, y = np.meshgrid(xs, xs)
    n = x.size
    z = np.full(n, 0.7 * d)
    r = np.full(n, d / 2)
    nslab = 150
    phi, phi_m, flux = profiles.grain_profiles(z, r, np.full(n, 0.2), np.ones(n, bool),
                                               0.0, dz, nslab, (4 * d) ** 2)
    k = int(round(0.7 * d / dz))            # the slab starting at the centre
    assert phi[k] == pytest.approx(math.pi * ((d / 2) ** 2 - dz ** 2 / 3) / d ** 2, rel=1e-9)
    assert np.array_equal(phi, phi_m)
    assert np.allclose(profiles.mean_velocity(flux, phi_m)[phi_m > 1e-6], 0.2)
    zc = (np.arange(nslab) + 0.5) * dz
    assert profiles.bed_surface(zc, phi) == pytest.approx(0.7 * d + 0.39310 * d, abs=1e-3 * d)
    # the flux adds up to q = n V u / A
    assert flux.sum() * dz == pytest.approx(n * math.pi * d ** 3 / 6 * 0.2 / (4 * d) ** 2)


def test_bed_surface_is_the_highest_crossing():
    zc = np.arange(8.0)
    phi = np.array([0.6, 0.5, 0.1, 0.5, 0.6, 0.4, 0.2, 0.0])
    # crossings going up between centres 1 and 2 and between 5 (0.4) and 6 (0.2); the
    # highest: 5 + (0.4 - 0.3) / (0.4 - 0.2) = 5.5
    assert profiles.bed_surface(zc, phi) == pytest.approx(5.5)
    assert profiles.bed_surface(zc, np.full(8, 0.1)) is None
    assert profiles.bed_surface(zc, np.full(8, 0.5)) == 7.0


def test_mobile_layer_by_hand():
    """u = 1 at and above 4, 0.1 at 3, 0.02 at 2, 0 below; surface at 4.5.  The first centre
    below 4.5 with u < 0.01 is 1 (u = 0); between 2 (0.02) and 1 (0):
    z_m = 2 + (0.02 - 0.01) / 0.02 * (1 - 2) = 1.5, h_m = 3."""
    zc = np.arange(8.0)
    u = np.array([0.0, 0.0, 0.02, 0.1, 1.0, 1.0, np.nan, np.nan])
    assert profiles.mobile_layer(zc, u, 4.5, 0.0) == pytest.approx(3.0)
    # the floor (or the frozen grains) stops it
    assert profiles.mobile_layer(zc, u, 4.5, 2.5) == pytest.approx(2.0)
    # nothing moves downstream at the surface
    assert profiles.mobile_layer(zc, -u, 4.5, 0.0) == 0.0


def test_integral_above_by_hand():
    """Slabs [0, 1, 2, 3] holding 0.6, 0.3, 0.1: above the edges 1.0, 0.4, 0.1, 0 exactly;
    a uniform 0.5 gives 0.5 (3 - z) anywhere (the cubic interpolation is exact)."""
    edges = np.array([0.0, 1.0, 2.0, 3.0])
    values = np.array([0.6, 0.3, 0.1])
    for z, v in ((0.0, 1.0), (1.0, 0.4), (2.0, 0.1), (3.0, 0.0), (-1.0, 1.0)):
        assert profiles.integral_above(edges, values, z) == pytest.approx(v, abs=1e-15)
    assert profiles.integral_above(edges, np.full(3, 0.5), 1.7) == pytest.approx(0.65)


def test_integral_above_a_layer_of_grains_is_its_cap():
    """The volume per area above z of one layer (one sphere per D^2) is the cap above z, where
    the four edges nearest z cut the spheres."""
    d, dz = 1.0, 0.1
    phi = profiles.deposit([0.5], [0.5], [1.0], 0.0, dz, 12) / (d * d * dz)
    edges = dz * np.arange(13)
    for z in (0.25, 0.55, 0.893):
        assert profiles.integral_above(edges, phi, z) == pytest.approx(cap(0.5, 1.0 - z),
                                                                      rel=1e-9)


def test_cell_layers():
    z = np.repeat([0.5, 1.5, 2.5], 2)
    layers, centres, dz = profiles.cell_layers(z[::-1])
    assert layers.shape == (3, 2) and dz == pytest.approx(1.0)
    assert np.allclose(centres, [0.5, 1.5, 2.5])
    with pytest.raises(ValueError) as err:
        profiles.cell_layers(np.append(z, 2.5))
    assert str(err.value) == ("the cell centres are not in horizontal layers of equal size "
                              "(3 heights with 2 to 3 cells)")
    with pytest.raises(ValueError) as err:
        profiles.cell_layers(np.array([0.5, 1.5, 3.5]))
    assert str(err.value) == "the layers are not evenly spaced (dz from 1 to 2)"


def test_fluid_shear_stress_by_hand():
    """Three layers of dz = 0.5 (centres 0.25, 0.75, 1.25), u = 1, 3, 4, eps = 0.5, 1, 1,
    rho_f nu = 2:  floor 2 * 0.5 * 1 / 0.25 = 4; faces 2 * 0.75 * 2 / 0.5 = 6 and
    2 * 1 * 1 / 0.5 = 4; free-slip top 0, a lid -2 * 1 * 4 / 0.25 = -32."""
    faces, tau = profiles.fluid_shear_stress([0.25, 0.75, 1.25], 0.5, [1.0, 3.0, 4.0],
                                             [0.5, 1.0, 1.0], 1000.0, 2e-3, lid=False)
    assert np.allclose(faces, [0.0, 0.5, 1.0, 1.5])
    assert np.allclose(tau, [4.0, 6.0, 4.0, 0.0])
    _, tau = profiles.fluid_shear_stress([0.25, 0.75, 1.25], 0.5, [1.0, 3.0, 4.0],
                                         [0.5, 1.0, 1.0], 1000.0, 2e-3, lid=True)
    assert tau[-1] == pytest.approx(-32.0)


@pytest.mark.parametrize("lid", [True, False])
def test_flow_origin_of_a_poiseuille_profile(lid):
    """A laminar clear-fluid profile that vanishes at z_0 = 0.4 below a bed surface at 1.0:
    u = (z - z_0)(z_top - z) under a no-slip lid at z_top = 11, u = (z - z_0)(2 z_s - z_0 - z)
    under a free-slip top at z_s = 11; the layers in and below the bed (eps < 0.99) carry a
    porous flow that the fit must leave out. The root is found to round-off, and the other
    top's fit does not find it (the top's condition matters)."""
    z = np.arange(0.25, 11, 0.5)
    z0, top = 0.4, 11.0
    u = (z - z0) * (top - z) if lid else (z - z0) * (2 * top - z0 - z)
    eps = np.where(z > 1.5, 1.0, 0.45)
    u = np.where(eps < 0.99, 1e-3 * u.max(), u)     # seepage in the bed
    assert profiles.flow_origin(z, u, eps, top, lid) == pytest.approx(z0, abs=1e-10)
    other = profiles.flow_origin(z, u, eps, top, not lid)
    assert other is None or abs(other - z0) > 0.1


def test_flow_origin_needs_three_clear_layers_and_a_driven_profile():
    z = np.array([0.5, 1.5, 2.5, 3.5])
    for lid in (True, False):
        assert profiles.flow_origin(z, [0, 1, 2, 3], [0.5, 0.5, 1, 1], 4.0, lid) is None
        assert profiles.flow_origin(z, [0, 0, 0, 0], [1, 1, 1, 1], 4.0, lid) is None
        assert profiles.flow_origin(z, [-1, -2, -2, -1], [1, 1, 1, 1], 4.0, lid) is None
