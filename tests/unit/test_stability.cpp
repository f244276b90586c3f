// Unit tests of the stability checks of fix nearbed/drag (liggghts_src/nearbed_stability.h): the
// slope s = d ln A / d ln Re, the search for the stiffest particle, the intervals and messages it
// gives, and the velocity bound. Expected values are computed by hand (steps in comments), from
// the laws' derivatives, or from the explicit relaxation of one particle towards its terminal
// velocity.

#include "nearbed_stability.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace law = nearbed::drag;
using law::Model;

namespace {

// Schiller & Naumann (1933), A = 1 + 0.15 Re^0.687: d ln A / d ln Re = 0.687 (A - 1) / A.
double schiller_slope(double re)
{
  const double inertial = law::kSchillerCoeff * std::pow(re, law::kSchillerExponent);
  return law::kSchillerExponent * inertial / (1.0 + inertial);
}

}  // namespace

// Stokes drag (A = 1) does not depend on Re; neither does anything at Re_p = 0.
TEST(LawSlope, ZeroWhereANeedNotChange)
{
  const law::Parameters p;
  EXPECT_EQ(law::law_slope(Model::Stokes, 0.5, 37.0, 1.0, p), 0.0);
  for (Model m : {Model::Schiller, Model::Standard, Model::A2}) {
    EXPECT_EQ(law::law_slope(m, 0.7, 0.0, 1.0, p), 0.0);
    EXPECT_EQ(law::law_slope(m, 0.7, NAN, 1.0, p), 0.0);
    EXPECT_EQ(law::law_slope(m, 0.7, -1.0, 1.0, p), 0.0);
  }
}

// The central difference against the derivative of Schiller & Naumann's law, written out by
// hand: at Re = 100, 100^0.687 = 23.659, 0.15 x 23.659 = 3.5489, s = 0.687 x 3.5489 / 4.5489
// = 0.5360. Above Re = 1000 C_D is constant (A = 0.44 Re/24): s = 1.
TEST(LawSlope, SchillerNaumannByHand)
{
  const law::Parameters p;
  EXPECT_NEAR(law::law_slope(Model::Schiller, 1.0, 100.0, 1.0, p), 0.5360, 1e-4);
  for (double re : {0.01, 1.0, 10.0, 100.0, 900.0})
    EXPECT_NEAR(law::law_slope(Model::Schiller, 1.0, re, 1.0, p), schiller_slope(re), 1e-6) << re;
  EXPECT_NEAR(law::law_slope(Model::Schiller, 1.0, 5000.0, 1.0, p), 1.0, 1e-9);
}

// Xie et al. (2023) eq. (7): A1 = f(h/D) g(Re), so the wall factor leaves d ln A/d ln Re that of
// Cheng's g (model standard) at every height.
TEST(LawSlope, WallFactorOfA1LeavesChengsSlope)
{
  const law::Parameters p;
  for (double hd : {0.5, 0.8, 3.0})
    for (double re : {0.5, 20.0, 300.0})
      EXPECT_NEAR(law::law_slope(Model::A1, hd, re, 1.0, p),
                  law::law_slope(Model::Standard, 5.0, re, 1.0, p), 1e-12) << hd << " " << re;
}

// The search over particles offered with r = T/tau, at T = 1e-3 and the explicit limit 1; the
// ratio is (1 + s) r with s clipped to [0, 1]. By hand:
//   tag 1: r 0.4, (1 + 1) 0.4 = 0.8 below the limit: s not asked, ratio 0.4
//   tag 2: r 0.9, s 0.5: ratio 1.35
//   tag 3: r 1.0, s 0: ratio 1.0 < 1.35, kept out
//   tag 4: r 0.6: (1 + 1) 0.6 = 1.2 < 1.35 whatever s is: s not asked
//   tag 5: r 0.7, s 3 clipped to 1: ratio 1.4, the stiffest, tau = 1e-3/0.7
//   tag 6: r 0.75, (1 + 1) 0.75 = 1.5 > 1.4: s asked, -0.2 clipped to 0: ratio 0.75, kept out
TEST(StiffestSearch, LargestRatioWithSAskedOnlyWhereItCanMatter)
{
  law::StiffestSearch search(1e-3, law::stability_limits(law::Scheme::Explicit).oscillating);
  int asked = 0;
  auto slope = [&asked](double s) { return [&asked, s] { ++asked; return s; }; };
  search.offer(0.4, 1.1, 2.0, 1, 0, slope(0.3));
  EXPECT_EQ(asked, 0);
  EXPECT_EQ(search.stiffest().tag, 1);
  EXPECT_EQ(search.stiffest().slope, 0.0);
  EXPECT_EQ(search.stiffest().ratio, 0.4);
  search.offer(0.9, 1.5, 50.0, 2, 1, slope(0.5));
  search.offer(1.0, 1.2, 5.0, 3, 2, slope(0.0));
  search.offer(0.6, 1.9, 80.0, 4, 3, slope(3.0));
  EXPECT_EQ(asked, 2);
  EXPECT_EQ(search.stiffest().tag, 2);
  EXPECT_DOUBLE_EQ(search.stiffest().ratio, 1.35);
  search.offer(0.7, 2.5, 900.0, 5, 4, slope(3.0));
  search.offer(0.75, 1.0, 1.0, 6, 5, slope(-0.2));
  EXPECT_EQ(asked, 4);
  const law::Stiffest &s = search.stiffest();
  EXPECT_EQ(s.tag, 5);
  EXPECT_EQ(s.index, 4);
  EXPECT_EQ(s.dt_over_tau, 0.7);
  EXPECT_DOUBLE_EQ(s.tau, 1e-3 / 0.7);
  EXPECT_EQ(s.a, 2.5);
  EXPECT_EQ(s.re, 900.0);
  EXPECT_EQ(s.slope, 1.0);
  EXPECT_DOUBLE_EQ(s.ratio, 1.4);
}

// Nothing offered, or nothing above zero: the search reports no particle.
TEST(StiffestSearch, NoParticle)
{
  law::StiffestSearch search(1e-3, 1.0);
  EXPECT_EQ(search.stiffest().index, -1);
  EXPECT_EQ(search.stiffest().ratio, 0.0);
  search.offer(0.0, 1.0, 0.0, 7, 0, [] { return 0.0; });
  EXPECT_EQ(search.stiffest().index, -1);
}

// The intervals the messages give, against the explicit relaxation of one glass bead (D 1 mm,
// 2650 kg/m^3, in water) with Schiller & Naumann's drag under a constant other force F_o that
// holds it at Re_p = 100: m dw/dt = F_o - 3 pi mu D A(Re) w, kicked by dt per step as velocity
// Verlet does (nearbed_drag_scheme.h). A deviation from the terminal velocity decays below the
// stable interval 2 tau/(1 + s) and grows above it, keeps its sign below the monotone interval
// tau/(1 + s) and alternates above it; dt/tau alone (1.33 at 1.02 x the stable interval) would
// call the step stable. The particle is offered at dt = tau, where its s is asked for.
TEST(StabilityIntervals, ExplicitRelaxationOfABeadAtRe100)
{
  const double rho_f = 1000.0, nu = 1e-6, d = 1e-3, rho_p = 2650.0, re_terminal = 100.0;
  const law::FluidScales fluid = law::fluid_scales(rho_f, nu);
  const double m = rho_p * M_PI / 6.0 * d * d * d;
  const double c0 = law::stokes_coefficient(fluid, d);
  const double w_terminal = re_terminal * nu / d;
  const double fo = c0 * law::schiller_naumann(re_terminal) * w_terminal;
  const double tau = m / (c0 * law::schiller_naumann(re_terminal));

  const law::Parameters p;
  law::StiffestSearch search(tau, law::stability_limits(law::Scheme::Explicit).oscillating);
  search.offer(1.0, law::schiller_naumann(re_terminal), re_terminal, 1, 0,
               [&] { return law::law_slope(Model::Schiller, 1.0, re_terminal, 1.0, p); });
  const law::Stiffest &s = search.stiffest();
  EXPECT_EQ(s.tau, tau);
  EXPECT_NEAR(s.slope, schiller_slope(re_terminal), 1e-6);
  const law::StabilityLimits limits = law::stability_limits(law::Scheme::Explicit);
  const double stable = law::interval_at_limit(limits.unstable, s);
  const double monotone = law::interval_at_limit(limits.oscillating, s);
  EXPECT_NEAR(stable, 2.0 * monotone, 1e-15);
  EXPECT_NEAR(1.02 * stable / tau, 1.33, 0.01);

  // deviations from the terminal velocity over `steps` steps of dt, starting at `start` of it
  auto deviations = [&](double dt, int steps, double start) {
    std::vector<double> dev;
    double w = w_terminal * (1.0 + start);
    for (int k = 0; k < steps; ++k) {
      const double a = law::schiller_naumann(law::reynolds(fluid, std::fabs(w), d));
      w += dt * (fo - c0 * a * w) / m;
      dev.push_back(w - w_terminal);
    }
    return dev;
  };
  // 0.98 x stable: |1 - 1.96| = 0.96 per step, 0.96^200 = 3e-4; 1.02 x: 1.04^200 = 2.5e3
  const double start = 1e-6;
  EXPECT_LT(std::fabs(deviations(0.98 * stable, 200, start).back()), 1e-3 * start * w_terminal);
  EXPECT_GT(std::fabs(deviations(1.02 * stable, 200, start).back()), 1e3 * start * w_terminal);
  // 0.98 x monotone: factor +0.02, 1.02 x: -0.02 (4 steps: the deviation stays far above the
  // rounding of w)
  for (double f : {0.98, 1.02}) {
    const std::vector<double> dev = deviations(f * monotone, 4, 1e-4);
    for (int k = 1; k < 4; ++k)
      EXPECT_EQ(dev[k] * dev[k - 1] > 0.0, f < 1.0) << f << " step " << k;
  }
}

// "<held> = r", and with s > 0 what s makes of it; the values are printed with %g.
TEST(StabilityMessages, RatioText)
{
  const law::Stiffest plain = {1.5, 2e-3, 1.2, 0.0, 0.0, 1.5, 3, 0};
  EXPECT_EQ(law::ratio_text(plain, "dt/tau"), "dt/tau = 1.5");
  const law::Stiffest sloped = {1.2, 2e-3, 3.0, 0.5, 100.0, 1.8, 3, 0};
  EXPECT_EQ(law::ratio_text(sloped, "N dt/tau"),
            "N dt/tau = 1.2 and, with s = d ln A/d ln Re = 0.5 at Re_p = 100, "
            "(1 + s) N dt/tau = 1.8");
}

// The messages word for word (doc/fix_nearbed_drag.txt, "Errors and warnings"), for a particle
// with tau = 2e-3, A = 3, s = 0.5: stable below 2 x 2e-3/1.5 = 0.00266667, monotone below
// 2e-3/1.5 = 0.00133333; frozen, a run of 50 steps of 1e-4 holds it for 0.005.
TEST(StabilityMessages, UnstableAndOscillating)
{
  const law::Stiffest s = {1.5, 2e-3, 3.0, 0.5, 100.0, 2.25, 42, 0};
  EXPECT_EQ(law::unstable_message(law::Scheme::Explicit, s, 1, 3e-3),
            "the explicit drag is unstable: atom 42 has tau = m/(3 pi mu D A) = 0.002 (A = 3), "
            "dt = 0.003 gives dt/tau = 1.5 and, with s = d ln A/d ln Re = 0.5 at Re_p = 100, "
            "(1 + s) dt/tau = 2.25, not below the limit 2 of the scheme; a stable time step is "
            "below 0.00266667");
  EXPECT_EQ(law::unstable_message(law::Scheme::Frozen, s, 50, 1e-4),
            "the frozen drag is unstable: atom 42 has tau = m/(3 pi mu D A) = 0.002 (A = 3), the "
            "run of N = 50 steps of dt = 0.0001 holds it for N dt = 0.005: N dt/tau = 1.5 and, "
            "with s = d ln A/d ln Re = 0.5 at Re_p = 100, (1 + s) N dt/tau = 2.25, not below the "
            "limit 2 of the scheme; a stable run is shorter than 0.00266667");
  const double v[3] = {0.25, 0.0, -1.5};
  EXPECT_EQ(law::unstable_step_message(law::Scheme::Explicit, s, 1200, 3e-3, v),
            "the explicit drag is unstable at step 1200: atom 42 has tau = m/(3 pi mu D A) = "
            "0.002 (A = 3), dt = 0.003 gives dt/tau = 1.5 and, with s = d ln A/d ln Re = 0.5 at "
            "Re_p = 100, (1 + s) dt/tau = 2.25, not below the limit 2 of the scheme; velocity "
            "(0.25, 0, -1.5); a stable time step is below 0.00266667");
  const law::Stiffest o = {1.2, 2e-3, 3.0, 0.0, 0.0, 1.2, 7, 0};
  EXPECT_EQ(law::oscillating_message(law::Scheme::Explicit, o, 1, 2.4e-3, "during the run"),
            "the explicit drag oscillates during the run: atom 7 has tau = m/(3 pi mu D A) = "
            "0.002 (A = 3), dt = 0.0024 gives dt/tau = 1.2, above the limit 1: its velocity "
            "relative to the fluid changes sign every step (unstable from dt/tau = 2); a "
            "monotone time step is below 0.002");
  EXPECT_EQ(law::oscillating_message(law::Scheme::Frozen, s, 50, 1e-4, "at the run's start"),
            "the frozen drag oscillates at the run's start: atom 42 has tau = m/(3 pi mu D A) = "
            "0.002 (A = 3), the run of N = 50 steps of dt = 0.0001 holds it for N dt = 0.005: "
            "N dt/tau = 1.5 and, with s = d ln A/d ln Re = 0.5 at Re_p = 100, (1 + s) N dt/tau = "
            "2.25, above the limit 1: its velocity relative to the fluid changes sign every run "
            "(unstable from (1 + s) N dt/tau = 2); a monotone run is shorter than 0.00133333");
}

// vmax when given; else 10 x (0.5 + 0.25 + 0.125) = 8.75, and |u_f - v| is held below
// 8.75 - 0.5 = 8.25 (8.25^2 = 68.0625); no bound when every speed is zero.
TEST(VelocityBound, GivenDerivedOrNone)
{
  const law::VelocityBound given = law::velocity_bound(2.5, 0.5, 0.25, 0.125);
  EXPECT_EQ(given.value, 2.5);
  EXPECT_EQ(law::velocity_bound_text(given), "vmax = 2.5 (keyword vmax)");
  EXPECT_EQ(law::relative_bound2(given), 4.0);

  const law::VelocityBound derived = law::velocity_bound(0.0, 0.5, 0.25, 0.125);
  EXPECT_EQ(derived.value, 8.75);
  EXPECT_EQ(law::relative_bound2(derived), 68.0625);
  EXPECT_EQ(law::velocity_bound_text(derived),
            "vmax = 8.75 = 10 x (fluid speed 0.5 + settling speed 0.25 + particle speed 0.125 at "
            "the run's start)");

  const law::VelocityBound none = law::velocity_bound(0.0, 0.0, 0.0, 0.0);
  EXPECT_EQ(none.value, HUGE_VAL);
  EXPECT_EQ(law::relative_bound2(none), HUGE_VAL);

  // a fluid faster than the bound: every particle is checked (relative speed bound 0)
  EXPECT_EQ(law::relative_bound2(law::velocity_bound(0.1, 0.5, 0.0, 0.0)), 0.0);
}
