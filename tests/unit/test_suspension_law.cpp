// Unit tests of the suspension's dashpots in liggghts_src/nearbed_suspension_law.h: the pair
// viscosity against Boyer, Guazzelli & Pouliquen (2011) (mu(J)'s hydrodynamic part
// (5/2) phi_m J^1/2 P at phi(J) = phi_m / (1 + J^1/2), less Einstein's 5/2 phi), its limits and
// cap, the weight, and the factor 30: the virial of a grain's dashpots over isotropic directions
// carries eta V / phi, checked by quadrature over the sphere.

#include "nearbed_suspension_law.h"

#include <gtest/gtest.h>

#include <cmath>

namespace suspension = nearbed::suspension;

namespace {
const double kEta = 0.36;  // Pa s
}

// At phi = phi(J) Boyer et al.'s hydrodynamic stress (5/2) phi_m J^1/2 P with P = eta gamma_dot / J
// is eta_s gamma_dot, eta_s = (5/2) phi_m eta J^-1/2; the pairs carry eta_s less 5/2 phi eta.
TEST(SuspensionLaw, PairViscosityIsBoyersLessEinstein)
{
  suspension::Settings s;
  s.cap = 1.0 - 1e-12;  // not binding
  for (double J : {1e-4, 1e-3, 1e-2, 0.1, 1.0, 10.0}) {
    const double phi = s.max_packing / (1.0 + std::sqrt(J));
    const double boyer = 2.5 * s.max_packing * kEta / std::sqrt(J);
    EXPECT_NEAR(suspension::pair_viscosity(kEta, phi, s) + 2.5 * phi * kEta, boyer, 1e-12 * boyer)
        << "J = " << J;
  }
}

// As phi -> 0 the pairs' part vanishes as (5/2) phi^2 / phi_m (a pair interaction).
TEST(SuspensionLaw, DiluteLimitIsSecondOrder)
{
  suspension::Settings s;
  const double phi = 1e-4;
  const double expected = kEta * 2.5 * phi * phi / s.max_packing;
  EXPECT_NEAR(suspension::pair_viscosity(kEta, phi, s), expected, 2e-4 * expected);
}

// Above cap phi_m the ratio is held at the cap: at phi = 0.6 and cap 0.95, 2.5 0.6 19 = 28.5 eta.
TEST(SuspensionLaw, CapHoldsThePackedBed)
{
  suspension::Settings s;
  EXPECT_NEAR(suspension::pair_viscosity(kEta, 0.6, s), 28.5 * kEta, 1e-12);
  const double at_cap = s.cap * s.max_packing;
  EXPECT_NEAR(suspension::pair_viscosity(kEta, at_cap, s), kEta * 2.5 * at_cap * 19.0, 1e-12);
}

TEST(SuspensionLaw, NoViscosityWithoutGrains)
{
  suspension::Settings s;
  EXPECT_EQ(suspension::pair_viscosity(kEta, 0.0, s), 0.0);
  EXPECT_EQ(suspension::pair_viscosity(kEta, -0.1, s), 0.0);
  EXPECT_EQ(suspension::pair_viscosity(kEta, std::nan(""), s), 0.0);
}

// w: 1 at contact and in an overlap, linear to 0 at reach R_eff, 0 beyond and for NaN.
TEST(SuspensionLaw, Weight)
{
  suspension::Settings s;
  const double r_eff = 2.5e-4, reach = s.reach * r_eff;
  EXPECT_EQ(suspension::weight(0.0, r_eff, s), 1.0);
  EXPECT_EQ(suspension::weight(-1e-6, r_eff, s), 1.0);
  EXPECT_NEAR(suspension::weight(0.25 * reach, r_eff, s), 0.75, 1e-15);
  EXPECT_EQ(suspension::weight(reach, r_eff, s), 0.0);
  EXPECT_EQ(suspension::weight(2 * reach, r_eff, s), 0.0);
  EXPECT_EQ(suspension::weight(std::nan(""), r_eff, s), 0.0);
}

// A grain with c_i = grain_damping(...) on neighbours spread evenly over the sphere carries
// (1/2) sum_j c_i w r^2 n_x^2 n_z^2 = eta V / phi (the pair's half of each dashpot's virial):
// quadrature over a Fibonacci lattice of 20000 directions (<n_x^2 n_z^2> = 1/15 to 1e-4).
TEST(SuspensionLaw, IsotropicVirialCarriesTheViscosity)
{
  const int n = 20000;
  const double r = 1.1e-3, w = 0.6, volume = 6.97e-10, phi = 0.5, eta = 3.0;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  double sum_w_r2 = 0.0, moment = 0.0;
  for (int k = 0; k < n; ++k) {
    const double z = 1.0 - (2.0 * k + 1.0) / n;
    const double rho = std::sqrt(1.0 - z * z);
    const double x = rho * std::cos(golden * k);
    sum_w_r2 += w * r * r;
    moment += w * r * r * x * x * z * z;
  }
  const double c = suspension::grain_damping(eta, volume, phi, sum_w_r2);
  const double carried = 0.5 * c * moment;
  EXPECT_NEAR(carried, eta * volume / phi, 1e-4 * eta * volume / phi);
}

// With dashpots on the whole relative velocity a grain carries (1/2) sum_j c_i w r^2 n_z^2 in a
// shear (the x component of c dv = c gamma_dot r_z x against r_z): <n_z^2> = 1/3 gives 6.
TEST(SuspensionLaw, IsotropicVirialOfWholeDashpots)
{
  const int n = 20000;
  const double r = 1.1e-3, w = 0.6, volume = 6.97e-10, phi = 0.5, eta = 3.0;
  double sum_w_r2 = 0.0, moment = 0.0;
  for (int k = 0; k < n; ++k) {
    const double z = 1.0 - (2.0 * k + 1.0) / n;  // evenly in z: evenly over the sphere
    sum_w_r2 += w * r * r;
    moment += w * r * r * z * z;
  }
  const double c = suspension::grain_damping(eta, volume, phi, sum_w_r2, true);
  EXPECT_NEAR(0.5 * c * moment, eta * volume / phi, 1e-4 * eta * volume / phi);
  EXPECT_DOUBLE_EQ(suspension::grain_damping(eta, volume, phi, sum_w_r2, true) * 5.0,
                   suspension::grain_damping(eta, volume, phi, sum_w_r2, false));
}

TEST(SuspensionLaw, NoNeighboursNoDamping)
{
  EXPECT_EQ(suspension::grain_damping(1.0, 1e-9, 0.5, 0.0), 0.0);
  EXPECT_EQ(suspension::grain_damping(0.0, 1e-9, 0.5, 1e-6), 0.0);
  EXPECT_DOUBLE_EQ(suspension::pair_damping(0.5, 2.0, 4.0), 1.5);
}
