"""nearbedlib/study_pressure_force.py: the pressure's force on the solid of a periodic block,
against the discrete sum in closed form. With p = sin(k x) and eps = a + b cos(k x) on nx cells
of dx along x (k = 2 pi / Lx), the central difference of p is cos(k x) sin(k dx) / dx, and
sum_i cos^2(k x_i) = nx / 2 (the cos term of a alone sums to zero), so
sum(eps dp/dx V) = b (nx / 2) (sin(k dx) / dx) V ny nz."""
import math

import numpy as np
import pytest

from nearbedlib import study_pressure_force as spf


def test_pressure_force_of_a_sine():
    nx, ny, nz = 16, 3, 5
    lx, ly, h, rho_f = 0.016, 0.008, 0.017, 1000.0
    a, b = 0.5, 0.3
    dx, k = lx / nx, 2 * math.pi / lx
    x = (np.arange(nx) + 0.5) * dx
    p = np.tile(np.sin(k * x), ny * nz)          # x fastest, as blockMesh numbers the cells
    eps = np.tile(a + b * np.cos(k * x), ny * nz)
    volume = dx * ly / ny * h / nz
    expected = rho_f * b * nx / 2 * math.sin(k * dx) / dx * volume * ny * nz / (lx * ly)
    got = spf.pressure_force_per_area(p, eps, (nx, ny, nz), (lx, ly, h), rho_f)
    assert got == pytest.approx(expected, rel=1e-12)
    # uniform solid: no net force from a periodic pressure (the central differences telescope)
    assert spf.pressure_force_per_area(p, np.full_like(p, 0.4), (nx, ny, nz), (lx, ly, h),
                                       rho_f) == pytest.approx(0.0, abs=1e-12 * abs(expected))
    with pytest.raises(ValueError):
        spf.pressure_force_per_area(p, eps, (nx, ny, nz + 1), (lx, ly, h), rho_f)
