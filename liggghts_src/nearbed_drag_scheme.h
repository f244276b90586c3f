/* ----------------------------------------------------------------------
   nearbed: time integration of the drag in LIGGGHTS' velocity Verlet: the schemes of the fix's
   `scheme` keyword, their stability limits, and the drag of the exponential scheme.

   Description
     The drag relaxes the relative velocity w = v - u_f with the time
         tau = m / (3 pi mu D A) = m / c
     (the particle's own A, from its h/D, Re_p and eps). In LIGGGHTS' velocity Verlet
     (fix nve/sphere) the force f of a step is evaluated after the half kick and the drift, i.e.
     at the half-step velocity v(n+1/2), and it kicks the velocity twice by dt/2: to v(n+1) at
     the end of this step and to v(n+3/2) at the start of the next, so
         v(n+3/2) = v(n+1/2) + dt f / m.
     A run's setup evaluates f from the full-step velocity v(n) for the first half kick alone.
     With h = dt/tau, u_f, tau and the particle's other forces F_o (weight, buoyancy, pressure
     gradient, contacts) held fixed over the update:

     explicit: F = c U_r (U_r = u_f - v) at v(n+1/2):
         w(n+3/2) = (1 - h) w(n+1/2)
       (and the full-step velocities follow the same factor): monotone for h <= 1, changes sign
       every step (oscillates, still decaying) for 1 < h < 2, does not decay for h >= 2.

     frozen: F = c U_r evaluated once at a run's start and applied at every step of the run of
       N steps (CFDEMcoupling's couple/cfd/force over a coupling interval). Evaluated from the
       full-step v(n) (the setup, or the coupling's input change before a `run N pre no`), the
       2N half kicks give v(n+N) = v(n) + N dt (F + F_o)/m: the explicit update over the run's
       length T = N dt, w(n+N) = (1 - T/tau) w(n): the explicit limits 1 and 2, of T/tau.

     exponential: the drag that makes the kick dt (F + F_o)/m take v(n+1/2) to the exact
       solution of m dv/dt = c (u_f - v) + F_o over dt,
         v(n+3/2) = u_f + tau a + (v(n+1/2) - u_f - tau a) exp(-h),   a = F_o / m,
       i.e. the total force is the explicit one scaled by phi(h) = (1 - exp(-h))/h:
         F + F_o = phi(h) (c U_r + F_o),   F = phi(h) (c U_r + F_o) - F_o.
       The setup's force, which kicks by dt/2 alone, uses phi(h/2). Exact for fixed A, u_f and
       F_o: no overshoot, the terminal velocity of the force balance, at any h; no limit.
       F dt is the mean drag of the exact solution over the step, so the impulse stays the drag
       momentum the particle received.

     For a Re-dependent A these use the secant rate c(U_r). Linearised about the terminal
     velocity, with s = d ln A / d ln Re, the deviation from it is multiplied per update by
         explicit, frozen: 1 - (1 + s) h,    exponential: (1 + s) exp(-h) - s,
     so the explicit limits apply to (1 + s) h, and the exponential update is stable
     at any h for s < 1, i.e. wherever C_D = 24 A/Re falls with Re (s = 1 + d ln C_D/d ln Re):
     for the laws of nearbed_drag_law.h s grows with Re and stays below 0.98 up to Re = 1000;
     s = 1 in the Newton regime (C_D = 0.44 of schiller and ewy above Re 1000), where the update
     is marginal as h -> infinity. Above h = ln((1 + s)/s) it approaches the terminal velocity
     alternately from above and below. Without other forces w -> exp(-h) w keeps its sign.

   The limits live here, named once: the fix checks (1 + s) steps_held(scheme, N) dt / tau
   against stability_limits(scheme), s = d ln A / d ln Re at the particle's Re_p taken in
   [0, kSlopeMax] (stability_ratio()). The stability map of `nearbed bench stability`
   (docs/bench_stability.md) measured the explicit and frozen onsets there: with standard at
   Re_p = 100 (s = 0.50) the velocity oscillates from dt/tau = 0.92 ((1 + s) dt/tau = 1.37) and
   is left in a 2-cycle that does not decay at dt/tau = 1.38 ((1 + s) dt/tau = 2.06), where
   dt/tau alone is below both limits.
---------------------------------------------------------------------- */

#ifndef NEARBED_DRAG_SCHEME_H
#define NEARBED_DRAG_SCHEME_H

#include <cmath>
#include <cstring>

namespace nearbed {
namespace drag {

//- The schemes and the names of the fix's `scheme` keyword, in one list (as the models).
#define NEARBED_DRAG_SCHEMES(SCHEME)                                                        \
  SCHEME(Explicit, "explicit") SCHEME(Frozen, "frozen") SCHEME(Exponential, "exponential")

#define NEARBED_DRAG_SCHEME_ENUMERATOR(id, name) id,
#define NEARBED_DRAG_SCHEME_NAME(id, name) name,
//- How the drag is advanced in time.
enum class Scheme { NEARBED_DRAG_SCHEMES(NEARBED_DRAG_SCHEME_ENUMERATOR) };
constexpr const char *kSchemeNames[] = {NEARBED_DRAG_SCHEMES(NEARBED_DRAG_SCHEME_NAME)};
#undef NEARBED_DRAG_SCHEME_ENUMERATOR
#undef NEARBED_DRAG_SCHEME_NAME

constexpr int kSchemeCount = sizeof(kSchemeNames) / sizeof(kSchemeNames[0]);
static_assert(kSchemeCount == static_cast<int>(Scheme::Exponential) + 1,
              "one name per scheme, Exponential the last");

//- Look a scheme up by name; false if unknown.
inline bool scheme_from_name(const char *name, Scheme &s)
{
  for (int i = 0; i < kSchemeCount; ++i)
    if (std::strcmp(name, kSchemeNames[i]) == 0) { s = static_cast<Scheme>(i); return true; }
  return false;
}

inline const char *scheme_name(Scheme s) { return kSchemeNames[static_cast<int>(s)]; }

//- Limits of (interval held)/tau of a scheme: above `oscillating` the relative velocity changes
//  sign every update; at and above `unstable` it does not decay.
struct StabilityLimits {
  double oscillating;
  double unstable;
};

//- The explicit drag in velocity Verlet: the relative velocity is multiplied by 1 - dt/tau per step.
constexpr StabilityLimits kExplicitLimits = {1.0, 2.0};

//- The frozen drag: an explicit update over the run, 1 - N dt/tau per run of N steps.
constexpr StabilityLimits kFrozenLimits = {1.0, 2.0};

//- The exponential drag: exp(-dt/tau) per step, no limit.
constexpr StabilityLimits kExponentialLimits = {HUGE_VAL, HUGE_VAL};

inline StabilityLimits stability_limits(Scheme s)
{
  switch (s) {
    case Scheme::Frozen: return kFrozenLimits;
    case Scheme::Exponential: return kExponentialLimits;
    case Scheme::Explicit: break;
  }
  return kExplicitLimits;
}

//- Steps over which a scheme holds one evaluation of the drag: one, or the run's N steps
//  (frozen). The stability limits apply to steps_held dt / tau.
inline long steps_held(Scheme s, long run_steps)
{
  return s == Scheme::Frozen ? run_steps : 1;
}

//- Factor of the relative velocity per update held over ratio = (interval held)/tau, for fixed
//  u_f and tau and no other force: w(n+3/2) = factor w(n+1/2) (frozen: w(n+N) = factor w(n)).
inline double relaxation_factor(Scheme s, double ratio)
{
  return s == Scheme::Exponential ? std::exp(-ratio) : 1.0 - ratio;
}

//- Linearised factor of the deviation from the terminal velocity per update, for a drag
//  coefficient with s = d ln A / d ln Re evaluated at the relative velocity (the secant rate):
//  the map w -> w' has the slope 1 - (1 + s) h (explicit) or (1 + s) exp(-h) - s (exponential)
//  at its fixed point.
inline double terminal_deviation_factor(Scheme sc, double ratio, double s)
{
  return sc == Scheme::Exponential ? (1.0 + s) * std::exp(-ratio) - s : 1.0 - (1.0 + s) * ratio;
}

//- phi(h) = (1 - exp(-h))/h: the share of the explicit total force that the exponential
//  update applies (1 at h = 0, 1/h as h -> infinity).
inline double relaxed_fraction(double h)
{
  return h > 0.0 ? -std::expm1(-h) / h : 1.0;
}

//- One component of the exponential scheme's drag: the explicit drag c U_r, the particle's
//  other forces F_o (without this drag) and phi = relaxed_fraction(dt/tau): the drag that makes
//  the total force phi (c U_r + F_o).
inline double exponential_drag(double explicit_drag, double other_force, double phi)
{
  return phi * (explicit_drag + other_force) - other_force;
}

//- Upper bound of s = d ln A / d ln Re in the checks: C_D = 24 A/Re does not grow with Re for the
//  laws of nearbed_drag_law.h (s = 1 in the Newton regime). It lets the fix flag a step from
//  dt/tau alone, (1 + kSlopeMax) dt/tau > limit, and compute s only then.
constexpr double kSlopeMax = 1.0;

//- The ratio the limits apply to: (1 + s) times (interval held)/tau, s clipped to
//  [0, kSlopeMax] (a law whose A falls with Re is checked as a constant one; a NaN s as s = 0).
inline double stability_ratio(double ratio, double s)
{
  const double clipped = s > 0.0 ? (s < kSlopeMax ? s : kSlopeMax) : 0.0;
  return (1.0 + clipped) * ratio;
}

enum class Stability { Monotone, Oscillating, Unstable };

inline Stability classify(double ratio, const StabilityLimits &limits)
{
  if (!(ratio < limits.unstable)) return Stability::Unstable;  // NaN too
  if (ratio > limits.oscillating) return Stability::Oscillating;
  return Stability::Monotone;
}

//- Drag relaxation time tau = m / (3 pi mu D A) from the mass and the drag coefficient
//  3 pi mu D A of F = (3 pi mu D A) U_r.
inline double relaxation_time(double mass, double drag_coefficient)
{
  return mass / drag_coefficient;
}

}  // namespace drag
}  // namespace nearbed

#endif
