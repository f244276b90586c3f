/* ----------------------------------------------------------------------
   nearbed: C interface to the drag laws of nearbed_drag_law.h, so that Python (ctypes) evaluates
   the scalar laws that define the fix's (the fix evaluates them over packed arrays, on AVX2 with
   the vector exp/log: equal to a few units in the last place), and to what the fix and the
   coupling share (nearbed_exchange.h). Built as libnearbed_drag.so.
---------------------------------------------------------------------- */

#include "nearbed_drag_law.h"
#include "nearbed_exchange.h"

#include <cmath>
#include <cstring>

namespace law = nearbed::drag;

extern "C" {

//- Number of models and the name of model i (the fix's `model` keyword), NULL when out of range.
int nearbed_model_count() { return law::kModelCount; }

const char *nearbed_model_name(int i)
{
  return (i >= 0 && i < law::kModelCount) ? law::kModelNames[i] : nullptr;
}

//- Model index by name, -1 when unknown.
int nearbed_model_index(const char *name)
{
  law::Model m;
  return law::model_from_name(name, m) ? static_cast<int>(m) : -1;
}

//- The correction A of model `model` for n points (h/D, Re, eps); alpha/beta1/beta2/hcut/eps_min
//  as the fix's keywords. Returns 0, or -1 for an unknown model index.
int nearbed_correction(int model, int n, const double *h_over_d, const double *re,
                       const double *eps, double alpha, double beta1, double beta2, double hcut,
                       double eps_min, double *a_out)
{
  if (model < 0 || model >= law::kModelCount) return -1;
  law::Parameters p;
  p.alpha = alpha;
  p.beta1 = beta1;
  p.beta2 = beta2;
  p.hcut = hcut;
  p.eps_min = eps_min;
  const law::Model m = static_cast<law::Model>(model);
  for (int i = 0; i < n; ++i) a_out[i] = law::correction(m, h_over_d[i], re[i], eps[i], p);
  return 0;
}

//- The wall factor f(h/D) and the free-particle law g(Re), for n points.
void nearbed_wall_factor(int n, const double *h_over_d, double *out)
{
  for (int i = 0; i < n; ++i) out[i] = law::wall_factor(h_over_d[i]);
}

void nearbed_cheng_g(int n, const double *re, double *out)
{
  for (int i = 0; i < n; ++i) out[i] = law::cheng_g(re[i]);
}

//- Published defaults of the A2 constants (alpha, beta1, beta2) and eps_min.
void nearbed_default_parameters(double *alpha, double *beta1, double *beta2, double *eps_min)
{
  const law::Parameters p;
  *alpha = p.alpha; *beta1 = p.beta1; *beta2 = p.beta2; *eps_min = p.eps_min;
}

//- The per-atom property i that the coupling sets and the fix reads (0 fluid velocity, 1 void
//  fraction, 2 bed elevation, 3 pressure-gradient force), NULL when out of range
const char *nearbed_property_name(int i)
{
  namespace x = nearbed::exchange;
  const char *names[] = {x::kPropertyFluidVelocity, x::kPropertyVoidFraction,
                         x::kPropertyBedElevation, x::kPropertyPressureForce};
  return (i >= 0 && i < 4) ? names[i] : nullptr;
}

//- A limit of the coupling's checks by name (relaxation, fluid_relaxation, particle_courant,
//  fluid_courant, cell_particle_volume); NaN for another name
double nearbed_coupling_limit(const char *name)
{
  namespace x = nearbed::exchange;
  const struct { const char *name; double value; } limits[] = {
      {"relaxation", x::kRelaxationLimit},
      {"fluid_relaxation", x::kFluidRelaxationLimit},
      {"particle_courant", x::kParticleCourantLimit},
      {"fluid_courant", x::kFluidCourantLimit},
      {"cell_particle_volume", x::kCellParticleVolumeLimit}};
  for (const auto &l : limits)
    if (name && std::strcmp(name, l.name) == 0) return l.value;
  return std::nan("");
}

}  // extern "C"
