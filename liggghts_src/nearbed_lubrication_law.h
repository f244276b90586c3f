/* ----------------------------------------------------------------------
   nearbed: the normal squeeze-film (lubrication) force between two spheres, or a sphere and a
   plane wall, in a viscous fluid, and the tangential shear film beside it.

   The leading-order term of the normal resistance as the gap h closes (Cox & Brenner 1967,
   Chem. Eng. Sci. 22:1753; Brenner 1961 for the sphere and the wall),
       F = -6 pi mu R_eff^2 v_n / h,    R_eff = R1 R2 / (R1 + R2)  (R for a sphere and a wall),
   with v_n the normal relative velocity (negative when approaching), applied as the
   grain-resolved references do (Kempe & Froehlich 2012, J. Fluid Mech. 709:445, sec. 4;
   Biegert, Vowinckel & Meiburg 2017, J. Comput. Phys. 340:105, sec. 3): only the part
   1/h - 1/h_cut below a cut-off gap h_cut, so that the force vanishes continuously there, the
   gap held at a roughness length h_r below it (the asperities touch: the film gets no thinner),
   and no force at an overlap (the contact model acts alone). Gaps are in units of R_eff
   (eps = h / R_eff, the small parameter of the lubrication expansion). Pure functions with no
   LIGGGHTS types: the fix nearbed/lubrication and the unit tests call these.

   The shear film (optional): the leading, logarithmic term of the tangential resistance as the
   gap closes, for two spheres (Jeffrey & Onishi 1984, J. Fluid Mech. 139:261, Y^A_11:
   6 pi mu a1 4 beta (2 + beta + 2 beta^2) / (15 (1 + beta)^3) ln(1/xi), beta = a2/a1) and a
   sphere and a plane wall (beta -> infinity: 6 pi mu a (8/15) ln(a/h), Goldman, Cox & Brenner
   1967, Chem. Eng. Sci. 22:637), acting on the relative velocity of the two surfaces at the gap
   (translations and spins together, as pair lubricate of LAMMPS does), with the normal film's
   cut-off and roughness: ln(h_cut / max(h, h_r)).
---------------------------------------------------------------------- */

#ifndef NEARBED_LUBRICATION_LAW_H
#define NEARBED_LUBRICATION_LAW_H

#include <cmath>

namespace nearbed {
namespace lubrication {

//- 6 pi of the squeeze-film prefactor 6 pi mu R_eff^2 / h
constexpr double kSqueezePrefactor = 6.0 * M_PI;

//- Default cut-off gap over R_eff: up to eps = 0.1 the leading-order term is most of the exact
//  normal resistance (Cox & Brenner 1967: 1/eps + (1/5) ln(1/eps) + 0.971, 12.5 % more at 0.1),
//  and it is of the order of the references' cut-off (about one spacing of their grids).
constexpr double kDefaultCutoff = 0.1;

//- Default roughness gap over R_eff: 1e-3, the order of the roughness lengths of the
//  grain-resolved references (Kempe & Froehlich 2012; Biegert et al. 2017).
constexpr double kDefaultRoughness = 1e-3;

//- The film's settings, as gaps over R_eff: no force at or beyond `cutoff`, the gap held at
//  `roughness` below it (0 < roughness < cutoff).
struct Settings {
  double cutoff = kDefaultCutoff;
  double roughness = kDefaultRoughness;
  bool shear = false;  // the shear film beside the squeeze film
};

//- R_eff of two spheres, R1 R2 / (R1 + R2); a sphere and a wall have R_eff = R.
inline double effective_radius(double r1, double r2) { return r1 * r2 / (r1 + r2); }

//- The damping coefficient c of F = -c v_n for a gap h (length units) and R_eff:
//  c = 6 pi mu R_eff^2 (1/max(h, h_r) - 1/h_cut) for 0 <= h < h_cut, with h_r = roughness R_eff
//  and h_cut = cutoff R_eff; 0 at and beyond the cut-off and at an overlap (h < 0). NaN gives 0.
inline double damping(double mu, double r_eff, double gap, const Settings &s)
{
  const double h_cut = s.cutoff * r_eff;
  if (!(gap >= 0.0 && gap < h_cut)) return 0.0;
  const double h = gap > s.roughness * r_eff ? gap : s.roughness * r_eff;
  return kSqueezePrefactor * mu * r_eff * r_eff * (1.0 / h - 1.0 / h_cut);
}

//- The shear film's shape factor over 6 pi mu R_eff: Jeffrey & Onishi's Y^A_11 coefficient
//  a1 4 beta (2 + beta + 2 beta^2) / (15 (1 + beta)^3) written with R_eff, symmetric in the radii,
//  (4/15) (2 R1^2 + R1 R2 + 2 R2^2) / (R1 + R2)^2: 1/3 for equal spheres, 8/15 for the wall.
inline double shear_shape(double r1, double r2)
{
  const double sum = r1 + r2;
  return 4.0 / 15.0 * (2.0 * r1 * r1 + r1 * r2 + 2.0 * r2 * r2) / (sum * sum);
}

//- A sphere against a plane wall (R2 -> infinity).
constexpr double kShearShapeWall = 8.0 / 15.0;

//- The damping coefficient of the shear film, F_t = -c_t v_t on the relative surface velocity:
//  c_t = 6 pi mu R_eff shape ln(h_cut / max(h, h_r)) for 0 <= h < h_cut, 0 beyond, at an overlap
//  and for NaN (the cut-off and roughness of the squeeze film).
inline double shear_damping(double mu, double r_eff, double shape, double gap, const Settings &s)
{
  const double h_cut = s.cutoff * r_eff;
  if (!(gap >= 0.0 && gap < h_cut)) return 0.0;
  const double h = gap > s.roughness * r_eff ? gap : s.roughness * r_eff;
  return kSqueezePrefactor * mu * r_eff * shape * std::log(h_cut / h);
}

//- How much faster a tangential force at the surface changes the relative surface velocity than
//  a normal force the normal one: 1/m + R^2/I = 3.5/m for a solid sphere (I = 2/5 m R^2).
constexpr double kShearMobility = 3.5;

//- The relative velocity of the surfaces of sphere 1 (centre velocity v1, spin w1, radius r1)
//  and sphere 2 at the gap, n the unit normal from 2 to 1: the surface points are x1 - r1 n and
//  x2 + r2 n, so v1 - v2 - (r1 w1 + r2 w2) x n (a wall at rest: v2 = w2 = 0, r2 = 0); and its
//  part tangential to n.
inline void tangential_surface_velocity(const double v1[3], const double w1[3], double r1,
                                        const double v2[3], const double w2[3], double r2,
                                        const double n[3], double out[3])
{
  double s[3], rel[3];
  for (int d = 0; d < 3; ++d) s[d] = r1 * w1[d] + r2 * w2[d];
  rel[0] = v1[0] - v2[0] - (s[1] * n[2] - s[2] * n[1]);
  rel[1] = v1[1] - v2[1] - (s[2] * n[0] - s[0] * n[2]);
  rel[2] = v1[2] - v2[2] - (s[0] * n[1] - s[1] * n[0]);
  const double along = rel[0] * n[0] + rel[1] * n[1] + rel[2] * n[2];
  for (int d = 0; d < 3; ++d) out[d] = rel[d] - along * n[d];
}

//- The torque on a sphere of radius r from a force F at its surface point x - r n:
//  (-r n) x F.
inline void surface_torque(double r, const double n[3], const double f[3], double out[3])
{
  out[0] = -r * (n[1] * f[2] - n[2] * f[1]);
  out[1] = -r * (n[2] * f[0] - n[0] * f[2]);
  out[2] = -r * (n[0] * f[1] - n[1] * f[0]);
}

//- The force on sphere 1 along the unit normal n from sphere 2 (or the wall) to sphere 1,
//  F = -c v_n, v_n = (v1 - v2) . n: it resists approach (v_n < 0) and separation alike. Sphere 2
//  receives -F.
inline double normal_force(double c, double v_n) { return -c * v_n; }

//- The power of a film force on the pair's normal relative velocity, -F v_n (the kinetic
//  energy it takes per unit time): c v_n^2 >= 0 for the force -c v_n.
inline double film_power(double force, double v_n) { return -force * v_n; }

//- The largest damping a film reaches, at the roughness, over R_eff: c_max = 6 pi mu R_eff
//  (1/roughness - 1/cutoff).
inline double max_damping_per_radius(double mu, const Settings &s)
{
  return kSqueezePrefactor * mu * (1.0 / s.roughness - 1.0 / s.cutoff);
}

//- The largest c dt / m* of any film of a particle with at most `radius_over_mass` = R/m over
//  the moving particles (m* = m1 m2/(m1 + m2) of two moving spheres, m of a sphere against a
//  wall or a particle that does not move). R_eff (1/m1 + 1/m2) is a weighted mean of R1/m1 and
//  R2/m2, so R/m bounds every pair; equal spheres and the wall reach it. The explicit step of
//  the film, v_n <- (1 - c dt/m*) v_n, keeps the approach an approach (no rebound the film
//  would cause) for c dt/m* <= 1, and is unstable beyond 2.
inline double step_ratio(double mu, const Settings &s, double dt, double radius_over_mass)
{
  return max_damping_per_radius(mu, s) * dt * radius_over_mass;
}

//- The film's load on a particle over a step, D_i = (dt/m_i) sum of c over its films (0 for a
//  particle that no integrator moves). The implicit step applies to each film
//      c_step = c / (1 + D_i + D_j)   (D_j = 0 for the wall and a static particle),
//  which for a lone film is the backward-Euler step of m* dv_n/dt = -c v_n:
//  v_n <- v_n / (1 + c dt/m*), since c dt/m* = c dt/m_i + c dt/m_j = D_i + D_j; it never turns
//  an approach into a rebound, however stiff the film. With many films, the largest rate of the
//  films' damping, max over v of (sum_films c_step (dv . n)^2) / (v . M v), is at most
//  2 max_i (dt/m_i) sum_j c_step,ij / dt (|dv . n|^2 <= 2 (|v_i|^2 + |v_j|^2)), and
//  (dt/m_i) sum_j c_step,ij <= D_i / (1 + D_i) < 1: the step stays stable (each mode's factor
//  above -1) at any roughness and time step. Films that the step resolves (D << 1) keep c.
//  The force -c_step v_film acts on the normal relative velocity that the step would give the
//  pair without the film, v_film = v_n + dt a_n (a_n = (f_i/m_i - f_j/m_j) . n of the other
//  forces): then a lone film under a force F is backward Euler of m* dv/dt = F - c v, whose
//  steady creep v = F/c it keeps at any c dt/m* (with v_n alone it would creep (1 + D_i + D_j)
//  times too fast: a grain pressed onto another would reach contact that much sooner).
inline double implicit_damping(double c, double load_i, double load_j)
{
  return c / (1.0 + load_i + load_j);
}

//- The exponential step: the exact step of a lone film under a steady other force,
//  m* dv/dt = m* a_n - c v  ->  v(dt) = v_n e^-x + (m* a_n / c)(1 - e^-x),  x = c dt/m*,
//  is the force  -c (phi(x) v_n + psi(x) dt a_n),  phi = (1 - e^-x)/x,  psi = (x - 1 + e^-x)/x^2;
//  with many films x = D_i + D_j (the loads above, exact for a lone film). Its part on v_n is
//  bounded as the implicit one's: (dt/m_i) sum_j c phi(D_i + D_j) <= 1 - e^-D_i < 1 (phi falls
//  with x), stable at any c dt/m*; it decays a resolved film as e^-x where backward Euler gives
//  1/(1 + x) (0.37 against 0.5 at x = 1), and keeps the steady creep a_n m*/c.
struct ExponentialFactors { double phi, psi; };

inline ExponentialFactors exponential_factors(double x)
{
  if (x < 1e-4) {  // the series: x - 1 + e^-x cancels to x^2/2 - x^3/6
    return {1.0 - x / 2.0 + x * x / 6.0, 0.5 - x / 6.0 + x * x / 24.0};
  }
  const double em1 = std::expm1(-x);  // e^-x - 1
  return {-em1 / x, (x + em1) / (x * x)};
}

//- The normal relative velocity the implicit film acts on: v_n + dt a_n.
inline double film_velocity(double v_n, double dt, double a_n) { return v_n + dt * a_n; }

//- The force of one film (as normal_force) by the implicit step: -c_step (v_n + dt a_n).
inline double implicit_force(double c, double v_n, double dt, double a_n, double load_i,
                             double load_j)
{
  return normal_force(implicit_damping(c, load_i, load_j), film_velocity(v_n, dt, a_n));
}

//- The force of one film by the exponential step: -c (phi v_n + psi dt a_n), x = D_i + D_j.
inline double exponential_force(double c, double v_n, double dt, double a_n, double load_i,
                                double load_j)
{
  const ExponentialFactors e = exponential_factors(load_i + load_j);
  return -c * (e.phi * v_n + e.psi * dt * a_n);
}

//- A film's force by a stable step as two coefficients, F = -(on_velocity v + on_acceleration
//  dt a): the implicit step's c_step and c_step, the exponential step's c phi(x) and c psi(x).
struct StepCoefficients { double on_velocity, on_acceleration; };

//- The force of such coefficients on a relative velocity v (normal, or one component of the
//  tangential one) with the other forces' acceleration a: -(on_velocity v + on_acceleration dt a).
inline double step_force(StepCoefficients co, double v, double dt, double a)
{
  return -(co.on_velocity * v + co.on_acceleration * dt * a);
}

inline StepCoefficients implicit_coefficients(double c, double load_i, double load_j)
{
  const double c_step = implicit_damping(c, load_i, load_j);
  return {c_step, c_step};
}

inline StepCoefficients exponential_coefficients(double c, double load_i, double load_j)
{
  const ExponentialFactors e = exponential_factors(load_i + load_j);
  return {c * e.phi, c * e.psi};
}

//- The shear film's step. Its loads are its own, D_t = (dt/m) sum of kShearMobility c_t (a lone
//  shear film is then backward Euler, or exact, of its surface velocity's decay, whatever the
//  squeeze film beside it does), and its coefficients are capped at those of the pair's squeeze
//  film over kShearMobility. Why the cap keeps the step stable: a pair's dissipation
//  c_n (dv . n)^2 + c_t |v_t|^2 is at most 2 max(c_n, 3.5 c_t) times the sum over the pair of
//  (m |v|^2 + I |w|^2)/m ((|v_i| + R_i |w_i|)^2 <= (3.5/m_i)(m_i |v_i|^2 + I_i |w_i|^2)), so
//  with 3.5 c_t,step <= c_n,step the squeeze films' bound (implicit_damping) holds for both
//  together.
//  A lone film never reaches the cap where c_n >= 3.5 c_t, which holds at every gap for cut-offs
//  up to 0.53 R_eff (c_n / (3.5 c_t) falls with the gap to 1/(3.5 shape cutoff) at the cut-off);
//  it binds for the weak films of a particle whose other films are stiff.
inline StepCoefficients capped_shear_coefficients(StepCoefficients shear,
                                                  StepCoefficients squeeze)
{
  const double limit = squeeze.on_velocity / kShearMobility;
  if (!(shear.on_velocity > limit)) return shear;
  const double scale = limit / shear.on_velocity;
  return {shear.on_velocity * scale, shear.on_acceleration * scale};
}

//- The smallest roughness (over R_eff) whose step ratio is `ratio` at this dt and R/m.
inline double roughness_for_ratio(double mu, double cutoff, double dt, double radius_over_mass,
                                  double ratio)
{
  return 1.0 / (ratio / (kSqueezePrefactor * mu * dt * radius_over_mass) + 1.0 / cutoff);
}

}  // namespace lubrication
}  // namespace nearbed

#endif
