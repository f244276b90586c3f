"""The experiments' quantities (scripts/nearbedlib/experiment_measures.py): the definitions of
Biegert, Vowinckel & Meiburg (2017, J. Comput. Phys. 340, sec. 6, arXiv:1608.03566) for the
experiments of Aussillous et al. (2013), each pure function against a case with a known answer,
Sh of eq. 31 against the rows of their Table 4, and `nearbed transport` on the synthetic coupled
case (tests/python/synthetic_bedload.py), whose every quantity is known by hand."""
import math
import subprocess
import sys

import numpy as np
import pytest

import synthetic_bedload as sb
from nearbedlib import environment
from nearbedlib import experiment_measures as em

NEARBED = [sys.executable, str(environment.REPO / "scripts" / "nearbed")]

# Biegert et al. (2017), Table 3: Ga = 0.397, nu_f = 0.219 (their units); Table 4: case,
# Re_b, h_f/D (Exp.), Sh (Exp.) with its +- from h_f +- R_p, h_f/D (Sim.), Sh (Sim.), q_f
TABLE_3_GA, TABLE_3_NU = 0.397, 0.219
TABLE_4 = (
    ("A1", 0.301, 7.05, 0.24, 0.03, 7.15, 0.224, 0.0659),
    ("A2", 0.402, 8.15, 0.24, 0.03, 8.31, 0.222, 0.0880),
    ("A9", 1.01, 10.29, 0.37, 0.04, 10.33, 0.358, 0.220),
    ("A10", 1.15, 11.27, 0.35, 0.03, 11.29, 0.343, 0.251),
)


def decimals(text):
    """Half a unit of the last digit of a tabulated number."""
    return 0.5 * 10.0 ** -len(text.split(".")[1])


@pytest.mark.parametrize("row", TABLE_4, ids=[r[0] for r in TABLE_4])
def test_shields_number_of_table_4(row):
    """Sh = 6 Re_b / Ga^2 (D/h_f)^2 (eq. 31) from the tabulated Re_b, h_f and Ga gives the
    tabulated Sh within the rounding of the table: half a unit of Sh's last digit plus the
    rounding of Re_b, Ga and h_f propagated (relative: dRe/Re + 2 dGa/Ga + 2 dh/h).  It does
    for the simulations' four rows and the experiments' A9 and A10; the experiments' A1 and
    A2 (Sh 0.24 at h_f/D 7.05 and 8.15) give 0.230 by eq. 31, so their tabulated Sh is not
    eq. 31 of the tabulated Re_b and h_f, and only their band is checked."""
    case, re_b, h_exp, sh_exp, band, h_sim, sh_sim, q_f = row
    checked = [(h_sim, sh_sim, repr(sh_sim))]
    if case in ("A9", "A10"):
        checked.append((h_exp, sh_exp, repr(sh_exp)))
    for h, sh, sh_text in checked:
        got = em.shields_clear_fluid(re_b, TABLE_3_GA, 1.0, h)
        rel = (decimals(repr(re_b)) / re_b + 2 * decimals(repr(TABLE_3_GA)) / TABLE_3_GA
               + 2 * decimals(repr(h)) / h)
        assert abs(got - sh) <= decimals(sh_text) + rel * got, (case, h, got, sh)
    # the +- of the experiments' Sh is that of h_f +- R_p = +- 0.5 D (sec. 6.1)
    half_width = 0.5 * (em.shields_clear_fluid(re_b, TABLE_3_GA, 1.0, h_exp - 0.5)
                        - em.shields_clear_fluid(re_b, TABLE_3_GA, 1.0, h_exp + 0.5))
    rel = decimals(repr(re_b)) / re_b + 2 * decimals(repr(TABLE_3_GA)) / TABLE_3_GA
    assert abs(half_width - band) <= decimals(repr(band)) + rel * half_width, (case, half_width)
    # eq. 30: Re_b = q_f / nu with Table 3's nu
    assert abs(q_f / TABLE_3_NU - re_b) <= decimals(repr(q_f)) / TABLE_3_NU + decimals(repr(re_b))


def test_shields_number_under_a_free_slip_top():
    """The half-Poiseuille clear flow of depth h: q_f = f h^3 / (3 nu), its wall stress
    rho_f f h = 3 mu q_f / h^2, half of the duct's 6 mu q_f / h^2 at the same q_f."""
    f, h, nu, d, s, g = 0.2, 0.01, 1e-4, 1e-3, 2.5, 9.81
    q_f = f * h ** 3 / (3 * nu)
    ga = math.sqrt((s - 1) * g * d ** 3) / nu
    theta = 1000.0 * f * h / ((s - 1) * 1000.0 * g * d)
    assert em.shields_clear_fluid(q_f / nu, ga, d, h, lid=False) == pytest.approx(theta,
                                                                                 rel=1e-12)
    assert em.shields_clear_fluid(q_f / nu, ga, d, h, lid=True) == pytest.approx(2 * theta,
                                                                                rel=1e-12)


def test_particle_top_of_a_linear_profile():
    """phi = 0.6 (1 - z/L) falls below 0.05 at z = L (1 - 0.05/0.6): linear interpolation
    between the centres is exact for it; above a dense top there is no crossing."""
    length = 0.01
    zc = np.linspace(0.0, 0.012, 121) + 5e-5
    phi = np.clip(0.6 * (1.0 - zc / length), 0.0, None)
    assert em.particle_top(zc, phi) == pytest.approx(length * (1 - 0.05 / 0.6), rel=1e-12)
    assert em.particle_top(zc, np.full(len(zc), 0.01)) is None


def test_velocity_bins():
    """Bins of R_p with the topmost ending at h_p, the lowest cut at the floor."""
    edges = em.velocity_bins(4.2, 0.0, 1.0)
    assert edges == pytest.approx([0.0, 0.2, 1.2, 2.2, 3.2, 4.2], abs=1e-12)
    assert em.velocity_bins(3.0, 1.0, 0.5) == pytest.approx([1.0, 1.5, 2.0, 2.5, 3.0])


def test_velocity_flux_of_a_lattice_with_a_linear_profile():
    """Grains on a lattice, two per bin symmetric about each bin's middle, moving with
    u(z) = a (z - z_0): the bin means are u at the middles, so q_v = sum u(mid) R_p, the
    integral of u from the floor to h_p, by hand a (h_p^2/2 - z_0 h_p) from z = 0.  Grains
    above h_p, or with their centre at h_p (the bins are half-open), do not count."""
    r_p, h_p, a, z0 = 0.5, 4.0, 0.01, 0.5
    edges = em.velocity_bins(h_p, 0.0, r_p)
    mids = 0.5 * (edges[1:] + edges[:-1])
    z = np.concatenate([mids - 0.1, mids + 0.1, [h_p, h_p + 0.3]])
    u = a * (z - z0)
    assert em.velocity_flux(z, u, edges) == pytest.approx(a * (h_p ** 2 / 2 - z0 * h_p),
                                                          rel=1e-12)
    # a bin without a grain centre adds nothing: the lattice of synthetic_bedload (spacing
    # D = 2 R_p) fills every other bin
    z = np.array([0.5, 1.5, 2.5, 3.5]) * 2 * r_p
    u = np.array([0.0, 0.0, 0.001, 0.01])
    edges = em.velocity_bins(3.9 * 2 * r_p, 0.0, r_p)
    assert em.velocity_flux(z, u, edges) == pytest.approx(r_p * 0.011, rel=1e-12)


def test_fluid_flow_rate_is_the_mean_of_the_cells_superficial_velocity():
    """Two layers of two cells: eps = (0.4, 0.6), u = (1, 3) in the lower one, eps = 1,
    u = (2, 2) in the upper one; q_f = dz ((0.4 + 1.8)/2 + 2) = 3.1 dz, not the product of
    the layers' means (0.5 x 2 + 2 = 3 dz)."""
    layers = np.array([[0, 1], [2, 3]])
    eps = np.array([0.4, 0.6, 1.0, 1.0])
    u = np.array([1.0, 3.0, 2.0, 2.0])
    assert em.fluid_flow_rate(eps, u, layers, 0.5) == pytest.approx(3.1 * 0.5, rel=1e-12)


def test_batch_mean_error():
    """Of the mean itself, the standard deviation of the block means over sqrt(blocks), by
    hand; None with fewer than 8 blocks or where a block's statistic is not defined."""
    x = np.arange(32.0).reshape(16, 2)
    blocks = x.reshape(8, 2, 2).mean(axis=1)[:, 0]          # 1, 5, 9, ..., 29
    got = em.batch_mean_error(x, 2, lambda row: row[0])
    assert got == pytest.approx(np.std(blocks, ddof=1) / math.sqrt(8), rel=1e-12)
    assert em.batch_mean_error(x, 4, lambda row: row[0]) is None
    assert em.batch_mean_error(x, 2, lambda row: None) is None


def test_relative_error():
    """Of a / b^2: sqrt((e_a/a)^2 + (2 e_b/b)^2)."""
    assert em.relative_error((2.0, 0.1, 1), (4.0, 0.2, -2)) == pytest.approx(
        math.sqrt(0.05 ** 2 + 0.1 ** 2), rel=1e-12)
    assert em.relative_error((2.0, None, 1), (4.0, 0.2, -2)) is None


@pytest.fixture(scope="module")
def synthetic(tmp_path_factory):
    case = tmp_path_factory.mktemp("experiments") / "bedload"
    u_top = sb.make_case(case)
    proc = subprocess.run(NEARBED + ["transport", str(case)], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    import json
    return case, u_top, proc.stdout, json.loads((case / "transport.json").read_text())


def test_transport_prints_the_experiments_quantities(synthetic):
    """The synthetic lattice (layers at (j + 1/2) D, n = 1/D^2 grains per area, slabs of D/10):
    the top layer's slab [4.9, 5.0] D holds phi_1 = n pi times the mean of r^2 - x^2 over
    x = 0.4 .. 0.5 D, pi (r^2 - (r^3 - (0.4 D)^3) / (0.3 D)) / D^2 = 0.1466, the slab above
    none, so the linear interpolation between their centres puts h_p at
    4.95 D + 0.1 D (1 - 0.05 / phi_1) = 5.0159 D (the point profile n pi (r^2 - (z - z_c)^2)
    crosses 0.05 at 4.984 D: the slabs put the level 0.03 D higher, at the end of the caps).
    From h_p the bins of R_p = D/2 hold nothing, the top layer (u_top), nothing, the layer
    below (U2), and layers at rest: q_v(t) = R_p (u_top + U2) = (3/pi) q(t) every frame, so
    its mean and its blocking error are 3/pi those of q.  The fluid is clear (eps = 1): q_f is
    the discrete channel's f H^3/(3 nu) + f H dz^2/(6 nu), the same in the three fields
    (error 0); the lattice does not move vertically (h_f's error 0); the top is free-slip
    (Sh with 3)."""
    case, u_top, out, s = synthetic
    e = {k[len(em.PREFIX):]: v for k, v in s.items() if k.startswith(em.PREFIX)}
    r = sb.D / 2
    phi_1 = math.pi * (r * r - (r ** 3 - (0.4 * sb.D) ** 3) / (0.3 * sb.D)) / sb.D ** 2
    h_p = 4.95 * sb.D + 0.1 * sb.D * (1 - 0.05 / phi_1)
    assert e["z_particle_top_m"] == pytest.approx(h_p, rel=1e-12)
    assert e["h_f_m"] == pytest.approx(sb.H - e["z_particle_top_m"], rel=1e-12)
    assert abs(e["h_f_uncertainty_m"]) < 1e-12 * sb.D
    dz = sb.H / sb.NZ
    q_f = sb.F_DRIVE * sb.H ** 3 / (3 * sb.NU) + sb.F_DRIVE * sb.H * dz ** 2 / (6 * sb.NU)
    assert e["q_f"] == pytest.approx(q_f, rel=1e-12) and e["fluid_fields"] == 3
    assert e["q_f_uncertainty"] < 1e-12 * q_f
    assert e["Re_b"] == pytest.approx(q_f / sb.NU, rel=1e-12)
    ga = math.sqrt(1.5 * sb.G * sb.D ** 3) / sb.NU
    sh = 3 * (q_f / sb.NU) / ga ** 2 * (sb.D / e["h_f_m"]) ** 2
    assert e["Sh"] == pytest.approx(sh, rel=1e-12)
    assert e["q_v"] == pytest.approx(3 / math.pi * s["q"], rel=1e-9)
    assert e["q_v_uncertainty"] == pytest.approx(3 / math.pi * s["q_uncertainty"], rel=1e-6)
    assert e["q_v_over_q_f"] == pytest.approx(e["q_v"] / q_f, rel=1e-12)
    assert e["q_over_q_f"] == pytest.approx(s["q"] / q_f, rel=1e-12)
    start = int(round(s["steady_from_s"] / (sb.STEPS_PER_FRAME * sb.DT)))
    q_v_t = r * (u_top[start:] + sb.U2)
    assert e["q_v_sd"] == pytest.approx(np.std(q_v_t, ddof=1), rel=1e-9)

    assert ("  the experiments' definitions (Biegert, Vowinckel & Meiburg (2017), J. Comput. "
            "Phys. 340, sec. 6, for Aussillous et al. 2013):") in out
    assert (f"  clear fluid      h_f   = {e['h_f_D']:.3f} D +- {e['h_f_uncertainty_m'] / sb.D:.1e}"
            f" D above phi < 0.05 (sec. 6.1)") in out
    assert (f"  Shields number   Sh    = {e['Sh']:.4f} +- {e['Sh_uncertainty']:.1e} (eq. 31 "
            f"with 3 for the free-slip top; at h_f +- R_p") in out
    assert (f"  velocity flux    q_v   = {e['q_v']:.4e} +- {e['q_v_uncertainty']:.1e} m^2/s "
            f"(eq. 34, 35: centre bins of R_p ending at h_p") in out
    assert f"  flux ratios      q_v/q_f = {e['q_v_over_q_f']:.4e} +- " in out
    rows = (case / "transport_experiments.csv").read_text().splitlines()
    assert rows[0] == "quantity,value,uncertainty,definition"
    q_v_row = next(row for row in rows if row.startswith("q_v,"))
    assert q_v_row.startswith(f"q_v,{e['q_v']:.9e},{e['q_v_uncertainty']:.9e},")
    assert (case / "transport_experiments.png").stat().st_size > 10000


def test_duct_uses_eq_31(tmp_path):
    """Under a lid, Sh = 6 Re_b / Ga^2 (D/h_f)^2 as printed, the lid being the top of h_f."""
    case = tmp_path / "duct"
    sb.make_case(case, lid=True)
    proc = subprocess.run(NEARBED + ["transport", str(case)], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    import json
    s = json.loads((case / "transport.json").read_text())
    ga = math.sqrt(1.5 * sb.G * sb.D ** 3) / sb.NU
    assert s["exp_Sh"] == pytest.approx(6 * s["exp_Re_b"] / ga ** 2 * (sb.D / s["exp_h_f_m"]) ** 2,
                                        rel=1e-12)
    assert f"Sh    = {s['exp_Sh']:.4f} +- {s['exp_Sh_uncertainty']:.1e} (eq. 31; at" in proc.stdout


def test_experiments_in_the_plane_of_sh_and_the_velocity_flux():
    """q_v nu / ((s-1) g D^3) = (q_v/q_f) Re_b / Ga^2: A9's mean 8.20e-3 at Re_b 1.01 and
    Table 3's Ga 0.397 is 0.0526 (docs/transport.md, "Cross-check with the experiment": 0.053),
    its band mean -+ sd maps to the same ratios of it."""
    points = em.experiment_points()
    sh, band, (lo, mid, hi) = points["aussillous2013-A9"]
    assert (sh, band) == (0.37, 0.04)
    assert mid == pytest.approx(8.20e-3 * 1.01 / 0.397 ** 2, rel=1e-12)
    assert round(mid, 3) == 0.053
    assert lo / mid == pytest.approx(4.87 / 8.20) and hi / mid == pytest.approx(11.5 / 8.20)
    assert round(points["aussillous2013-A1"][2][1], 3) == 0.023
    assert round(points["aussillous2013-A2"][2][1], 3) == 0.028


def test_laws_in_the_experiments_plane():
    """The cubic law as it is; Ouriemi et al.'s velocity flux q/phi0 with the duct's drive
    G' = 2 Sh D/h_f (bedload_laws.ouriemi2009's docstring), above its value without a drive."""
    from nearbedlib import bedload_laws as bl
    laws = list(bl.velocity_flux_laws(10.0).values())
    assert laws[0](0.37) == pytest.approx(1.66 * 0.37 ** 3.08)
    phi0 = 0.55
    assert laws[1](0.37) == pytest.approx(
        bl.ouriemi2009(0.37, phi0=phi0, pressure_gradient=2 * 0.37 / 10.0) / phi0, rel=1e-12)
    assert laws[1](0.37) > bl.ouriemi2009(0.37, phi0=phi0) / phi0
    # an open channel's drive is half the duct's at the same stress
    open_channel = list(bl.velocity_flux_laws(10.0, lid=False).values())[1]
    assert open_channel(0.37) == pytest.approx(
        bl.ouriemi2009(0.37, phi0=phi0, pressure_gradient=0.37 / 10.0) / phi0, rel=1e-12)
