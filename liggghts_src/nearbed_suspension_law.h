/* ----------------------------------------------------------------------
   nearbed: the suspension's stress between neighbouring grains, as central dashpots.

   Boyer, Guazzelli & Pouliquen (2011, Phys. Rev. Lett. 107:188301) write the friction of a
   dense suspension as mu(J) = mu_c(J) + J + (5/2) phi_m J^(1/2), with phi(J) = phi_m / (1 +
   J^(1/2)): the contacts' part, the fluid's own stress and a hydrodynamic part which, with
   J^(1/2) = phi_m/phi - 1, is the stress of a viscosity
       eta_s = eta_f (5/2) phi / (1 - phi/phi_m)
   (at small phi Einstein's 5/2 phi). That part is the disturbance flow between the grains, which
   cells of a grain's size do not resolve. Its excess over Einstein's single-grain term,
       eta_p = eta_s - (5/2) phi eta_f = eta_f (5/2) phi (phi/phi_m) / (1 - phi/phi_m),
   is an interaction of neighbours (O(phi^2) as phi -> 0) and diverges as the packing jams; it is
   what these functions put between pairs of grains. Einstein's part is a grain in the fluid's
   strain, not a pair: it is left out (at phi = 0.5 it is 1/7 of eta_s).

   The dashpots: F_i = -c_ij ((v_i - v_j) . n) n on grain i from a neighbour j (n from j to i,
   -F_i on j), central, so momentum and angular momentum are kept, and objective (no force in a
   rigid rotation). In a uniform shear rate gamma_dot of an isotropic arrangement the pair's
   virial is c_ij gamma_dot r_ij^2 <n_x^2 n_z^2> = c_ij gamma_dot r_ij^2 / 15, so a grain of
   volume V_i at solid fraction phi_i (its share of the mixture V_i/phi_i) carries eta_p
   gamma_dot V_i/phi_i when c_i sum_j w_ij r_ij^2 = 30 eta_p V_i / phi_i; a pair takes the
   mean c_ij = w_ij (c_i + c_j)/2. The weight w falls from 1 at contact (and in an overlap) to 0
   at a gap `reach` R_eff, so that a pair enters and leaves the sum continuously.

   In a sheared bed the grains do not deform affinely: the contacts hold neighbours apart, and
   the relative motion of a near pair is mostly tangential (nearbed suspension-stress measures
   it). The dashpots may then act on the whole relative velocity, F_i = -c_ij (v_i - v_j): the
   grains' velocity field then feels the continuum's div (eta_p grad u) (the pair's virial in a
   shear is c_ij gamma_dot r^2 <n_z^2> = c_ij gamma_dot r^2 / 3, so c_i sum_j w r^2 = 6 eta_p
   V / phi), at the price of central forces: a rigid rotation of a pair is resisted as well,
   and the forces have no torques. Pure functions with no LIGGGHTS types: fix
   nearbed/lubrication and the unit tests call these.
---------------------------------------------------------------------- */

#ifndef NEARBED_SUSPENSION_LAW_H
#define NEARBED_SUSPENSION_LAW_H

namespace nearbed {
namespace suspension {

//- Boyer et al.'s maximum packing of their beads, phi_m = 0.585
constexpr double kDefaultMaxPacking = 0.585;

//- Default reach of the pairs, a gap over R_eff: 0.5 R_eff, a quarter of a diameter of equal
//  grains, holds the first shell of a packed bed (about 8 neighbours)
constexpr double kDefaultReach = 0.5;

//- Default cap of phi/phi_m: 0.95, eta_p = 28.5 eta_f in a bed at phi 0.6. A packed bed lies
//  above phi_m; the cap bounds the stiffness of its dashpots, where the grains barely shear.
constexpr double kDefaultCap = 0.95;

//- 2 / <n_x^2 n_z^2> of isotropic directions: the pair sum c_i sum_j w r^2 of a grain that
//  carries eta V/phi with central dashpots (see above)
constexpr double kIsotropicPairFactor = 30.0;

//- 2 / <n_z^2>: the same with dashpots on the whole relative velocity
constexpr double kIsotropicWholeFactor = 6.0;

struct Settings {
  bool whole = false;  // dashpots on the whole relative velocity (else its normal part)
  double max_packing = kDefaultMaxPacking;
  double reach = kDefaultReach;
  double cap = kDefaultCap;
};

//- eta_p = eta_f (5/2) phi x / (1 - x), x = min(phi/phi_m, cap); 0 for phi <= 0 and for NaN.
inline double pair_viscosity(double eta_f, double phi, const Settings &s)
{
  if (!(phi > 0.0)) return 0.0;
  double x = phi / s.max_packing;
  if (x > s.cap) x = s.cap;
  return eta_f * 2.5 * phi * x / (1.0 - x);
}

//- The pair's weight at a gap h (length) with R_eff: 1 at contact and in an overlap (h <= 0),
//  1 - h / (reach R_eff) up to the reach, 0 beyond it and for NaN.
inline double weight(double gap, double r_eff, const Settings &s)
{
  const double reach = s.reach * r_eff;
  if (!(gap < reach)) return 0.0;
  return gap <= 0.0 ? 1.0 : 1.0 - gap / reach;
}

//- A grain's dashpot coefficient per unit weight, c_i = 30 eta_p V / (phi sum_j w r^2) (6 with
//  `whole`); 0 for a grain with no neighbour in reach (sum 0) or no viscosity.
inline double grain_damping(double eta_p, double volume, double phi, double weighted_sum,
                            bool whole = false)
{
  if (!(eta_p > 0.0) || !(weighted_sum > 0.0)) return 0.0;
  const double factor = whole ? kIsotropicWholeFactor : kIsotropicPairFactor;
  return factor * eta_p * volume / (phi * weighted_sum);
}

//- The pair's coefficient, w (c_i + c_j) / 2.
inline double pair_damping(double w, double c_i, double c_j) { return 0.5 * w * (c_i + c_j); }

}  // namespace suspension
}  // namespace nearbed

#endif
