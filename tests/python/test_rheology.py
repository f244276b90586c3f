"""The grains' rheology against Boyer, Guazzelli & Pouliquen (2011, Phys. Rev. Lett. 107,
188301) (scripts/nearbedlib/rheology.py): the laws' limits, the stresses of the momentum balance
against hand integrals, a bed whose every slab shears as the laws say read back as such, and
`nearbed transport` on the synthetic coupled case (tests/python/synthetic_bedload.py)."""
import json
import math
import subprocess
import sys

import numpy as np
import pytest

import synthetic_bedload as sb
from nearbedlib import environment
from nearbedlib import rheology

NEARBED = [sys.executable, str(environment.REPO / "scripts" / "nearbed")]


def test_boyer_laws_limits():
    """Boyer et al. (2011), eq. 3, 4: mu -> mu_1 and phi -> phi_m as J -> 0; at J = I_0 the
    contacts' part is halfway between mu_1 and mu_2; at large J mu/J -> 1 (the fluid's own
    viscosity: tau = eta_f gamma_dot)."""
    c = rheology.BOYER_2011
    assert rheology.boyer_friction(1e-14) == pytest.approx(c["mu_1"], abs=1e-6)
    assert rheology.boyer_solid_fraction(0.0) == c["phi_m"]
    at_i0 = rheology.boyer_friction(c["I_0"]) - c["I_0"] - 2.5 * c["phi_m"] * math.sqrt(c["I_0"])
    assert at_i0 == pytest.approx(0.5 * (c["mu_1"] + c["mu_2"]), rel=1e-12)
    assert rheology.boyer_friction(1e8) / 1e8 == pytest.approx(1.0, rel=1e-3)
    assert rheology.boyer_solid_fraction(1.0) == pytest.approx(c["phi_m"] / 2, rel=1e-12)
    J = np.logspace(-6, 2, 50)
    assert np.all(np.diff(rheology.boyer_friction(J)) > 0)


def test_particle_pressure_of_a_uniform_layer():
    """phi = 0.5 below 0.6 m, none above: P(z) = (rho_p - rho_f) g 0.5 (0.6 - z) at the slab
    centres (the buoyant weight above), exactly."""
    edges = np.linspace(0.0, 1.0, 101)
    zc = 0.5 * (edges[1:] + edges[:-1])
    phi = np.where(zc < 0.6, 0.5, 0.0)
    p = rheology.particle_pressure(edges, phi, 2500.0, 1000.0, 9.81)
    expected = np.maximum(1500.0 * 9.81 * 0.5 * (0.6 - zc), 0.0)
    assert np.allclose(p, expected, rtol=0, atol=1e-9)


def _boyer_bed(scale=1.0, law=rheology.boyer_friction):
    """A bed of uniform phi = 0.55 below z_s = 5 mm whose shear rate is the one of the law at
    every height (law(J) = tau / P solved for J; Boyer et al.'s mu(J) by default), times scale,
    and its velocity the integral of that from rest at z = 1 mm: (edges, phi, u_p) and the drive
    (rho_p, rho_f, nu, g, f, z_top, tau_lid)."""
    rho_p, rho_f, nu, g, f, z_top, tau_lid = 2100.0, 1000.0, 2e-4, 9.81, 0.5, 0.02, 1.0
    edges = np.linspace(0.0, 0.006, 601)
    zc = 0.5 * (edges[1:] + edges[:-1])
    phi = np.where(zc < 0.005, 0.55, 0.0)
    pressure = rheology.particle_pressure(edges, phi, rho_p, rho_f, g)
    tau = rheology.mixture_shear_stress(zc, rho_f, f, z_top, tau_lid)
    shear = np.zeros_like(zc)
    for k in np.nonzero((zc > 0.001) & (phi > 0))[0]:
        target = tau[k] / pressure[k]
        lo, hi = 1e-12, 1e6
        if law(lo) >= target:
            continue                                    # below mu_1: at rest
        for _ in range(200):                            # bisection in log J
            mid = math.sqrt(lo * hi)
            lo, hi = (mid, hi) if law(mid) < target else (lo, mid)
        shear[k] = scale * lo * pressure[k] / (rho_f * nu)
    u_p = np.concatenate([[0.0], np.cumsum(0.5 * (shear[1:] + shear[:-1]) * np.diff(zc))])
    u_p[phi == 0] = np.nan
    return edges, phi, u_p, (rho_p, rho_f, nu, g, f, z_top, tau_lid)


def test_a_bed_that_follows_the_laws_is_read_as_such():
    """The bed of _boyer_bed: mu / mu(J) = 1 in every slab of the compared layer to the
    second-order error of the differences (slabs of 10 um); phi / phi(J) is the bed's 0.55
    over the laws' phi at each J."""
    edges, phi, u_p, drive = _boyer_bed()
    prof = rheology.profile(edges, phi, u_p, *drive)
    z_bed, h_mobile = 0.0049, 0.003
    layer = rheology.compared_layer(prof, z_bed, h_mobile)
    assert layer.sum() == 300
    assert np.allclose(prof["mu"][layer] / prof["mu_boyer"][layer], 1.0, rtol=0, atol=2e-3)
    s = rheology.summary(prof, z_bed, h_mobile)
    assert s["rheology_slabs"] == 300
    assert s["rheology_mu_over_boyer"] == pytest.approx(1.0, abs=1e-3)
    J = prof["J"][layer]
    assert s["rheology_J_min"] == J.min() and s["rheology_J_max"] == J.max()
    assert s["rheology_phi_over_boyer"] == pytest.approx(
        np.mean(0.55 / rheology.boyer_solid_fraction(J)), rel=1e-12)


def test_a_bed_that_shears_too_easily_is_read_below_the_laws():
    """The same bed shearing twice as fast under the same stresses: at its J the laws ask for
    more stress, mu / mu(J) < 1 in every slab (mu(J) grows with J)."""
    edges, phi, u_p, drive = _boyer_bed(scale=2.0)
    prof = rheology.profile(edges, phi, u_p, *drive)
    layer = rheology.compared_layer(prof, 0.0049, 0.003)
    assert np.all(prof["mu"][layer] / prof["mu_boyer"][layer] < 0.995)
    assert rheology.summary(prof, 0.0049, 0.003)["rheology_mu_over_boyer"] < 0.95


def test_the_suspension_part_is_an_effective_viscosity():
    """Boyer et al. (2011): with phi = phi(J), the hydrodynamic part J + (5/2) phi_m J^(1/2) of
    mu(J) is eta_s gamma_dot / P with eta_s = eta_f (1 + (5/2) phi (1 - phi/phi_m)^-1), the
    suspension's viscosity; the parts add up to mu(J)."""
    c = rheology.BOYER_2011
    J = np.logspace(-5, 1, 40)
    phi = rheology.boyer_solid_fraction(J)
    relative_viscosity = 1 + 2.5 * phi / (1 - phi / c["phi_m"])
    assert np.allclose(J + rheology.boyer_suspension_friction(J), relative_viscosity * J,
                       rtol=1e-12, atol=0)
    assert np.allclose(rheology.boyer_contact_friction(J) + J
                       + rheology.boyer_suspension_friction(J), rheology.boyer_friction(J),
                       rtol=1e-14, atol=0)


def test_a_bed_without_the_suspensions_stress_is_read_as_such():
    """A bed whose grains carry Boyer et al.'s contacts' part and the fluid's own stress,
    mu_c(J) + J, but not the suspension's (5/2) phi_m J^(1/2): against mu_c(J) + J it reads 1,
    against mu(J) the mean of (mu_c + J)/mu(J) over its slabs, and the suspension's share is
    the mean of (5/2) phi_m J^(1/2)/mu(J): the two shares add up to 1."""
    law = rheology.boyer_friction_without_suspension
    edges, phi, u_p, drive = _boyer_bed(law=law)
    prof = rheology.profile(edges, phi, u_p, *drive)
    layer = rheology.compared_layer(prof, 0.0049, 0.003)
    s = rheology.summary(prof, 0.0049, 0.003)
    J = prof["J"][layer]
    assert s["rheology_mu_over_boyer_contacts"] == pytest.approx(1.0, abs=1e-3)
    assert s["rheology_mu_over_boyer"] == pytest.approx(
        np.mean(law(J) / rheology.boyer_friction(J)), abs=1e-3)
    assert s["rheology_mu_over_boyer"] < 0.9
    assert s["rheology_suspension_share"] == pytest.approx(
        np.mean(rheology.boyer_suspension_friction(J) / rheology.boyer_friction(J)), rel=1e-12)
    assert s["rheology_mu_over_boyer"] + s["rheology_suspension_share"] == pytest.approx(
        1.0, abs=1e-3)


def test_no_compared_layer():
    """A bed at rest has no J: the summary says so (None), not 0 or NaN."""
    edges = np.linspace(0.0, 0.01, 101)
    phi = np.full(100, 0.6)
    prof = rheology.profile(edges, phi, np.zeros(100), 2500.0, 1000.0, 1e-4, 9.81, 0.1,
                            0.02, 0.0)
    s = rheology.summary(prof, 0.009, 0.002)
    assert s["rheology_slabs"] == 0 and s["rheology_mu_over_boyer"] is None
    assert s["rheology_mu_over_boyer_contacts"] is None and s["rheology_suspension_share"] is None


def test_transport_writes_the_rheology(tmp_path):
    """`nearbed transport` on the synthetic case (a pressure gradient's drive f, free-slip top):
    each slab's P is the lattice's buoyant weight above its centre and tau = rho_f f (H - z),
    in transport.json and transport_rheology.csv, with the printed line and the plot.  The
    lattice's layers move as blocks (u_top over U2 over rest): they shear only where they
    touch, in slabs whose solid fraction is below 0.4, so nothing is compared with the laws
    (and the layers' equal velocities' round-off is no shear)."""
    case = tmp_path / "bedload"
    sb.make_case(case)
    proc = subprocess.run(NEARBED + ["transport", str(case)], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    s = json.loads((case / "transport.json").read_text())
    prof = s["profiles"]["rheology"]
    z = np.array(prof["z_m"])
    phi = np.array(s["profiles"]["grains"]["phi"])
    dz = z[1] - z[0]
    w = (sb.RHO_P - sb.RHO_F) * sb.G * phi * dz
    k = int(np.argmin(abs(z - 2.05 * sb.D)))
    assert prof["P_Pa"][k] == pytest.approx(w[k + 1:].sum() + 0.5 * w[k], rel=1e-9)
    assert prof["tau_Pa"][k] == pytest.approx(sb.RHO_F * sb.F_DRIVE * (sb.H - z[k]), rel=1e-9)
    assert prof["mu"][k] == pytest.approx(prof["tau_Pa"][k] / prof["P_Pa"][k], rel=1e-12)
    rows = (case / "transport_rheology.csv").read_text().splitlines()
    assert rows[0].split(",") == list(prof)
    assert len(rows) == len(z) + 1
    assert s["rheology_mu_over_boyer"] is None and s["rheology_slabs"] == 0
    assert ("  rheology         no slab of the mobile layer with solid fraction >= 0.4 shears"
            in proc.stdout)
    inside = (phi >= 0.4)
    assert np.all(np.isnan(np.array(prof["J"], dtype=float)[inside]))
    assert (case / "transport_rheology.png").stat().st_size > 10000
