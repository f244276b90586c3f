/* ----------------------------------------------------------------------
   nearbed: the stability checks of fix nearbed/drag, as pure functions (no LIGGGHTS types)

   Description
     The fix checks the time integration of the drag (nearbed_drag_scheme.h) at every run's
     start and, with scheme explicit, at every step whose dt/tau could pass the oscillation
     limit: it looks for the particle with the largest stability ratio (1 + s) T/tau (T the
     interval over which one evaluation of the drag is held, s = d ln A / d ln Re at the
     particle's Re_p), stops when that ratio reaches the scheme's unstable limit and warns when
     it passes the oscillation limit. A velocity bound catches the motion that is unstable for
     other reasons (contacts): vmax, or kVelocityBoundFactor times the largest speeds of the
     run's start. Here are the search for that particle, the slope s, the bound and the
     messages; the fix gathers the particles, reduces over the ranks and stops or warns.

   The intervals the messages give follow from the linearised update of the deviation from the
   terminal velocity, 1 - (1 + s) T/tau (explicit, frozen): it is 0 at T = tau/(1 + s) (the
   longest monotone interval, limit 1) and -1 at T = 2 tau/(1 + s) (the longest stable one,
   limit 2).
---------------------------------------------------------------------- */

#ifndef NEARBED_STABILITY_H
#define NEARBED_STABILITY_H

#include "nearbed_drag_law.h"
#include "nearbed_drag_scheme.h"

#include <string>

namespace nearbed {
namespace drag {

//- The particle with the largest stability ratio (1 + s) T/tau: T/tau, tau, A, s (clipped as in
//  the ratio), Re_p, the ratio, its tag and local index (-1 when not known here).
struct Stiffest {
  double dt_over_tau, tau, a, slope, re, ratio;
  long long tag;
  int index;
};

constexpr Stiffest kNoStiffest = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0, -1};

//- s = d ln A / d ln Re of model m at (h/D, Re_p, eps), by a central difference over Re +- 0.1 %;
//  0 at Re_p = 0 (and for a Re_p that is not a positive number).
double law_slope(Model m, double h_over_d, double re, double eps, const Parameters &p);

//- The search for the stiffest of the particles offered, over an interval held T with the
//  scheme's oscillation limit: a particle's s is asked for only where it can matter, when
//  (1 + kSlopeMax) T/tau passes both the stiffest so far and the limit (below the limit,
//  whatever s is, nothing is reported: every run start of a coupled run comes here).
class StiffestSearch {
 public:
  StiffestSearch(double interval, double oscillating)
    : interval_(interval), oscillating_(oscillating), stiffest_(kNoStiffest) {}

  //- A particle with r = T/tau, its A, Re_p, tag and local index; slope() gives its
  //  d ln A / d ln Re.
  template <class Slope>
  void offer(double r, double a, double re, long long tag, int index, Slope slope)
  {
    const double r_max = stability_ratio(r, kSlopeMax);
    if (!(r_max > stiffest_.ratio)) return;
    const double s = (r_max > oscillating_) ? stability_ratio(1.0, slope()) - 1.0 : 0.0;
    const double ratio = stability_ratio(r, s);
    if (ratio > stiffest_.ratio)
      stiffest_ = Stiffest{r, interval_ / r, a, s, re, ratio, tag, index};
  }

  const Stiffest &stiffest() const { return stiffest_; }

 private:
  double interval_, oscillating_;
  Stiffest stiffest_;
};

//- The interval held at which the stiffest particle's ratio reaches `limit`: limit tau/(1 + s).
inline double interval_at_limit(double limit, const Stiffest &s)
{
  return limit * s.tau / (1.0 + s.slope);
}

//- "<held> = r" (held "dt/tau" or "N dt/tau"), and with s > 0 what s makes of it.
std::string ratio_text(const Stiffest &s, const char *held);

//- The explicit drag unstable at a step of a run: the stiffest particle, its velocity v, the
//  step and dt.
std::string unstable_step_message(Scheme scheme, const Stiffest &s, long long step, double dt,
                                  const double v[3]);

//- The drag unstable at a run's start: a run of `steps` steps of dt.
std::string unstable_message(Scheme scheme, const Stiffest &s, long steps, double dt);

//- The drag oscillating `when` ("at the run's start", "during the run").
std::string oscillating_message(Scheme scheme, const Stiffest &s, long steps, double dt,
                                const char *when);

//- Default velocity bound: this many times the sum of the largest fluid speed, the largest
//  Stokes settling speed and the largest particle speed at the run's setup.
constexpr double kVelocityBoundFactor = 10.0;

//- The velocity bound of a run: the bound (HUGE_VAL: none), the keyword's value (0: derived)
//  and the largest speeds of the run's start it is derived from.
struct VelocityBound {
  double value, given;
  double fluid, settling, particle;
};

//- vmax if given (> 0), else kVelocityBoundFactor (fluid + settling + particle), none when that
//  sum is zero.
VelocityBound velocity_bound(double given, double fluid, double settling, double particle);

//- What a particle's |u_f - v|^2 is compared with: |v| <= |u_f| + |u_f - v|, so a particle
//  beyond the bound has a relative speed beyond the bound less the largest fluid speed
//  (0 when the fluid is faster than the bound; infinite with no bound).
inline double relative_bound2(const VelocityBound &b)
{
  const double relative = b.value - b.fluid;
  return relative > 0.0 ? relative * relative : 0.0;
}

//- "vmax = V (keyword vmax)" or "vmax = V = 10 x (fluid speed ... at the run's start)"
std::string velocity_bound_text(const VelocityBound &b);

}  // namespace drag
}  // namespace nearbed

#endif
