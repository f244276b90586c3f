// Unit tests of the drag laws in liggghts_src/nearbed_drag_law.h and of the stability limits of
// their time integration (nearbed_drag_scheme.h).
// Expected values are either limits stated in the papers or computed by hand (steps in comments).

#include "nearbed_drag_law.h"
#include "nearbed_drag_scheme.h"

#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <vector>

namespace law = nearbed::drag;
using law::Model;

namespace {

const Model kAllModels[] = {Model::Stokes, Model::Schiller, Model::Standard, Model::DiFelice,
                            Model::ErgunWenYu, Model::A1, Model::A2};

double rel_err(double a, double b) { return std::fabs(a - b) / std::fabs(b); }

}  // namespace

// O'Neill (1968): a sphere touching a wall in shear flow has A = 1.7009 in Stokes flow.
// Xie et al. (2023) limit 3, for A1 and A2, within 0.1 %.
TEST(NearBedLimits, ContactValueMatchesONeill)
{
  const law::Parameters p;
  EXPECT_LT(rel_err(law::wall_factor(0.5), 1.7009), 1e-3);
  EXPECT_LT(rel_err(law::correction(Model::A1, 0.5, 0.0, 1.0, p), 1.7009), 1e-3);
  EXPECT_LT(rel_err(law::correction(Model::A2, 0.5, 0.0, 1.0, p), 1.7009), 1e-3);
  // 1 + 0.6235 / (2*0.5 - 0.11) = 1 + 0.6235/0.89 = 1.700561797...
  EXPECT_NEAR(law::wall_factor(0.5), 1.7005617977528091, 1e-14);
}

// Limit 1: Re -> 0 gives the geometric wall factor f(h/D) alone.
TEST(NearBedLimits, StokesLimitIsWallFactor)
{
  const law::Parameters p;
  for (double hd : {0.5, 0.75, 1.0, 2.0, 5.0, 20.0}) {
    const double f = law::wall_factor(hd);
    EXPECT_NEAR(law::correction(Model::A1, hd, 1e-12, 1.0, p), f, 1e-11 * f) << "h/D " << hd;
    EXPECT_NEAR(law::correction(Model::A2, hd, 1e-12, 1.0, p), f, 1e-11 * f) << "h/D " << hd;
    EXPECT_DOUBLE_EQ(law::correction(Model::A2, hd, 0.0, 1.0, p), f);
  }
}

// Limit 2: h/D -> infinity gives the free-particle law g(Re) of Cheng (2009).
TEST(NearBedLimits, FarFromBedIsCheng)
{
  const law::Parameters p;
  for (double re : {0.01, 0.1, 1.0, 10.0, 100.0}) {
    const double g = law::cheng_g(re);
    // f(h/D) - 1 = 0.6235/(2 h/D - 0.11) ~ 3e-7 at h/D = 1e6
    EXPECT_LT(rel_err(law::correction(Model::A1, 1e6, re, 1.0, p), g), 1e-6) << "Re " << re;
    EXPECT_LT(rel_err(law::correction(Model::A2, 1e6, re, 1.0, p), g), 1e-6) << "Re " << re;
  }
}

// hcut drops the wall factor above the given height, and only there.
TEST(NearBedLimits, HcutSwitchesToFreeParticle)
{
  law::Parameters p;
  p.hcut = 3.0;
  EXPECT_DOUBLE_EQ(law::correction(Model::A2, 3.5, 10.0, 1.0, p), law::cheng_g(10.0));
  EXPECT_DOUBLE_EQ(law::correction(Model::A1, 3.5, 10.0, 1.0, p), law::cheng_g(10.0));
  const law::Parameters exact;
  EXPECT_DOUBLE_EQ(law::correction(Model::A2, 2.5, 10.0, 1.0, p),
                   law::correction(Model::A2, 2.5, 10.0, 1.0, exact));
}

// Cheng (2009) eq. (11): C_D = 24/Re (1 + 0.27 Re)^0.43 + 0.47 [1 - exp(-0.04 Re^0.38)],
// so g = C_D Re / 24. Values of C_D from eq. (11), by hand:
//   Re = 0.1: (1.027)^0.43 = 1.011520, 0.47 (0.1/24)(1 - e^(-0.04*0.41687)) = 3.24e-5 -> C_D = 242.773
//   Re = 1:   (1.27)^0.43 = 1.108244, 0.47/24 (1 - e^-0.04) = 7.679e-4              -> C_D = 26.6163
//   Re = 10:  (3.7)^0.43 = 1.755, 0.47 (10/24)(1 - e^(-0.04*2.3988)) = 0.01796         -> C_D = 4.25548
//   Re = 100: (28)^0.43 = 4.1912, 0.47 (100/24)(1 - e^(-0.04*5.7544)) = 0.40206        -> C_D = 1.10238
TEST(FreeParticle, ChengDragCoefficient)
{
  const double re[] = {0.1, 1.0, 10.0, 100.0};
  const double cd[] = {242.773, 26.6163, 4.25548, 1.10238};
  for (int i = 0; i < 4; ++i)
    EXPECT_LT(rel_err(24.0 * law::cheng_g(re[i]) / re[i], cd[i]), 2e-5) << "Re " << re[i];
}

// Schiller & Naumann (1933): A = 1 + 0.15 Re^0.687, C_D = 0.44 above Re = 1000. By hand:
//   Re = 0.5: 0.5^0.687 = e^(-0.687*0.693147) = 0.621143 -> 1.0931716
//   Re = 50:  50^0.687 = e^(0.687*3.912023) = 14.69577   -> 3.2043657
//   Re = 2000: 0.44*2000/24 = 36.666667
TEST(FreeParticle, SchillerNaumann)
{
  const law::Parameters p;
  EXPECT_NEAR(law::correction(Model::Schiller, 0.0, 0.5, 1.0, p), 1.0931716, 1e-6);
  EXPECT_NEAR(law::correction(Model::Schiller, 0.0, 50.0, 1.0, p), 3.2043657, 1e-6);
  EXPECT_NEAR(law::correction(Model::Schiller, 0.0, 2000.0, 1.0, p), 36.666667, 1e-6);
  EXPECT_DOUBLE_EQ(law::correction(Model::Stokes, 0.7, 50.0, 0.5, p), 1.0);
}

// Di Felice (1994), as A = C_D Re eps^(2-chi) / 24. By hand:
//   Re = 10, eps = 1: Re_e = 10, chi = 3.7 - 0.65 e^(-1/8) = 3.126377,
//     C_D = (0.63 + 4.8/sqrt(10))^2 = 2.147893^2 = 4.613446 -> A = 4.613446*10/24 = 1.922269
//   Re = 10, eps = 0.6: Re_e = 6, log10 6 = 0.778151, chi = 3.7 - 0.65 e^(-0.260533) = 3.199083,
//     C_D = (0.63 + 4.8/2.449490)^2 = 6.705986, eps^(2-chi) = 0.6^(-1.199083) = 1.845042
//     -> A = 6.705986*10*1.845042/24 = 5.155450
TEST(Hindered, DiFelice)
{
  const law::Parameters p;
  EXPECT_NEAR(law::correction(Model::DiFelice, 0.0, 10.0, 1.0, p), 1.922269, 2e-6);
  EXPECT_NEAR(law::correction(Model::DiFelice, 0.0, 10.0, 0.6, p), 5.155450, 5e-6);
}

// Gidaspow (1994) Ergun / Wen-Yu, per particle A = D^2 beta / (18 mu (1 - eps)). By hand:
//   Ergun, Re = 10, eps = 0.6: (150*0.4/0.6 + 1.75*10)/18 = (100 + 17.5)/18 = 6.527778
//   Wen-Yu, Re = 10, eps = 0.9: Re_e = 9, 1 + 0.15*9^0.687 = 1 + 0.15*4.524536 = 1.678680,
//     0.9^-2.65 = e^(2.65*0.105361) = 1.322087 -> A = 2.219328
//   Wen-Yu at eps = 1 is Schiller-Naumann.
TEST(Hindered, ErgunWenYu)
{
  const law::Parameters p;
  EXPECT_NEAR(law::correction(Model::ErgunWenYu, 0.0, 10.0, 0.6, p), 6.527778, 1e-6);
  EXPECT_NEAR(law::correction(Model::ErgunWenYu, 0.0, 10.0, 0.9, p), 2.219328, 1e-6);
  EXPECT_DOUBLE_EQ(law::correction(Model::ErgunWenYu, 0.0, 25.0, 1.0, p), law::schiller_naumann(25.0));
  // the switch at eps = 0.8 picks Ergun at and below it
  EXPECT_DOUBLE_EQ(law::correction(Model::ErgunWenYu, 0.0, 5.0, 0.8, p), law::ergun(5.0, 0.8));
}

// Guard rails of the spec: finite for Re = 0 and 1e6, h/D below 0.5 (and NaN), eps 0 and 1.
TEST(GuardRails, FiniteForExtremeInputs)
{
  const law::Parameters p;
  for (Model m : kAllModels)
    for (double re : {0.0, 1e-300, 1e6})
      for (double hd : {-3.0, 0.0, 0.05, 0.499, 0.5, 1e9, std::nan("")})
        for (double eps : {0.0, 1e-9, 0.4, 1.0, 1.5, std::nan("")}) {
          const double a = law::correction(m, hd, re, eps, p);
          EXPECT_TRUE(std::isfinite(a) && a > 0.0)
              << law::model_name(m) << " Re " << re << " h/D " << hd << " eps " << eps << " -> " << a;
        }
  // below contact the near-bed laws see contact
  EXPECT_DOUBLE_EQ(law::correction(Model::A2, 0.1, 3.0, 1.0, p), law::correction(Model::A2, 0.5, 3.0, 1.0, p));
}

TEST(GuardRails, ZeroRelativeVelocityGivesZeroForce)
{
  const law::Parameters p;
  const double ur[3] = {0.0, 0.0, 0.0};
  for (Model m : kAllModels) {
    double f[3], re;
    law::drag_force(m, ur, 1e-3, 0.7, 0.6, 1000.0, 1e-6, p, f, re);
    EXPECT_EQ(re, 0.0);
    EXPECT_EQ(f[0], 0.0); EXPECT_EQ(f[1], 0.0); EXPECT_EQ(f[2], 0.0);
  }
}

// F = 3 pi mu D A U_r, along U_r.
TEST(Force, StokesDragOfOneSphere)
{
  const law::Parameters p;
  const double ur[3] = {1e-3, -2e-3, 0.5e-3};
  double f[3], re;
  const double a = law::drag_force(Model::Stokes, ur, 1e-4, 1.0, 1.0, 1000.0, 1e-6, p, f, re);
  const double c = 3.0 * M_PI * 1000.0 * 1e-6 * 1e-4;
  EXPECT_EQ(a, 1.0);
  EXPECT_NEAR(re, std::sqrt(1e-6 + 4e-6 + 0.25e-6) * 1e-4 / 1e-6, 1e-14);
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(f[d], c * ur[d], 1e-22);
}

TEST(Names, EveryModelRoundTrips)
{
  for (Model m : kAllModels) {
    Model back;
    ASSERT_TRUE(law::model_from_name(law::model_name(m), back));
    EXPECT_EQ(back, m);
  }
  Model unused;
  EXPECT_FALSE(law::model_from_name("cheng", unused));
}

// The ranges of the A2 constants (nearbed_drag_law.h): beta1 in (0, 700], beta2 >= 0,
// 0 <= alpha <= exp(beta1/2) keep xi = 1 - alpha exp(-beta1 h/D)(1 - exp(-beta2 Re)) in (0, 1]
// for every h/D >= 0.5 and Re >= 0 (at alpha = exp(beta1/2), where xi -> 0 at contact as
// Re -> infinity, to rounding: 1 - exp(-beta2 Re) is 1 in double beyond beta2 Re = 37), and keep
// the limits of Xie et al. (2023): A -> f(h/D) as Re -> 0 and A -> g(Re) as h/D -> infinity.
// Just outside each bound xi leaves (0, 1].
TEST(A2Constants, RangesKeepXiInUnitInterval)
{
  const double hds[] = {0.5, 0.5000001, 0.75, 1.0, 3.0, 30.0, 1e3, 1e6};
  const double res[] = {0.0, 1e-300, 1e-6, 0.1, 10.0, 1e3, 1e6, 1e12};
  for (double beta1 : {1e-6, 0.3, 5.0, law::kA2Beta1Max})
    for (double beta2 : {0.0, 1e-300, 0.28, 1e3, 1e300})
      for (double alpha : {0.0, 0.1746, law::a2_alpha_max(beta1)}) {
        law::Parameters p;
        p.alpha = alpha;
        p.beta1 = beta1;
        p.beta2 = beta2;
        for (double hd : hds)
          for (double re : res) {
            const double xi = law::xie_xi(hd, re, p);
            EXPECT_TRUE(xi > -4.0 * DBL_EPSILON && xi <= 1.0) << "alpha " << alpha << " beta1 " << beta1
                << " beta2 " << beta2 << " h/D " << hd << " Re " << re << " -> xi " << xi;
            const double a = law::correction(Model::A2, hd, re, 1.0, p);
            EXPECT_TRUE(std::isfinite(a) && a >= 1.0) << a;
          }
        // limits: Re -> 0 is the wall factor; far from the bed (beta1 h/D = 800) Cheng's law
        EXPECT_DOUBLE_EQ(law::correction(Model::A2, 0.7, 0.0, 1.0, p), law::wall_factor(0.7));
        const double far = 800.0 / beta1;
        EXPECT_LT(rel_err(law::correction(Model::A2, far, 10.0, 1.0, p),
                          law::wall_factor(far) * law::cheng_g(10.0)), 1e-14);
      }

  // each bound is tight
  law::Parameters p;
  p.alpha = law::a2_alpha_max(p.beta1) * (1.0 + 1e-9);
  EXPECT_LT(law::xie_xi(0.5, 1e12, p), 0.0);           // alpha above exp(beta1/2)
  p = law::Parameters();
  p.alpha = -1e-3;
  EXPECT_GT(law::xie_xi(0.5, 10.0, p), 1.0);           // alpha below 0
  p = law::Parameters();
  p.beta2 = -1e-3;
  EXPECT_GT(law::xie_xi(0.5, 1e4, p), 1.0);            // beta2 below 0
  p = law::Parameters();
  p.beta1 = -0.1;
  EXPECT_LT(law::xie_xi(100.0, 10.0, p), 0.0);         // beta1 below 0: xi unbounded
  p.beta1 = 0.0;
  EXPECT_NEAR(law::xie_xi(1e9, 1e3, p), 1.0 - p.alpha, 1e-15);  // beta1 = 0: no free limit
}

// A2 lowers the exponent of Cheng's viscous term near the bed (xi <= 1): with the default
// constants A2 <= A1; a negative alpha (xi > 1) would raise the drag above A1 instead.
TEST(A2Constants, NegativeAlphaWouldRaiseTheDrag)
{
  const law::Parameters defaults;
  law::Parameters negative;
  negative.alpha = -5.0;
  for (double hd : {0.5, 1.0, 3.0})
    for (double re : {1.0, 100.0}) {
      const double a1 = law::correction(Model::A1, hd, re, 1.0, defaults);
      EXPECT_LT(law::correction(Model::A2, hd, re, 1.0, defaults), a1);
      EXPECT_GT(law::correction(Model::A2, hd, re, 1.0, negative), a1);
    }
}

// Cheng's law in its parts, as A2 and the AVX2 kernel use them: g = base^0.43 + inertial.
TEST(FreeParticle, ChengPartsAddUp)
{
  for (double re : {0.0, 0.3, 7.0, 250.0, 1e5})
    EXPECT_DOUBLE_EQ(law::cheng_g(re), std::pow(law::cheng_viscous_base(re), 0.43)
                                           + law::cheng_inertial(re));
  law::Parameters p;
  p.alpha = 0.0;  // xi = 1: A2 is A1
  for (double re : {0.0, 0.3, 7.0, 250.0})
    EXPECT_DOUBLE_EQ(law::correction(Model::A2, 0.8, re, 1.0, p),
                     law::correction(Model::A1, 0.8, re, 1.0, p));
}

// The helpers the fix calls: 3 pi mu D and Re = |U_r| D / nu.
TEST(Force, StokesCoefficientAndReynolds)
{
  const law::FluidScales s = law::fluid_scales(998.0, 1.3e-6);
  EXPECT_NEAR(law::stokes_coefficient(s, 2e-4), 3.0 * M_PI * 998.0 * 1.3e-6 * 2e-4, 1e-22);
  EXPECT_NEAR(law::reynolds(s, 0.05, 2e-4), 0.05 * 2e-4 / 1.3e-6, 1e-12);
}

// Velocity Verlet as fix nve/sphere runs it: half kick with the force of the previous step, drift,
// force from the half-step velocity (post_force), half kick. With the explicit drag
// F = -(m/tau)(v - u_f) the relative velocity at the half steps, and at the full steps from the
// second step on, is multiplied by 1 - dt/tau: monotone up to dt/tau = 1, oscillating (sign
// change every step) between 1 and 2, growing from 2 on.
TEST(Scheme, ExplicitDragInVelocityVerlet)
{
  const double m = 2.0, tau = 0.5, uf = 0.3;
  const law::StabilityLimits limits = law::stability_limits(law::Scheme::Explicit);
  EXPECT_EQ(limits.oscillating, 1.0);
  EXPECT_EQ(limits.unstable, 2.0);
  for (double ratio : {0.25, 1.0, 1.5, 1.99, 2.0, 2.5}) {
    const double dt = ratio * tau;
    const double factor = law::relaxation_factor(law::Scheme::Explicit, ratio);
    EXPECT_DOUBLE_EQ(factor, 1.0 - ratio);
    double v = 1.0, f = -(m / tau) * (v - uf);    // setup: force from the full-step velocity
    double previous = v - uf;
    for (int step = 1; step <= 12; ++step) {
      v += 0.5 * dt * f / m;                       // initial_integrate
      f = -(m / tau) * (v - uf);                   // post_force at v(n+1/2)
      v += 0.5 * dt * f / m;                       // final_integrate
      const double w = v - uf;
      if (step >= 2) EXPECT_NEAR(w, factor * previous, 1e-13 * std::pow(std::fabs(factor), step) + 1e-15) << ratio;
      previous = w;
    }
    const law::Stability expect = ratio >= 2.0 ? law::Stability::Unstable
                                  : ratio > 1.0 ? law::Stability::Oscillating
                                                : law::Stability::Monotone;
    EXPECT_EQ(law::classify(ratio, limits), expect) << ratio;
  }
  EXPECT_EQ(law::classify(std::nan(""), limits), law::Stability::Unstable);
  // tau = m / (3 pi mu D A)
  const law::FluidScales s = law::fluid_scales(1000.0, 1e-6);
  const double c = law::stokes_coefficient(s, 1e-3) * 1.7;
  EXPECT_DOUBLE_EQ(law::relaxation_time(1.4e-6, c), 1.4e-6 / c);
}

// The exponential drag in velocity Verlet (nearbed_drag_scheme.h), against the exact solution of
// m dv/dt = c (u_f - v) + F_o with c and F_o fixed: v(t) = v_inf + (v0 - v_inf) exp(-t/tau),
// v_inf = u_f + tau F_o/m. The setup's force kicks half a step (phi(h/2)), each step's force two
// half steps (phi(h)): the half-step velocities are the exact ones at t = (n + 1/2) dt, the
// full-step velocity the mean of its two half steps; no overshoot at any h.
TEST(Scheme, ExponentialDragInVelocityVerlet)
{
  const double m = 2.0, tau = 0.5, uf = 0.3, fo = -3.0;
  const double c = m / tau, v_inf = uf + tau * fo / m;   // -0.45
  const double v0 = 1.0;
  auto total_force = [&](double v, double kicked) {      // kicked: time the force kicks for
    const double phi = law::relaxed_fraction(c * kicked / m);
    return law::exponential_drag(c * (uf - v), fo, phi) + fo;
  };
  for (double h : {0.01, 0.5, 1.0, 3.0, 10.0, 100.0}) {
    const double dt = h * tau;
    const double tol = 1e-14 * (v0 - v_inf);
    double v = v0, f = total_force(v, 0.5 * dt);         // setup
    for (int step = 1; step <= 40; ++step) {
      v += 0.5 * dt * f / m;                              // initial_integrate
      const double half = v_inf + (v0 - v_inf) * std::exp(-(step - 0.5) * h);
      EXPECT_NEAR(v, half, tol) << h << " " << step;
      f = total_force(v, dt);                             // post_force at v(n+1/2)
      v += 0.5 * dt * f / m;                              // final_integrate
      const double next = v_inf + (v0 - v_inf) * std::exp(-(step + 0.5) * h);
      EXPECT_NEAR(v, 0.5 * (half + next), tol) << h << " " << step;
      EXPECT_GE(v - v_inf, -tol) << h << " " << step;     // approached from one side
    }
  }
  const law::StabilityLimits limits = law::stability_limits(law::Scheme::Exponential);
  EXPECT_EQ(law::classify(1e6, limits), law::Stability::Monotone);
  EXPECT_EQ(law::classify(std::nan(""), limits), law::Stability::Unstable);
  EXPECT_EQ(law::relaxation_factor(law::Scheme::Exponential, 2.5), std::exp(-2.5));
  EXPECT_EQ(law::steps_held(law::Scheme::Exponential, 7), 1);
  EXPECT_EQ(law::steps_held(law::Scheme::Explicit, 7), 1);
}

// phi(h) = (1 - exp(-h))/h: 1 at h = 0, 1 - h/2 + h^2/6 - h^3/24 + O(h^4) for small h (Taylor),
// 1/h for large h.
TEST(Scheme, RelaxedFraction)
{
  EXPECT_EQ(law::relaxed_fraction(0.0), 1.0);
  for (double h : {1e-300, 1e-12, 1e-6, 1e-3})
    EXPECT_NEAR(law::relaxed_fraction(h), 1.0 - h / 2 + h * h / 6 - h * h * h / 24,
                h * h * h * h / 100 + 2e-16) << h;
  EXPECT_NEAR(law::relaxed_fraction(1.0), 1.0 - std::exp(-1.0), 1e-16);
  EXPECT_NEAR(law::relaxed_fraction(50.0), 1.0 / 50.0, 1e-18);
  EXPECT_EQ(law::relaxed_fraction(1e300), 1e-300);
  EXPECT_EQ(law::relaxed_fraction(HUGE_VAL), 0.0);
  // the total force is phi times the explicit one; phi = 1 is the explicit drag itself
  EXPECT_EQ(law::exponential_drag(2.0, -5.0, 1.0), 2.0);
  EXPECT_DOUBLE_EQ(law::exponential_drag(2.0, -5.0, 0.25) + (-5.0), 0.25 * (2.0 - 5.0));
}

// Frozen: the force of the run's start kicks all 2N half steps of a run of N steps, so
// v(N) = v(0) + N dt (F + F_o)/m, the explicit update over T = N dt: w(N) = (1 - T/tau) w(0)
// without other force; the explicit limits apply to T/tau.
TEST(Scheme, FrozenDragIsExplicitOverTheRun)
{
  const double m = 2.0, tau = 0.5, uf = 0.3;
  const law::StabilityLimits limits = law::stability_limits(law::Scheme::Frozen);
  EXPECT_EQ(limits.oscillating, 1.0);
  EXPECT_EQ(limits.unstable, 2.0);
  for (long n : {1L, 5L, 20L}) {
    EXPECT_EQ(law::steps_held(law::Scheme::Frozen, n), n);
    for (double run_over_tau : {0.5, 1.5, 2.5}) {
      const double dt = run_over_tau * tau / n;
      double v = 1.0;
      const double w0 = v - uf;
      const double f = -(m / tau) * (v - uf);            // setup, held
      for (long step = 0; step < n; ++step) {
        v += 0.5 * dt * f / m;
        v += 0.5 * dt * f / m;
      }
      const double factor = law::relaxation_factor(law::Scheme::Frozen, run_over_tau);
      EXPECT_DOUBLE_EQ(factor, 1.0 - run_over_tau);
      EXPECT_NEAR(v - uf, factor * w0, 1e-14) << n << " " << run_over_tau;
      const law::Stability expect = run_over_tau >= 2.0 ? law::Stability::Unstable
                                    : run_over_tau > 1.0 ? law::Stability::Oscillating
                                                         : law::Stability::Monotone;
      EXPECT_EQ(law::classify(run_over_tau, limits), expect);
    }
  }
}

// A Re-dependent A (Cheng 2009, `standard`): a 1 mm glass sphere settling in water at its
// terminal Re = 156, where s = d ln A / d ln Re = 0.53. Iterating the half-step map of each
// scheme from near the terminal velocity, successive deviations from it shrink by the
// linearised factor of nearbed_drag_scheme.h: (1 + s) exp(-h) - s (exponential, alternating at
// h = 10), 1 - (1 + s) h (explicit); the fixed point is the force balance in both.
TEST(Scheme, TerminalDeviationFactorWithChengsLaw)
{
  const double rho_f = 1000.0, nu = 1e-6, d = 1e-3, rho_p = 2650.0, g = 9.81;
  const law::FluidScales fluid = law::fluid_scales(rho_f, nu);
  const double volume = M_PI / 6 * d * d * d, m = rho_p * volume;
  const double fo = -(rho_p - rho_f) * volume * g;        // submerged weight, downward
  auto coefficient = [&](double v) {                      // 3 pi mu D A at U_r = -v
    return law::stokes_coefficient(fluid, d) * law::cheng_g(law::reynolds(fluid, std::fabs(v), d));
  };
  double lo = -10.0, hi = 0.0;                            // force balance c(v) (-v) + F_o = 0
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (coefficient(mid) * (-mid) + fo > 0.0 ? lo : hi) = mid;   // > 0: faster than terminal
  }
  const double v_terminal = 0.5 * (lo + hi);
  const double re = law::reynolds(fluid, -v_terminal, d);
  const double s = (std::log(law::cheng_g(re * 1.0001)) - std::log(law::cheng_g(re / 1.0001)))
                   / (2.0 * std::log(1.0001));
  EXPECT_NEAR(re, 155.8, 0.1);
  EXPECT_NEAR(s, 0.53, 0.01);
  const double tau = m / coefficient(v_terminal);
  for (law::Scheme scheme : {law::Scheme::Exponential, law::Scheme::Explicit}) {
    for (double h : (scheme == law::Scheme::Exponential ? std::vector<double>{0.5, 10.0}
                                                        : std::vector<double>{0.3})) {
      const double dt = h * tau;
      double v = v_terminal * (1.0 + 1e-6), previous = v - v_terminal, ratio = 0.0;
      for (int step = 0; step < 3; ++step) {
        const double c = coefficient(v);
        const double drag = c * (-v);
        const double force = (scheme == law::Scheme::Exponential)
            ? law::exponential_drag(drag, fo, law::relaxed_fraction(c * dt / m)) + fo
            : drag + fo;
        v += dt * force / m;                              // the two half kicks of a step
        ratio = (v - v_terminal) / previous;
        previous = v - v_terminal;
      }
      EXPECT_NEAR(ratio, law::terminal_deviation_factor(scheme, h, s), 1e-4)
          << law::scheme_name(scheme) << " " << h;
    }
  }
  EXPECT_LT(law::terminal_deviation_factor(law::Scheme::Exponential, 10.0, s), 0.0);
}

// The ratio the fix checks, (1 + s) h: it reaches the explicit limits where the linearised
// factor 1 - (1 + s) h reaches 0 (monotone) and -1 (unstable); s is clipped to [0, kSlopeMax].
TEST(Scheme, StabilityRatioIsWhereTheLinearisedFactorCrossesTheLimits)
{
  const law::StabilityLimits limits = law::stability_limits(law::Scheme::Explicit);
  for (double s : {0.0, 0.3, 0.5, 0.9}) {
    const double h_osc = limits.oscillating / (1.0 + s), h_unst = limits.unstable / (1.0 + s);
    EXPECT_NEAR(law::terminal_deviation_factor(law::Scheme::Explicit, h_osc, s), 0.0, 1e-12);
    EXPECT_NEAR(law::terminal_deviation_factor(law::Scheme::Explicit, h_unst, s), -1.0, 1e-12);
    EXPECT_EQ(law::classify(law::stability_ratio(0.99 * h_osc, s), limits),
              law::Stability::Monotone);
    EXPECT_EQ(law::classify(law::stability_ratio(1.01 * h_osc, s), limits),
              law::Stability::Oscillating);
    EXPECT_EQ(law::classify(law::stability_ratio(0.99 * h_unst, s), limits),
              law::Stability::Oscillating);
    EXPECT_EQ(law::classify(law::stability_ratio(1.01 * h_unst, s), limits),
              law::Stability::Unstable);
  }
  EXPECT_DOUBLE_EQ(law::stability_ratio(0.8, -0.4), 0.8);          // A falling with Re
  EXPECT_DOUBLE_EQ(law::stability_ratio(0.8, 3.0), 0.8 * (1.0 + law::kSlopeMax));
  EXPECT_DOUBLE_EQ(law::stability_ratio(0.8, NAN), 0.8);
}

TEST(Names, EverySchemeRoundTrips)
{
  ASSERT_EQ(law::kSchemeCount, 3);
  const char *const names[] = {"explicit", "frozen", "exponential"};
  const law::Scheme schemes[] = {law::Scheme::Explicit, law::Scheme::Frozen,
                                 law::Scheme::Exponential};
  for (int i = 0; i < law::kSchemeCount; ++i) {
    law::Scheme found = law::Scheme::Explicit;
    EXPECT_TRUE(law::scheme_from_name(names[i], found));
    EXPECT_EQ(found, schemes[i]);
    EXPECT_STREQ(law::scheme_name(schemes[i]), names[i]);
  }
  law::Scheme untouched = law::Scheme::Frozen;
  EXPECT_FALSE(law::scheme_from_name("implicit", untouched));
  EXPECT_EQ(untouched, law::Scheme::Frozen);
}

TEST(Names, TableFollowsTheEnum)
{
  ASSERT_EQ(law::kModelCount, 7);
  const char *const names[] = {"stokes", "schiller", "standard", "difelice", "ewy", "A1", "A2"};
  for (int i = 0; i < law::kModelCount; ++i) {
    EXPECT_STREQ(law::kModelNames[i], names[i]);
    EXPECT_STREQ(law::model_name(kAllModels[i]), names[i]);
  }
}
