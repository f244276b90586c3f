/* ----------------------------------------------------------------------
   nearbed: the stability checks of fix nearbed/drag (see nearbed_stability.h)
------------------------------------------------------------------------- */

#include "nearbed_stability.h"
#include "nearbed_format.h"

#include <cmath>

namespace nearbed {
namespace drag {

double law_slope(Model m, double h_over_d, double re, double eps, const Parameters &p)
{
  if (!(re > 0.0)) return 0.0;
  const double rel = 1e-3;
  const double lo = correction(m, h_over_d, re * (1.0 - rel), eps, p);
  const double hi = correction(m, h_over_d, re * (1.0 + rel), eps, p);
  return std::log(hi / lo) / std::log((1.0 + rel) / (1.0 - rel));
}

std::string ratio_text(const Stiffest &s, const char *held)
{
  if (!(s.slope > 0.0)) return format("%s = %g", held, s.dt_over_tau);
  return format("%s = %g and, with s = d ln A/d ln Re = %g at Re_p = %g, (1 + s) %s = %g", held,
                s.dt_over_tau, s.slope, s.re, held, s.ratio);
}

std::string unstable_step_message(Scheme scheme, const Stiffest &s, long long step, double dt,
                                  const double v[3])
{
  const StabilityLimits limits = stability_limits(scheme);
  return format("the explicit drag is unstable at step %lld: atom %lld has tau = m/(3 pi mu D A) "
                "= %g (A = %g), dt = %g gives %s, not below the limit %g of the scheme; velocity "
                "(%g, %g, %g); a stable time step is below %g", step, s.tag, s.tau, s.a, dt,
                ratio_text(s, "dt/tau").c_str(), limits.unstable, v[0], v[1], v[2],
                interval_at_limit(limits.unstable, s));
}

std::string unstable_message(Scheme scheme, const Stiffest &s, long steps, double dt)
{
  const StabilityLimits limits = stability_limits(scheme);
  const double stable = interval_at_limit(limits.unstable, s);
  if (scheme == Scheme::Frozen)
    return format("the frozen drag is unstable: atom %lld has tau = m/(3 pi mu D A) = %g (A = "
                  "%g), the run of N = %ld steps of dt = %g holds it for N dt = %g: %s, not below "
                  "the limit %g of the scheme; a stable run is shorter than %g", s.tag, s.tau,
                  s.a, steps, dt, steps * dt, ratio_text(s, "N dt/tau").c_str(), limits.unstable,
                  stable);
  return format("the %s drag is unstable: atom %lld has tau = m/(3 pi mu D A) = %g (A = %g), dt "
                "= %g gives %s, not below the limit %g of the scheme; a stable time step is below "
                "%g", scheme_name(scheme), s.tag, s.tau, s.a, dt, ratio_text(s, "dt/tau").c_str(),
                limits.unstable, stable);
}

std::string oscillating_message(Scheme scheme, const Stiffest &s, long steps, double dt,
                                const char *when)
{
  const StabilityLimits limits = stability_limits(scheme);
  const double monotone = interval_at_limit(limits.oscillating, s);
  const char *factor = (s.slope > 0.0) ? "(1 + s) " : "";
  if (scheme == Scheme::Frozen)
    return format("the frozen drag oscillates %s: atom %lld has tau = m/(3 pi mu D A) = %g (A = "
                  "%g), the run of N = %ld steps of dt = %g holds it for N dt = %g: %s, above the "
                  "limit %g: its velocity relative to the fluid changes sign every run (unstable "
                  "from %sN dt/tau = %g); a monotone run is shorter than %g", when, s.tag, s.tau,
                  s.a, steps, dt, steps * dt, ratio_text(s, "N dt/tau").c_str(),
                  limits.oscillating, factor, limits.unstable, monotone);
  return format("the explicit drag oscillates %s: atom %lld has tau = m/(3 pi mu D A) = %g (A = "
                "%g), dt = %g gives %s, above the limit %g: its velocity relative to the fluid "
                "changes sign every step (unstable from %sdt/tau = %g); a monotone time step is "
                "below %g", when, s.tag, s.tau, s.a, dt, ratio_text(s, "dt/tau").c_str(),
                limits.oscillating, factor, limits.unstable, monotone);
}

VelocityBound velocity_bound(double given, double fluid, double settling, double particle)
{
  const double sum = fluid + settling + particle;
  const double value = (given > 0.0) ? given
                       : (sum > 0.0) ? kVelocityBoundFactor * sum : HUGE_VAL;
  return VelocityBound{value, given, fluid, settling, particle};
}

std::string velocity_bound_text(const VelocityBound &b)
{
  if (b.given > 0.0) return format("vmax = %g (keyword vmax)", b.value);
  return format("vmax = %g = %g x (fluid speed %g + settling speed %g + particle speed %g at the "
                "run's start)", b.value, kVelocityBoundFactor, b.fluid, b.settling, b.particle);
}

}  // namespace drag
}  // namespace nearbed
