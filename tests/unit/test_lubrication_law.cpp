// Unit tests of the squeeze-film law in liggghts_src/nearbed_lubrication_law.h: the leading-order
// force 6 pi mu R_eff^2 v / h of Cox & Brenner (1967) in the limit h << h_cut, the cut-off term
// 1/h - 1/h_cut of Biegert et al. (2017), the roughness and the overlap, the symmetry of a pair,
// and the step ratio of the explicit update. Expected values are typed from the formulas or
// computed by hand (steps in comments).

#include "nearbed_lubrication_law.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace film = nearbed::lubrication;

namespace {

const double kMu = 0.1;      // Pa s
const double kRadius = 5e-4;  // m

double rel_err(double a, double b) { return std::fabs(a - b) / std::fabs(b); }

}  // namespace

// R_eff = R1 R2 / (R1 + R2): R/2 for equal spheres, -> R1 as R2 -> infinity (the wall).
TEST(LubricationLaw, EffectiveRadius)
{
  EXPECT_DOUBLE_EQ(film::effective_radius(kRadius, kRadius), 0.5 * kRadius);
  EXPECT_DOUBLE_EQ(film::effective_radius(1.0, 3.0), 0.75);
  EXPECT_DOUBLE_EQ(film::effective_radius(3.0, 1.0), 0.75);
  EXPECT_LT(rel_err(film::effective_radius(kRadius, 1e12), kRadius), 1e-12);
}

// Far below the cut-off and above the roughness the damping is the leading-order squeeze film
// 6 pi mu R_eff^2 / h, within h/h_cut (the cut-off term).
TEST(LubricationLaw, LeadingOrderBelowTheCutoff)
{
  film::Settings s;
  s.cutoff = 1e3;  // h_cut = 1e3 R_eff: the cut-off term is 1e-6 of 1/h at h = 1e-3 R_eff
  s.roughness = 1e-6;
  const double r_eff = 0.5 * kRadius;
  for (double eps : {1e-5, 1e-4, 1e-3, 1e-2}) {
    const double h = eps * r_eff;
    const double leading = 6.0 * M_PI * kMu * r_eff * r_eff / h;
    EXPECT_LT(rel_err(film::damping(kMu, r_eff, h, s), leading), 2.0 * eps / s.cutoff)
        << "h/R_eff " << eps;
  }
}

// With the cut-off: c = 6 pi mu R_eff^2 (1/h - 1/h_cut), by hand at one gap; zero at and beyond
// h_cut, continuous there (c -> 0 as h -> h_cut from below).
TEST(LubricationLaw, CutoffTermAndContinuity)
{
  const film::Settings s;  // cutoff 0.1, roughness 1e-3
  const double r_eff = kRadius;
  const double h_cut = 0.1 * r_eff;
  // h = 0.02 R_eff = 1e-5 m: 6 pi 0.1 (5e-4)^2 (1/1e-5 - 1/5e-5) = 4.71238898e-7 * 8e4
  EXPECT_NEAR(film::damping(kMu, r_eff, 1e-5, s), 6.0 * M_PI * 0.1 * 2.5e-7 * 8e4, 1e-15);
  EXPECT_EQ(film::damping(kMu, r_eff, h_cut, s), 0.0);
  EXPECT_EQ(film::damping(kMu, r_eff, 2.0 * h_cut, s), 0.0);
  EXPECT_EQ(film::damping(kMu, r_eff, HUGE_VAL, s), 0.0);
  const double below = film::damping(kMu, r_eff, h_cut * (1.0 - 1e-9), s);
  // 6 pi mu R^2 (1/(h_cut (1 - d)) - 1/h_cut) = 6 pi mu R^2 d/(h_cut (1 - d))
  EXPECT_LT(rel_err(below, 6.0 * M_PI * kMu * r_eff * r_eff * 1e-9 / h_cut), 1e-6);
  EXPECT_GT(below, 0.0);
}

// Below the roughness the gap is held there: the damping is constant down to contact, the
// value at h_r, and it grows monotonically from the cut-off to h_r.
TEST(LubricationLaw, RoughnessHoldsTheGap)
{
  const film::Settings s;
  const double r_eff = 0.5 * kRadius;
  const double h_r = s.roughness * r_eff;
  const double at_roughness = film::damping(kMu, r_eff, h_r, s);
  EXPECT_DOUBLE_EQ(at_roughness,
                   6.0 * M_PI * kMu * r_eff * r_eff * (1.0 / h_r - 1.0 / (s.cutoff * r_eff)));
  EXPECT_DOUBLE_EQ(film::max_damping_per_radius(kMu, s) * r_eff, at_roughness);
  for (double f : {0.0, 1e-6, 0.3, 0.999999})
    EXPECT_DOUBLE_EQ(film::damping(kMu, r_eff, f * h_r, s), at_roughness) << f;
  double previous = 0.0;
  for (double eps = 0.099; eps > s.roughness; eps *= 0.9) {
    const double c = film::damping(kMu, r_eff, eps * r_eff, s);
    EXPECT_GT(c, previous) << eps;
    previous = c;
  }
}

// An overlap (h < 0) is contact: no film force; NaN gives none either.
TEST(LubricationLaw, NoForceAtOverlap)
{
  const film::Settings s;
  EXPECT_EQ(film::damping(kMu, kRadius, -1e-12, s), 0.0);
  EXPECT_EQ(film::damping(kMu, kRadius, -1e-4, s), 0.0);
  EXPECT_EQ(film::damping(kMu, kRadius, std::nan(""), s), 0.0);
}

// The force opposes the normal relative velocity, approach and separation alike, and is odd in
// it; sphere 2 receives -F (the pair's law depends on R1, R2 only through R_eff, symmetric).
// The dissipated power is -F v_n >= 0.
TEST(LubricationLaw, SymmetryAndDissipation)
{
  const film::Settings s;
  const double c12 = film::damping(kMu, film::effective_radius(3e-4, 7e-4), 1e-6, s);
  const double c21 = film::damping(kMu, film::effective_radius(7e-4, 3e-4), 1e-6, s);
  EXPECT_EQ(c12, c21);
  for (double v_n : {-0.02, -1e-5, 1e-5, 0.02}) {
    const double f = film::normal_force(c12, v_n);
    EXPECT_LT(f * v_n, 0.0) << v_n;
    EXPECT_EQ(film::normal_force(c12, -v_n), -f);
    EXPECT_DOUBLE_EQ(film::film_power(f, v_n), c12 * v_n * v_n);
  }
  EXPECT_EQ(film::normal_force(c12, 0.0), 0.0);
}

// The step ratio c_max dt R/m: by hand for a glass bead of D = 1 mm (m = 2500 pi/6 1e-9 kg,
// R/m = 381.97 1/kg) in mu = 0.1 Pa s at dt = 2e-5 s with the defaults:
// 6 pi 0.1 (1000 - 10) 2e-5 381.97 = 14.256; the roughness that brings it to 1 gives 1 back.
TEST(LubricationLaw, StepRatioAndStableRoughness)
{
  const film::Settings s;
  const double rm = kRadius / (2500.0 * M_PI / 6.0 * 1e-9);
  const double ratio = film::step_ratio(kMu, s, 2e-5, rm);
  EXPECT_NEAR(ratio, 6.0 * M_PI * 0.1 * 990.0 * 2e-5 * rm, 1e-12);
  EXPECT_NEAR(ratio, 14.256, 0.001);
  film::Settings stable = s;
  stable.roughness = film::roughness_for_ratio(kMu, s.cutoff, 2e-5, rm, 1.0);
  EXPECT_NEAR(film::step_ratio(kMu, stable, 2e-5, rm), 1.0, 1e-12);
  EXPECT_GT(stable.roughness, s.roughness);
  EXPECT_LT(stable.roughness, s.cutoff);
}

// The implicit step of a lone film is backward Euler of m* dv/dt = -c v: one step of the
// applied force c_step = c/(1 + D_i + D_j), D = c dt/m, gives v/(1 + c dt/m*), m* = m_i m_j /
// (m_i + m_j), for two moving spheres of unequal masses and for a sphere against the wall (D_j
// = 0); it reverses no approach even at c dt/m* = 1e6, and a resolved film (c dt/m* = 1e-9)
// keeps its c to 1e-9.
TEST(LubricationLaw, ImplicitStepOfALoneFilmIsBackwardEuler)
{
  const double m_i = 2.6e-6, m_j = 0.7e-6, dt = 2e-5;
  for (double stiffness : {1e-9, 0.3, 1.0, 14.3, 1e6}) {  // c dt/m* of the pair
    const double m_star = m_i * m_j / (m_i + m_j);
    const double c = stiffness * m_star / dt;
    const double d_i = c * dt / m_i, d_j = c * dt / m_j;
    const double c_step = film::implicit_damping(c, d_i, d_j);
    const double v_n = -0.01;  // approaching
    // the explicit update of both velocities under the force -c_step v_n
    const double dv_i = -c_step * v_n * dt / m_i, dv_j = c_step * v_n * dt / m_j;
    const double v_after = v_n + dv_i - dv_j;
    // v_n + dv_i - dv_j cancels to 1/(1 + stiffness) of v_n: rounding of 1e-16 (1 + stiffness)
    const double tol = 1e-14 * (1.0 + stiffness);
    EXPECT_LT(rel_err(v_after, v_n / (1.0 + stiffness)), tol) << stiffness;
    EXPECT_LT(v_after, 0.0) << stiffness;  // still approaching, slower
    // the wall: m* = m_i, D_j = 0
    const double c_wall = stiffness * m_i / dt;
    const double c_wall_step = film::implicit_damping(c_wall, c_wall * dt / m_i, 0.0);
    const double v_wall = v_n - c_wall_step * v_n * dt / m_i;
    EXPECT_LT(rel_err(v_wall, v_n / (1.0 + stiffness)), tol) << stiffness;
  }
  EXPECT_LT(rel_err(film::implicit_damping(5.0, 1e-9, 0.0), 5.0), 1.1e-9);
}

// Many films at once: a row of 6 spheres of unequal masses along x, each film between
// neighbours (and the first one's with a wall) of its own stiffness up to c dt/m* = 1e3, the
// velocities updated from the films' forces of the current ones (the fix's step). With the
// implicit films the kinetic energy falls at every step; the explicit films (c_step = c) make
// it grow a hundredfold within 3 steps (unstable from c dt/m* = 2).
TEST(LubricationLaw, ImplicitStepOfManyFilmsIsStable)
{
  const int n = 6;
  const double dt = 1.0;
  const double mass[n] = {1.0, 0.3, 2.0, 0.7, 1.0, 5.0};
  const double stiffness[n] = {1e3, 40.0, 1e3, 3.0, 250.0, 0.5};  // film k: k-1 and k (k = 0: wall)
  // kind 0: implicit, 1: explicit, 2: exponential (no other forces: the velocity part)
  auto step_energy = [&](int kind, int steps) {
    const bool implicit = kind != 1;
    double v[n] = {0.3, -1.0, 0.8, 0.1, -0.6, 0.2};
    double c[n], load[n] = {0};
    for (int k = 0; k < n; ++k) {
      const double m_star = k == 0 ? mass[0] : mass[k-1] * mass[k] / (mass[k-1] + mass[k]);
      c[k] = stiffness[k] * m_star / dt;
      load[k] += c[k] * dt / mass[k];
      if (k > 0) load[k-1] += c[k] * dt / mass[k-1];
    }
    double energy = 0.0;
    for (int k = 0; k < n; ++k) energy += 0.5 * mass[k] * v[k] * v[k];
    double before = energy, ratio = 0.0;
    for (int s = 0; s < steps; ++s) {
      double f[n] = {0};
      for (int k = 0; k < n; ++k) {
        const double load_other = k == 0 ? 0.0 : load[k-1];
        const double ck = kind == 0 ? film::implicit_damping(c[k], load[k], load_other)
                          : kind == 2 ? c[k] * film::exponential_factors(load[k] + load_other).phi
                                      : c[k];
        const double v_n = k == 0 ? v[0] : v[k] - v[k-1];  // wall below particle 0
        f[k] -= ck * v_n;
        if (k > 0) f[k-1] += ck * v_n;
      }
      energy = 0.0;
      for (int k = 0; k < n; ++k) {
        v[k] += f[k] * dt / mass[k];
        energy += 0.5 * mass[k] * v[k] * v[k];
      }
      if (implicit) EXPECT_LT(energy, before) << "step " << s;
      ratio = energy / before;
      if (implicit) before = energy;
    }
    return ratio;
  };
  step_energy(0, 200);
  step_energy(2, 200);
  EXPECT_GT(step_energy(1, 3), 100.0);
}

// A lone film under a steady force F (a grain pressed onto the wall through the film at the
// roughness, c dt/m = 14.3 as for 1 mm glass in mu = 0.1 Pa s at dt = 2e-5 s): the implicit
// film acting on v + dt F/m creeps at F/c, the exact steady speed, from the first step on;
// acting on v alone it would creep (1 + c dt/m) times faster.
TEST(LubricationLaw, ImplicitFilmKeepsTheSteadyCreep)
{
  const double m = 1.309e-6, dt = 2e-5, c = 14.3 * m / dt, force = -1e-7;
  const double load = c * dt / m;
  const double c_step = film::implicit_damping(c, load, 0.0);
  double v_film = 0.0, v_plain = 0.0;
  for (int step = 0; step < 50; ++step) {
    const double f_film = film::implicit_force(c, v_film, dt, force / m, load, 0.0);
    v_film += (force + f_film) * dt / m;
    v_plain += (force - c_step * v_plain) * dt / m;
  }
  EXPECT_LT(rel_err(v_film, force / c), 1e-12);
  EXPECT_LT(rel_err(v_plain, (1.0 + load) * force / c), 1e-9);
}

// The exponential step is the exact step of a lone film under a steady force: from v_n with
// the other forces' acceleration a_n, one step gives v_n e^-x + (a_n dt/x)(1 - e^-x), x = c dt/m,
// at x from 1e-6 (the series) to 50; phi and psi continuous across the series' edge.
TEST(LubricationLaw, ExponentialStepIsExactForALoneFilm)
{
  const double m = 1.3e-6, dt = 2e-5, a_n = -0.08;
  for (double x : {1e-6, 5e-5, 2e-4, 0.3, 1.0, 14.3, 50.0}) {
    const double c = x * m / dt;
    for (double v_n : {-0.01, 0.0, 0.004}) {
      const double f_film = film::exponential_force(c, v_n, dt, a_n, x, 0.0);
      const double v_after = v_n + (m * a_n + f_film) * dt / m;
      const double exact = v_n * std::exp(-x) + a_n * dt / x * (-std::expm1(-x));
      EXPECT_NEAR(v_after, exact, 1e-13 * (std::fabs(v_n) + std::fabs(a_n * dt)))
          << "x " << x << " v " << v_n;
    }
  }
  const double edge = 1e-4;
  const film::ExponentialFactors below = film::exponential_factors(edge * (1 - 1e-12));
  const film::ExponentialFactors above = film::exponential_factors(edge * (1 + 1e-12));
  EXPECT_LT(rel_err(below.phi, above.phi), 1e-12);
  EXPECT_LT(rel_err(below.psi, above.psi), 1e-9);
}

// The shear film's shape: Jeffrey & Onishi's (1984) Y^A_11 log coefficient
// a1 4 beta (2 + beta + 2 beta^2) / (15 (1 + beta)^3), beta = a2/a1, typed here, equals
// R_eff shear_shape for radius ratios 0.1 .. 10, whichever sphere is first; 1/3 for equal
// spheres (Y^A = 1/6 ln(1/xi) of a = 2 R_eff), and it tends to the wall's 8/15 (Goldman, Cox &
// Brenner 1967) as R2 -> infinity.
TEST(LubricationLaw, ShearShapeIsJeffreyOnishiYA)
{
  EXPECT_DOUBLE_EQ(film::shear_shape(kRadius, kRadius), 1.0 / 3.0);
  for (double beta : {0.1, 0.5, 0.9, 1.0, 2.0, 10.0}) {
    const double a1 = kRadius, a2 = beta * kRadius;
    const double ya = a1 * 4.0 * beta * (2.0 + beta + 2.0 * beta * beta)
                      / (15.0 * std::pow(1.0 + beta, 3));
    const double r_eff = film::effective_radius(a1, a2);
    EXPECT_LT(rel_err(r_eff * film::shear_shape(a1, a2), ya), 1e-14) << beta;
    EXPECT_DOUBLE_EQ(film::shear_shape(a1, a2), film::shear_shape(a2, a1));
  }
  EXPECT_LT(rel_err(film::shear_shape(kRadius, 1e6 * kRadius), film::kShearShapeWall), 1e-5);
  EXPECT_DOUBLE_EQ(film::kShearShapeWall, 8.0 / 15.0);
}

// c_t = 6 pi mu R_eff shape ln(h_cut / max(h, h_r)): the leading log term far below the
// cut-off (by hand, equal spheres R_eff 2.5e-4, h = 1e-3 R_eff: 6 pi 0.1 2.5e-4 (1/3) ln(100)
// = 7.2339e-4 kg/s), zero at and beyond the cut-off and continuous there, held at the
// roughness below it, zero at an overlap and for NaN.
TEST(LubricationLaw, ShearDampingCutoffRoughnessOverlap)
{
  const film::Settings s;  // cutoff 0.1, roughness 1e-3 over R_eff
  const double r_eff = 0.5 * kRadius, shape = 1.0 / 3.0;
  const double at_roughness = film::shear_damping(kMu, r_eff, shape, 1e-3 * r_eff, s);
  EXPECT_NEAR(at_roughness, 7.2339e-4, 1e-7);
  EXPECT_DOUBLE_EQ(at_roughness, 6.0 * M_PI * kMu * r_eff * shape * std::log(100.0));
  for (double f : {0.0, 0.2, 0.999})
    EXPECT_DOUBLE_EQ(film::shear_damping(kMu, r_eff, shape, f * 1e-3 * r_eff, s), at_roughness);
  const double h_cut = s.cutoff * r_eff;
  EXPECT_EQ(film::shear_damping(kMu, r_eff, shape, h_cut, s), 0.0);
  EXPECT_EQ(film::shear_damping(kMu, r_eff, shape, 3.0 * h_cut, s), 0.0);
  EXPECT_LT(film::shear_damping(kMu, r_eff, shape, h_cut * (1 - 1e-9), s), 1e-9 * at_roughness);
  EXPECT_EQ(film::shear_damping(kMu, r_eff, shape, -1e-12, s), 0.0);
  EXPECT_EQ(film::shear_damping(kMu, r_eff, shape, std::nan(""), s), 0.0);
  // between roughness and cut-off: the log, decreasing with the gap
  const double mid = film::shear_damping(kMu, r_eff, shape, 0.01 * r_eff, s);
  EXPECT_LT(rel_err(mid, 6.0 * M_PI * kMu * r_eff * shape * std::log(10.0)), 1e-14);
  EXPECT_LT(mid, at_roughness);
}

// The relative surface velocity: a sphere rolling without slip on another at rest (v1 = w1 x
// (r1 n), surface point at rest) has v_t = 0; a pure slide keeps its tangential velocity and
// drops the normal part; spins add -(r1 w1 + r2 w2) x n. The surface torque is (-r n) x F, the
// torque of F at x - r n (here n = z, F = x: (-r z) x x = -r y).
TEST(LubricationLaw, SurfaceVelocityAndTorque)
{
  const double n[3] = {0.0, 0.0, 1.0}, rest[3] = {0.0, 0.0, 0.0};
  const double r1 = 5e-4, r2 = 3e-4;
  double out[3];
  // rolling on a sphere at rest: w1 = (0, 2, 0) rad/s gives v1 = w1 x (r1 n) = (2 r1, 0, 0)
  const double w1[3] = {0.0, 2.0, 0.0}, v_roll[3] = {2.0 * r1, 0.0, 0.0};
  film::tangential_surface_velocity(v_roll, w1, r1, rest, rest, r2, n, out);
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(out[d], 0.0, 1e-18);
  const double v_slide[3] = {0.01, -0.02, 0.5};
  film::tangential_surface_velocity(v_slide, rest, r1, rest, rest, r2, n, out);
  EXPECT_DOUBLE_EQ(out[0], 0.01);
  EXPECT_DOUBLE_EQ(out[1], -0.02);
  EXPECT_EQ(out[2], 0.0);
  // the second sphere's spin about x: -(r2 w2) x n = -(r2 3, 0, 0) x z = (0, 3 r2, 0)
  const double w2[3] = {3.0, 0.0, 0.0};
  film::tangential_surface_velocity(rest, rest, r1, rest, w2, r2, n, out);
  EXPECT_DOUBLE_EQ(out[1], 3.0 * r2);
  EXPECT_EQ(out[0], 0.0);
  const double f[3] = {1.0, 0.0, 0.0};
  film::surface_torque(r1, n, f, out);
  EXPECT_EQ(out[0], 0.0);
  EXPECT_DOUBLE_EQ(out[1], -r1);
  EXPECT_EQ(out[2], 0.0);
}

// kShearMobility: a force F at the surface of a solid sphere (I = 2/5 m R^2) changes the surface
// point's velocity at F/m + R (R F / I) = 3.5 F/m.
TEST(LubricationLaw, ShearMobilityOfASolidSphere)
{
  const double m = 1.3e-6, r = kRadius, inertia = 0.4 * m * r * r;
  EXPECT_DOUBLE_EQ(film::kShearMobility * (1.0 / m), 1.0 / m + r * r / inertia);
}

// The cap of the shear film's coefficients at the squeeze film's over 3.5: untouched below it,
// scaled (both coefficients alike) to it above.
TEST(LubricationLaw, ShearCoefficientsCappedAtTheSqueezeFilms)
{
  const film::StepCoefficients squeeze = {7.0, 5.0};
  const film::StepCoefficients weak = film::capped_shear_coefficients({1.5, 1.0}, squeeze);
  EXPECT_EQ(weak.on_velocity, 1.5);
  EXPECT_EQ(weak.on_acceleration, 1.0);
  const film::StepCoefficients stiff = film::capped_shear_coefficients({4.0, 3.0}, squeeze);
  EXPECT_DOUBLE_EQ(stiff.on_velocity, 2.0);
  EXPECT_DOUBLE_EQ(stiff.on_acceleration, 1.5);
  // a lone film with c_n >= 3.5 c_t never reaches the cap (implicit and exponential steps; at
  // c_n = 3.5 c_t, and for the exponential step in the stiff limit, where c phi(x) -> m*/dt for
  // both, it meets it, to round-off)
  for (double k : {1.0, 1.5, 10.0, 185.0}) {
    for (double x_t : {1e-3, 0.5, 3.0, 40.0}) {
      const double ct = 1.0, cn = k * film::kShearMobility * ct;
      const double x_n = k * x_t;
      const film::StepCoefficients s = film::implicit_coefficients(ct, x_t, 0.0);
      EXPECT_GE(film::capped_shear_coefficients(s, film::implicit_coefficients(cn, x_n, 0.0))
                    .on_velocity, s.on_velocity * (1.0 - 1e-14)) << k << " " << x_t;
      const film::StepCoefficients e = film::exponential_coefficients(ct, x_t, 0.0);
      EXPECT_GE(film::capped_shear_coefficients(e, film::exponential_coefficients(cn, x_n, 0.0))
                    .on_velocity, e.on_velocity * (1.0 - 1e-14)) << k << " " << x_t;
    }
  }
}

// Squeeze and shear films together in a cluster of 7 spheres of unequal masses and radii, every
// pair a film with its own c dt/m* up to 1e3 for both kinds (the shear film at times stiffer
// than its squeeze film allows, 3.5 c_t > c_n: the cap acts), translations and spins updated
// from the films' forces and torques of the current ones (the fix's step, no other forces).
// With the implicit and the exponential steps the kinetic energy, spins included, falls at
// every step.
TEST(LubricationLaw, SqueezeAndShearFilmsTogetherAreStable)
{
  const int n = 7;
  const double dt = 1.0;
  const double mass[n] = {1.0, 0.3, 2.0, 0.7, 1.0, 5.0, 0.9};
  const double radius[n] = {1.0, 0.7, 1.3, 0.9, 1.0, 1.7, 0.95};
  const double pos[n][3] = {{0, 0, 0}, {1.8, 0.2, 0}, {0.3, 2.2, 0.4}, {-1.9, 0.5, 0.3},
                            {0.2, -0.4, 2.1}, {2.6, 2.5, 1.0}, {-0.8, -1.9, -0.6}};
  struct Film { int i, j; double c, ct, n[3]; };
  std::vector<Film> films;
  unsigned seed = 12345u;
  auto uniform = [&seed]() {  // a small LCG: the same stiffnesses every run
    seed = 1664525u * seed + 1013904223u;
    return (seed >> 8) / double(1u << 24);
  };
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      Film f{i, j, 0.0, 0.0, {0, 0, 0}};
      double len = 0.0;
      for (int d = 0; d < 3; ++d) {
        f.n[d] = pos[i][d] - pos[j][d];
        len += f.n[d] * f.n[d];
      }
      for (int d = 0; d < 3; ++d) f.n[d] /= std::sqrt(len);
      const double m_star = mass[i] * mass[j] / (mass[i] + mass[j]);
      f.c = std::pow(10.0, 3.0 * uniform()) * m_star / dt;
      f.ct = std::pow(10.0, 3.0 * uniform()) * m_star / dt / film::kShearMobility;
      films.push_back(f);
    }
  int capped = 0;
  auto run = [&](bool exponential, bool cap, int steps) {
    double load[n] = {0}, shear_load[n] = {0};
    for (const Film &f : films) {
      for (int k : {f.i, f.j}) {
        load[k] += f.c * dt / mass[k];
        shear_load[k] += film::kShearMobility * f.ct * dt / mass[k];
      }
    }
    double v[n][3], w[n][3];
    for (int k = 0; k < n; ++k)
      for (int d = 0; d < 3; ++d) {
        v[k][d] = uniform() - 0.5;
        w[k][d] = (uniform() - 0.5) / radius[k];
      }
    auto energy = [&]() {
      double e = 0.0;
      for (int k = 0; k < n; ++k)
        for (int d = 0; d < 3; ++d)
          e += 0.5 * mass[k] * (v[k][d] * v[k][d]
                                + 0.4 * radius[k] * radius[k] * w[k][d] * w[k][d]);
      return e;
    };
    double before = energy(), largest_ratio = 0.0;
    for (int s = 0; s < steps; ++s) {
      double f[n][3] = {{0}}, t[n][3] = {{0}};
      for (const Film &p : films) {
        const int i = p.i, j = p.j;
        auto coefficients = [&](double c, double li, double lj) {
          return exponential ? film::exponential_coefficients(c, li, lj)
                             : film::implicit_coefficients(c, li, lj);
        };
        const film::StepCoefficients squeeze = coefficients(p.c, load[i], load[j]);
        film::StepCoefficients shear = coefficients(p.ct, shear_load[i], shear_load[j]);
        if (cap) {
          const film::StepCoefficients c = film::capped_shear_coefficients(shear, squeeze);
          capped += c.on_velocity < shear.on_velocity;
          shear = c;
        }
        double v_n = 0.0, v_t[3], ft[3], ti[3], tj[3];
        for (int d = 0; d < 3; ++d) v_n += (v[i][d] - v[j][d]) * p.n[d];
        film::tangential_surface_velocity(v[i], w[i], radius[i], v[j], w[j], radius[j], p.n, v_t);
        for (int d = 0; d < 3; ++d) ft[d] = -shear.on_velocity * v_t[d];
        film::surface_torque(radius[i], p.n, ft, ti);
        film::surface_torque(radius[j], p.n, ft, tj);
        for (int d = 0; d < 3; ++d) {
          const double fd = -squeeze.on_velocity * v_n * p.n[d] + ft[d];
          f[i][d] += fd;
          f[j][d] -= fd;
          t[i][d] += ti[d];
          t[j][d] += tj[d];
        }
      }
      for (int k = 0; k < n; ++k)
        for (int d = 0; d < 3; ++d) {
          v[k][d] += f[k][d] * dt / mass[k];
          w[k][d] += t[k][d] * dt / (0.4 * mass[k] * radius[k] * radius[k]);
        }
      const double e = energy();
      largest_ratio = std::max(largest_ratio, e / before);
      before = e;
    }
    return largest_ratio;
  };
  EXPECT_LT(run(false, true, 300), 1.0);
  EXPECT_LT(run(true, true, 300), 1.0);
  EXPECT_GT(capped, 0);
}

// The fix applies a film as F = -(on_velocity v + on_acceleration dt a): the implicit and the
// exponential coefficients give the forces of implicit_force and exponential_force (whose
// steps the tests above check), to round-off.
TEST(LubricationLaw, StepCoefficientsGiveTheStepsForces)
{
  const double dt = 2e-5, c = 0.7;
  for (double v : {-0.01, 0.0, 0.003})
    for (double a : {-0.5, 0.0, 2.0})
      for (double li : {0.0, 0.3, 14.0}) {
        const double lj = 0.5 * li;
        const film::StepCoefficients im = film::implicit_coefficients(c, li, lj);
        const film::StepCoefficients ex = film::exponential_coefficients(c, li, lj);
        const double scale = c * (std::fabs(v) + std::fabs(dt * a)) + 1e-300;
        EXPECT_NEAR(-(im.on_velocity * v + im.on_acceleration * dt * a),
                    film::implicit_force(c, v, dt, a, li, lj), 1e-15 * scale);
        EXPECT_NEAR(-(ex.on_velocity * v + ex.on_acceleration * dt * a),
                    film::exponential_force(c, v, dt, a, li, lj), 1e-15 * scale);
      }
}
