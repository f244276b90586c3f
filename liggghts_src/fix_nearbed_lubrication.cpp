/* ----------------------------------------------------------------------
   nearbed: fix nearbed/lubrication for LIGGGHTS 3.8.0 (see fix_nearbed_lubrication.h,
   doc/fix_nearbed_lubrication.txt)
---------------------------------------------------------------------- */

#include "fix_nearbed_lubrication.h"
#include "nearbed_exchange.h"
#include "nearbed_fix_keywords.h"
#include "nearbed_format.h"

#include <cmath>
#include <cstring>
#include <string>

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix_property_atom.h"
#include "force.h"
#include "modify.h"
#include "neigh_list.h"
#include "neigh_request.h"
#include "neighbor.h"
#include "pair.h"
#include "update.h"

using namespace LAMMPS_NS;
using namespace FixConst;
namespace film = nearbed::lubrication;
namespace suspension = nearbed::suspension;
using nearbed::format;
using nearbed::keywords::NumberRule;
using nearbed::keywords::number_or_stop;
using nearbed::keywords::require_or_stop;

/* ---------------------------------------------------------------------- */

FixNearbedLubrication::FixNearbedLubrication(LAMMPS *lmp, int narg, char **arg) :
  Fix(lmp, narg, arg),
  mu_(0.0), wall_(false), wall_z_(0.0), step_(IMPLICIT), films_(true), suspension_(false),
  fix_voidfraction_(NULL), fix_last_change_(NULL), list_(NULL), trigger_(0.0), sums_step_(-1), moved_(0),
  reverse_load_(false), comm_vector_(NULL), comm_width_(3)
{
  for (int k = 0; k < NELEMENTS; ++k) local_[k] = sums_[k] = 0.0;
  parse_arguments(narg, arg);

  vector_flag = 1;
  size_vector = NELEMENTS;
  global_freq = 1;
  extvector = 1;
  // a ghost atom's force back to its owner (with the shear film its torque too; the loads: 1
  // or 2), and its owner's load and acceleration forward (with the shear film the shear load
  // and the angular acceleration too)
  // the suspension's solve: a 3-vector forward, a 3-vector or its preconditioner's 6 values back
  comm_reverse = (film_.shear || suspension_) ? 6 : 3;
  comm_forward = film_.shear ? 8 : 4;
  // the fix rebuilds the neighbour list itself when an atom moved far enough (post_integrate)
  force_reneighbor = 1;
  next_reneighbor = -1;
}

FixNearbedLubrication::~FixNearbedLubrication() {}

/* ----------------------------------------------------------------------
   the keywords, from tables as fix nearbed/drag reads them
------------------------------------------------------------------------- */

void FixNearbedLubrication::parse_arguments(int narg, char **arg)
{
  const NumberRule viscosity = {"a positive dynamic viscosity", 0.0, HUGE_VAL, true, false, false};
  const NumberRule gap = {"a positive gap over R_eff", 0.0, HUGE_VAL, true, false, false};
  const NumberRule elevation = {"the wall elevation Z0", -HUGE_VAL, HUGE_VAL, false, false, false};
  const NumberRule packing = {"a maximum packing PHI_M in (0,1)", 0.0, 1.0, true, true, false};
  const NumberRule cap = {"a cap of phi/phi_m in (0,1)", 0.0, 1.0, true, true, false};
  struct NumberKeyword {
    const char *name;
    NumberRule rule;
    double *target;
  };
  const NumberKeyword numbers[] = {
    {"mu", viscosity, &mu_},
    {"cutoff", gap, &film_.cutoff},
    {"roughness", gap, &film_.roughness},
    {"suspension", packing, &suspension_settings_.max_packing},
    {"reach", gap, &suspension_settings_.reach},
    {"cap", cap, &suspension_settings_.cap},
  };

  // the keywords of two values, the target set when the value is `when_true`
  struct ChoiceKeyword {
    const char *name, *first, *second, *when_true;
    bool *target;
  };
  const ChoiceKeyword choices[] = {
    {"shear", "yes", "no", "yes", &film_.shear},
    {"films", "yes", "no", "yes", &films_},
    {"dashpots", "normal", "whole", "whole", &suspension_settings_.whole},
  };

  int iarg = 3;
  while (iarg < narg) {
    const char *key = arg[iarg];
    if (!given_.insert(key).second)
      error->fix_error(FLERR, this, ("keyword '" + std::string(key) + "' given twice").c_str());
    if (const NumberKeyword *k = nearbed::keywords::find_row(numbers, key)) {
      require_or_stop(error, this, iarg, 1, narg, key, k->rule.expected);
      *k->target = number_or_stop(error, this, arg[iarg+1], key, k->rule);
      iarg += 2;
    } else if (strcmp(key, "wall") == 0) {
      require_or_stop(error, this, iarg, 1, narg, key, "zplane Z0");
      if (strcmp(arg[iarg+1], "zplane") != 0) {
        std::string msg = "keyword 'wall': unknown wall '" + std::string(arg[iarg+1])
                          + "'; expected zplane";
        error->fix_error(FLERR, this, msg.c_str());
      }
      require_or_stop(error, this, iarg + 1, 1, narg, "wall zplane", elevation.expected);
      wall_z_ = number_or_stop(error, this, arg[iarg+2], "wall zplane", elevation);
      wall_ = true;
      iarg += 3;
    } else if (const ChoiceKeyword *k = nearbed::keywords::find_row(choices, key)) {
      const std::string expected = std::string(k->first) + " or " + k->second;
      require_or_stop(error, this, iarg, 1, narg, key, expected.c_str());
      const std::string value = arg[iarg+1];
      if (value != k->first && value != k->second) {
        std::string msg = "keyword '" + std::string(key) + "': expected " + expected + ", got '"
                          + value + "'";
        error->fix_error(FLERR, this, msg.c_str());
      }
      *k->target = value == k->when_true;
      iarg += 2;
    } else if (strcmp(key, "step") == 0) {
      require_or_stop(error, this, iarg, 1, narg, key, "implicit, explicit or exponential");
      const std::string value = arg[iarg+1];
      if (value == "implicit") {
        step_ = IMPLICIT;
      } else if (value == "explicit") {
        step_ = EXPLICIT;
      } else if (value == "exponential") {
        step_ = EXPONENTIAL;
      } else {
        std::string msg = "keyword 'step': unknown step '" + value
                          + "'; expected implicit, explicit or exponential";
        error->fix_error(FLERR, this, msg.c_str());
      }
      iarg += 2;
    } else {
      error->fix_error(FLERR, this, ("unknown keyword '" + std::string(key) + "'").c_str());
    }
  }

  if (!given_.count("mu"))
    error->fix_error(FLERR, this, "missing keyword 'mu' (dynamic viscosity of the fluid)");
  suspension_ = given_.count("suspension") > 0;
  for (const char *key : {"reach", "cap", "dashpots"})
    if (given_.count(key) && !suspension_) {
      std::string msg = format("keyword '%s' sets the suspension's dashpots: give 'suspension "
                               "PHI_M' as well", key);
      error->fix_error(FLERR, this, msg.c_str());
    }
  if (!films_) {
    if (!suspension_)
      error->fix_error(FLERR, this, "'films no' without 'suspension PHI_M': the fix would apply "
                                    "nothing");
    for (const char *key : {"cutoff", "roughness", "wall", "shear", "step"})
      if (given_.count(key)) {
        std::string msg = format("keyword '%s' sets the films, which 'films no' turns off", key);
        error->fix_error(FLERR, this, msg.c_str());
      }
  }
  if (film_.shear && step_ == EXPLICIT)
    error->fix_error(FLERR, this, "keyword 'shear yes' needs step implicit or exponential: with "
                                  "the spins, a grain's shear films are too stiff for the "
                                  "explicit step at the roughness (3.5 c_t dt/m over its films)");
  if (!(film_.roughness < film_.cutoff)) {
    std::string msg = format("keyword 'roughness': %g is not below the cutoff %g (gaps over "
                             "R_eff): the film would never act; give a roughness below the "
                             "cutoff", film_.roughness, film_.cutoff);
    error->fix_error(FLERR, this, msg.c_str());
  }
}

/* ---------------------------------------------------------------------- */

int FixNearbedLubrication::setmask()
{
  // the films act after every other force of the step (pair styles and the fixes' post_force):
  // the implicit step takes all of them into the velocity it acts on
  return PRE_FINAL_INTEGRATE | POST_INTEGRATE | PRE_NEIGHBOR;
}

//- the per-atom store of the dashpots' last velocity change, made with the fix (before a
//  read_restart's data is handed out) or found again after a restart
FixPropertyAtom *FixNearbedLubrication::find_last_change(bool create)
{
  const char *name = "nearbed_suspension_change";
  FixPropertyAtom *f = static_cast<FixPropertyAtom *>(
      modify->find_fix_property(name, "property/atom", "vector", 3, 0, style, false));
  if (f || !create) return f;
  std::string fixid = std::string(id) + "_change";
  const char *fixarg[11] = {fixid.c_str(), "all", "property/atom", name, "vector", "yes", "no",
                            "no", "0.", "0.", "0."};
  return modify->add_fix_property_atom(11, const_cast<char **>(fixarg), style);
}

void FixNearbedLubrication::post_create()
{
  if (suspension_) fix_last_change_ = find_last_change(true);
}

void FixNearbedLubrication::init()
{
  if (!atom->radius_flag || !atom->rmass_flag)
    error->fix_error(FLERR, this, "needs per-atom radius and mass (atom_style sphere or granular)");
  if (domain->dimension != 3) error->fix_error(FLERR, this, "works in 3d only");
  if (film_.shear && (!atom->omega_flag || !atom->torque_flag))
    error->fix_error(FLERR, this, "shear yes needs per-atom spin and torque (atom_style sphere "
                                  "or granular)");
  // the pair style also makes sure that the ghost atoms carry their velocities
  if (!force->pair_match("gran", 0))
    error->fix_error(FLERR, this, "needs a granular pair style (pair_style gran ...): its "
                                  "neighbour cut-off, the contact distance plus the skin, is the "
                                  "list the films are found in");

  // a granular list: a copy of the pair style's, no build of its own
  int irequest = neighbor->request(this);
  neighbor->requests[irequest]->pair = 0;
  neighbor->requests[irequest]->fix = 1;
  neighbor->requests[irequest]->half = 0;
  neighbor->requests[irequest]->gran = 1;

  if (suspension_) {
    const char *name = nearbed::exchange::kPropertyVoidFraction;
    fix_voidfraction_ = static_cast<FixPropertyAtom *>(
        modify->find_fix_property(name, "property/atom", "scalar", 0, 0, style, false));
    if (!fix_voidfraction_) {
      std::string msg = format("suspension: needs the void fraction at each particle, the "
                               "per-atom property %s that the coupling fills (fix nearbed/drag "
                               "fluid coupled makes it); without the coupling define it, e.g. "
                               "'fix eps all property/atom %s scalar yes no no 0.45'", name, name);
      error->fix_error(FLERR, this, msg.c_str());
    }
    fix_last_change_ = find_last_change(false);
    if (!fix_last_change_)
      error->fix_error(FLERR, this, "suspension: its per-atom property nearbed_suspension_change "
                                    "was deleted; define the fix again");
  }
  check_neighbor_list();
  moved_ = moved_bit();
  if (films_ && step_ == EXPLICIT) check_time_step();
}

void FixNearbedLubrication::init_list(int, NeighList *ptr)
{
  list_ = ptr;
}

/* ----------------------------------------------------------------------
   the list holds the pairs within the contact distance plus the skin when it is built, and
   LIGGGHTS rebuilds it when an atom moved half the skin, which keeps it complete up to contact
   only. A film reaches h_cut = cutoff R_eff beyond contact (the suspension's pairs `reach`
   R_eff); the fix rebuilds the list when an atom moved (skin - h_cut)/2, which keeps every pair
   within the larger of the two in it.
------------------------------------------------------------------------- */

double FixNearbedLubrication::reach_over_r_eff() const
{
  const double films = films_ ? film_.cutoff : 0.0;
  return suspension_ ? fmax(films, suspension_settings_.reach) : films;
}

void FixNearbedLubrication::check_neighbor_list()
{
  double rmax_local = 0.0;
  for (int i = 0; i < atom->nlocal; ++i)
    if (atom->mask[i] & groupbit) rmax_local = fmax(rmax_local, atom->radius[i]);
  double rmax = 0.0;
  MPI_Allreduce(&rmax_local, &rmax, 1, MPI_DOUBLE, MPI_MAX, world);
  // the largest R_eff of two particles is that of the two largest, R_max / 2
  const double reach = reach_over_r_eff();
  const double h_cut = reach * 0.5 * rmax;
  const double skin = neighbor->skin;
  if (!(h_cut < skin)) {
    const bool films = films_ && film_.cutoff >= reach;
    std::string msg = format("the neighbor skin %g does not reach the %s gap %g of the largest "
                             "particles (%s %g x R_eff, R_eff = %g of two particles of radius "
                             "%g): set a skin above %g (e.g. 'neighbor %g bin'), or a smaller %s",
                             skin, films ? "cut-off" : "suspension's", h_cut,
                             films ? "cutoff" : "reach", reach, 0.5 * rmax, rmax, h_cut,
                             2.0 * h_cut, films ? "cutoff" : "reach");
    error->fix_error(FLERR, this, msg.c_str());
  }
  trigger_ = 0.5 * (skin - h_cut);
}

/* ----------------------------------------------------------------------
   step explicit: the stiffest film, at the roughness, needs c dt / m* <= 1 (no film reverses an
   approach); R/m of the moving particles bounds every pair and the wall (nearbed_lubrication_law.h).
   The implicit step has no such limit.
------------------------------------------------------------------------- */

int FixNearbedLubrication::moved_bit() const
{
  int bit = 0;
  for (int k = 0; k < modify->nfix; ++k)
    if (modify->fix[k]->time_integrate) bit |= modify->fix[k]->groupbit;
  return bit;
}

void FixNearbedLubrication::check_time_step()
{
  const int moved = moved_;
  double q_local = 0.0;
  for (int i = 0; i < atom->nlocal; ++i)
    if ((atom->mask[i] & groupbit) && (atom->mask[i] & moved))
      q_local = fmax(q_local, atom->radius[i] / atom->rmass[i]);
  double q = 0.0;
  MPI_Allreduce(&q_local, &q, 1, MPI_DOUBLE, MPI_MAX, world);
  const double dt = update->dt;
  const double ratio = film::step_ratio(mu_, film_, dt, q);
  if (ratio > 1.0) {
    std::string msg = format(
        "the squeeze film at the roughness is too stiff for the time step: c dt/m* = %g with "
        "c = 6 pi mu R_eff (1/roughness - 1/cutoff) (mu = %g, roughness %g, cutoff %g), dt = %g "
        "and R/m = %g of the moving particle with the largest R/m, above the limit 1 of the "
        "explicit step (the film would turn an approach into a rebound; unstable from 2): set a "
        "roughness of at least %g or a time step below %g, or take the implicit step (step "
        "implicit, the default), stable at any roughness",
        ratio, mu_, film_.roughness, film_.cutoff, dt, q,
        film::roughness_for_ratio(mu_, film_.cutoff, dt, q, 1.0), dt / ratio);
    error->fix_error(FLERR, this, msg.c_str());
  }
}

/* ----------------------------------------------------------------------
   positions at the list's build, and the rebuild when an atom moved beyond the trigger
------------------------------------------------------------------------- */

void FixNearbedLubrication::store_positions()
{
  const int nlocal = atom->nlocal;
  x_built_.resize(3 * nlocal);
  for (int i = 0; i < nlocal; ++i)
    for (int d = 0; d < 3; ++d) x_built_[3*i+d] = atom->x[i][d];
}

void FixNearbedLubrication::setup_pre_neighbor() { store_positions(); }

void FixNearbedLubrication::pre_neighbor() { store_positions(); }

void FixNearbedLubrication::post_integrate()
{
  const int nlocal = atom->nlocal;
  const double trigger2 = trigger_ * trigger_;
  int moved = 3 * nlocal != static_cast<int>(x_built_.size());
  double **x = atom->x;
  for (int i = 0; i < nlocal && !moved; ++i) {
    const double dx = x[i][0] - x_built_[3*i];
    const double dy = x[i][1] - x_built_[3*i+1];
    const double dz = x[i][2] - x_built_[3*i+2];
    if (dx * dx + dy * dy + dz * dz > trigger2) moved = 1;
  }
  int any = 0;
  MPI_Allreduce(&moved, &any, 1, MPI_INT, MPI_MAX, world);
  if (any) next_reneighbor = update->ntimestep;
}

/* ---------------------------------------------------------------------- */

void FixNearbedLubrication::setup(int)
{
  apply();
}

void FixNearbedLubrication::pre_final_integrate()
{
  apply();
}

void FixNearbedLubrication::apply()
{
  for (int k = 0; k < NELEMENTS; ++k) local_[k] = 0.0;
  sums_step_ = -1;
  pair_films_.clear();
  wall_films_.clear();
  if (films_) {
    find_pair_films();
    if (wall_) find_wall_films();
    if (step_ != EXPLICIT) compute_loads();
    apply_films();
  }
  if (suspension_) {
    find_suspension_pairs();
    compute_grain_damping();
    solve_suspension();
  }
}

//- Calls visit(i, j, x_i - x_j, r^2, R_i + R_j, R_eff) for every pair of the list with both
//  atoms in the group.
template <class Visit>
void FixNearbedLubrication::for_each_pair(Visit visit)
{
  double **x = atom->x;
  const double *radius = atom->radius;
  const int *mask = atom->mask;
  for (int ii = 0; ii < list_->inum; ++ii) {
    const int i = list_->ilist[ii];
    if (!(mask[i] & groupbit)) continue;
    const int *jlist = list_->firstneigh[i];
    for (int jj = 0; jj < list_->numneigh[i]; ++jj) {
      const int j = jlist[jj] & NEIGHMASK;
      if (!(mask[j] & groupbit)) continue;
      const double dx[3] = {x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]};
      const double rsq = dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2];
      const double radsum = radius[i] + radius[j];
      visit(i, j, dx, rsq, radsum, radius[i] * radius[j] / radsum);
    }
  }
}

//- Every pair of the group within the cut-off that this rank applies: with newton off a pair
//  with a ghost atom is in the lists of both ranks (and of both periodic images on one rank),
//  each applies the force to its own atom; with newton on it is in one list.
void FixNearbedLubrication::find_pair_films()
{
  for_each_pair([&](int i, int j, const double dx[3], double rsq, double radsum, double r_eff) {
    const double reach = radsum + film_.cutoff * r_eff;
    // beyond the cut-off, or overlapping (the contact acts alone): most pairs of a packed bed
    if (rsq >= reach * reach || rsq < radsum * radsum) return;
    const double r = sqrt(rsq);
    const double gap = r - radsum;
    const double c = film::damping(mu_, r_eff, gap, film_);
    if (c == 0.0) return;  // an overlap the rounding of r let through
    const double *radius = atom->radius;
    const double ct = film_.shear ? film::shear_damping(mu_, r_eff, film::shear_shape(radius[i],
                                                        radius[j]), gap, film_) : 0.0;
    pair_films_.push_back(PairFilm{i, j, c, ct, {dx[0] / r, dx[1] / r, dx[2] / r}});
  });
}

//- The film between each local particle of the group and the plane z = Z0 (R_eff = R), on
//  either side of it.
void FixNearbedLubrication::find_wall_films()
{
  double **x = atom->x;
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(atom->mask[i] & groupbit)) continue;
    const double above = x[i][2] - wall_z_;
    const double side = above >= 0.0 ? 1.0 : -1.0;
    const double radius = atom->radius[i];
    const double gap = side * above - radius;
    const double c = film::damping(mu_, radius, gap, film_);
    if (c == 0.0) continue;
    const double ct = film_.shear ? film::shear_damping(mu_, radius, film::kShearShapeWall, gap,
                                                        film_) : 0.0;
    wall_films_.push_back(WallFilm{i, c, ct, side});
  }
}

//- D = (dt/m) sum of c and D_t = (dt/m) sum of 3.5 c_t of every atom's films, on its owner and
//  then on its ghosts: each rank adds a film to the atoms it applies it to (with newton on the
//  ghost's share goes back to its owner), so that every owner holds all of its atom's films;
//  with them the owner's f/m and torque/I of the forces so far (with newton off a ghost's own f
//  is only this rank's part of it).
void FixNearbedLubrication::compute_loads()
{
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  const bool newton = force->newton_pair;
  load_.assign(2 * nall, 0.0);  // per atom: the squeeze films' and the shear films' loads
  for (const PairFilm &p : pair_films_) {
    const double ct = film::kShearMobility * p.ct;
    load_[2*p.i] += p.c;
    load_[2*p.i+1] += ct;
    if (p.j < nlocal || newton) {
      load_[2*p.j] += p.c;
      load_[2*p.j+1] += ct;
    }
  }
  for (const WallFilm &w : wall_films_) {
    load_[2*w.i] += w.c;
    load_[2*w.i+1] += film::kShearMobility * w.ct;
  }
  if (newton) {
    reverse_load_ = true;
    comm->reverse_comm_fix(this);
    reverse_load_ = false;
  }
  const double dt = update->dt;
  double **f = atom->f;
  accel_.assign(6 * nall, 0.0);
  for (int i = 0; i < nlocal; ++i) {
    if (!(atom->mask[i] & moved_)) {
      load_[2*i] = load_[2*i+1] = 0.0;
      continue;
    }
    const double inverse_mass = 1.0 / atom->rmass[i];
    load_[2*i] *= dt * inverse_mass;
    load_[2*i+1] *= dt * inverse_mass;
    for (int d = 0; d < 3; ++d) accel_[6*i+d] = f[i][d] * inverse_mass;
    if (film_.shear) {
      // a solid sphere: I = 2/5 m R^2
      const double r = atom->radius[i];
      const double inverse_inertia = inverse_mass / (0.4 * r * r);
      for (int d = 0; d < 3; ++d) accel_[6*i+3+d] = atom->torque[i][d] * inverse_inertia;
    }
  }
  comm->forward_comm_fix(this);
}

//- The coefficients of a film's force with damping c, F = -(on_velocity v + on_acceleration dt a),
//  by the fix's step (load_i/j the particles' loads of the film's kind).
film::StepCoefficients FixNearbedLubrication::step_coefficients(double c, double load_i,
                                                                double load_j) const
{
  switch (step_) {
  case EXPLICIT:
    return {c, 0.0};
  case IMPLICIT:
    return film::implicit_coefficients(c, load_i, load_j);
  case EXPONENTIAL:
    return film::exponential_coefficients(c, load_i, load_j);
  }
  return {0.0, 0.0};
}

//- The shear film's force ft on sphere i from sphere j (damping ct, unit normal n from j to i;
//  v, w the spheres' velocities and spins, a their accelerations and angular accelerations of
//  the other forces, 6 values each), by the fix's step with the shear loads, capped at the
//  pair's squeeze film (capped: the cap bound); returns its power on the relative surface
//  velocity, -ft . v_t.
double FixNearbedLubrication::shear_force(const double *v_i, const double *w_i,
                                          const double *a_i, double r_i, const double *v_j,
                                          const double *w_j, const double *a_j, double r_j,
                                          const double n[3], double ct, double load_i,
                                          double load_j, film::StepCoefficients squeeze,
                                          double dt, double ft[3], bool &capped) const
{
  double v_t[3], a_t[3];
  film::tangential_surface_velocity(v_i, w_i, r_i, v_j, w_j, r_j, n, v_t);
  film::tangential_surface_velocity(a_i, a_i + 3, r_i, a_j, a_j + 3, r_j, n, a_t);
  const film::StepCoefficients free = step_coefficients(ct, load_i, load_j);
  const film::StepCoefficients shear = film::capped_shear_coefficients(free, squeeze);
  capped = shear.on_velocity != free.on_velocity;
  double power = 0.0;
  for (int d = 0; d < 3; ++d) {
    ft[d] = film::step_force(shear, v_t[d], dt, a_t[d]);
    power -= ft[d] * v_t[d];
  }
  return power;
}

//- The forces (and with the shear film the torques) of the films by the fix's step, the counts
//  and the power of the film forces on the pairs' relative velocities.
void FixNearbedLubrication::apply_films()
{
  double **v = atom->v, **f = atom->f;
  double **omega = film_.shear ? atom->omega : NULL, **torque = film_.shear ? atom->torque : NULL;
  const int nlocal = atom->nlocal;
  const bool newton = force->newton_pair;
  if (newton) ghost_force_.assign(6 * (nlocal + atom->nghost), 0.0);
  const double *radius = atom->radius;
  const double at_rest[6] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  const double dt = update->dt;

  for (const PairFilm &p : pair_films_) {
    const int i = p.i, j = p.j;
    const double v_n = (v[i][0] - v[j][0]) * p.n[0] + (v[i][1] - v[j][1]) * p.n[1]
                       + (v[i][2] - v[j][2]) * p.n[2];
    // the accelerations of the other forces (none with the explicit step)
    const double *a_i = step_ != EXPLICIT ? &accel_[6*i] : at_rest;
    const double *a_j = step_ != EXPLICIT ? &accel_[6*j] : at_rest;
    const double a_n = (a_i[0] - a_j[0]) * p.n[0] + (a_i[1] - a_j[1]) * p.n[1]
                       + (a_i[2] - a_j[2]) * p.n[2];
    const film::StepCoefficients squeeze = step_coefficients(p.c, load_of(i), load_of(j));
    const double fn = film::step_force(squeeze, v_n, dt, a_n);
    double force_i[3] = {fn * p.n[0], fn * p.n[1], fn * p.n[2]};
    double torque_i[3] = {0.0, 0.0, 0.0}, torque_j[3] = {0.0, 0.0, 0.0};
    const double share = (j < nlocal || newton) ? 1.0 : 0.5;
    local_[POWER] += share * film::film_power(fn, v_n);
    if (p.ct > 0.0) {
      double ft[3];
      bool capped;
      local_[POWER] += share * shear_force(v[i], omega[i], a_i, radius[i], v[j], omega[j], a_j,
                                           radius[j], p.n, p.ct, shear_load_of(i),
                                           shear_load_of(j), squeeze, dt, ft, capped);
      if (capped) local_[CAPPED_SHEAR_FILMS] += share;
      for (int d = 0; d < 3; ++d) force_i[d] += ft[d];
      // the surface points: x_i - R_i n takes ft, x_j + R_j n takes -ft
      film::surface_torque(radius[i], p.n, ft, torque_i);
      film::surface_torque(radius[j], p.n, ft, torque_j);
    }
    for (int d = 0; d < 3; ++d) f[i][d] += force_i[d];
    if (torque) for (int d = 0; d < 3; ++d) torque[i][d] += torque_i[d];
    if (j < nlocal) {
      for (int d = 0; d < 3; ++d) f[j][d] -= force_i[d];
      if (torque) for (int d = 0; d < 3; ++d) torque[j][d] += torque_j[d];
    } else if (newton) {
      for (int d = 0; d < 3; ++d) ghost_force_[6*j+d] -= force_i[d];
      for (int d = 0; d < 3; ++d) ghost_force_[6*j+3+d] += torque_j[d];
    }
    local_[PAIR_FILMS] += share;
  }
  for (const WallFilm &w : wall_films_) {
    const int i = w.i;
    const double *a_i = step_ != EXPLICIT ? &accel_[6*i] : at_rest;
    const double v_n = w.side * v[i][2];
    const double a_n = w.side * a_i[2];
    const film::StepCoefficients squeeze = step_coefficients(w.c, load_of(i), 0.0);
    const double fn = film::step_force(squeeze, v_n, dt, a_n);
    f[i][2] += w.side * fn;
    local_[WALL_FILMS] += 1.0;
    local_[POWER] += film::film_power(fn, v_n);
    if (w.ct > 0.0) {
      // the wall: at rest, its surface point at the sphere's (radius 0)
      const double n[3] = {0.0, 0.0, w.side};
      double ft[3], tq[3];
      bool capped;
      local_[POWER] += shear_force(v[i], omega[i], a_i, radius[i], at_rest, at_rest, at_rest, 0.0,
                                   n, w.ct, shear_load_of(i), 0.0, squeeze, dt, ft, capped);
      if (capped) local_[CAPPED_SHEAR_FILMS] += 1.0;
      film::surface_torque(radius[i], n, ft, tq);
      for (int d = 0; d < 3; ++d) {
        f[i][d] += ft[d];
        torque[i][d] += tq[d];
      }
    }
  }

  if (newton) {
    comm->reverse_comm_fix(this);
    for (int i = 0; i < nlocal; ++i) {
      for (int d = 0; d < 3; ++d) f[i][d] += ghost_force_[6*i+d];
      if (torque) for (int d = 0; d < 3; ++d) torque[i][d] += ghost_force_[6*i+3+d];
    }
  }
}

/* ----------------------------------------------------------------------
   the suspension's dashpots (nearbed_suspension_law.h): the pairs within the reach, each
   grain's c_i from its solid fraction and its pairs, and the backward-Euler step of all the
   dashpots together,
       m_i u_i + dt sum_j c_ij n (n . (u_i - u_j)) = m_i v_i*,   F_i = -sum_j c_ij n (n . (u_i - u_j)),
   v* the velocity the step gives the moving grains without them (v + dt f/m, as the films' step
   takes it), the grains that no integrator moves at their velocity. A grain's dashpots are
   stiff in a packed bed (dt/m sum_j c_ij of several), where a step of each pair on its own
   would carry a fraction of the stress (a pair's step over 1 + D_i + D_j); solved together, a
   steady shear carries all of it at any dt. The solve is conjugate gradients, preconditioned by
   each grain's 3x3 diagonal block, to a residual of kSolveTolerance of the right-hand side; the
   forces are evaluated pairwise on the solution, so that momentum is kept to round-off.
------------------------------------------------------------------------- */

namespace {
constexpr double kSolveTolerance = 1e-8;
constexpr int kSolveMaxIterations = 1000;
}

bool FixNearbedLubrication::moving(int i) const
{
  return (atom->mask[i] & groupbit) && (atom->mask[i] & moved_);
}

void FixNearbedLubrication::find_moving()
{
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  is_moving_.resize(nall);
  moving_local_.clear();
  for (int i = 0; i < nall; ++i) {
    is_moving_[i] = moving(i);
    if (i < nlocal && is_moving_[i]) moving_local_.push_back(i);
  }
}

//- Every pair of the group within the reach (overlaps included) with a moving grain, its
//  weight in `c` for now; each grain's sum of w r^2 over all its pairs (static ones as well),
//  on its owner.
void FixNearbedLubrication::find_suspension_pairs()
{
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  const bool newton = force->newton_pair;
  suspension_pairs_.clear();
  grain_c_.assign(nall, 0.0);
  find_moving();
  for_each_pair([&](int i, int j, const double dx[3], double rsq, double radsum, double r_eff) {
    const double reach = radsum + suspension_settings_.reach * r_eff;
    if (rsq >= reach * reach || rsq == 0.0) return;
    const double r = sqrt(rsq);
    const double w = suspension::weight(r - radsum, r_eff, suspension_settings_);
    if (w == 0.0) return;
    grain_c_[i] += w * rsq;
    if (j < nlocal || newton) grain_c_[j] += w * rsq;
    if (is_moving_[i] || is_moving_[j])
      suspension_pairs_.push_back(SuspensionPair{i, j, w, {dx[0] / r, dx[1] / r, dx[2] / r}});
  });
  if (newton) communicate(true, &grain_c_, 1);
}

//- c_i of each local grain from its solid fraction 1 - eps and its sum, forward to the ghosts;
//  then each pair's c_ij = w (c_i + c_j)/2.
void FixNearbedLubrication::compute_grain_damping()
{
  const double *eps = fix_voidfraction_->vector_atom;
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(atom->mask[i] & groupbit)) continue;
    // (the interpolated void fraction of clear fluid may exceed 1 by a rounding)
    if (!(eps[i] >= 0.0 && eps[i] <= 1.0 + 1e-9)) {
      std::string msg = format("suspension: particle %d has the void fraction %g (per-atom "
                               "property %s), expected a value in [0,1]", atom->tag[i], eps[i],
                               nearbed::exchange::kPropertyVoidFraction);
      error->one(FLERR, msg.c_str());
    }
    const double phi = eps[i] < 1.0 ? 1.0 - eps[i] : 0.0;
    const double r = atom->radius[i];
    const double volume = 4.0 / 3.0 * M_PI * r * r * r;
    const double eta = suspension::pair_viscosity(mu_, phi, suspension_settings_);
    grain_c_[i] = suspension::grain_damping(eta, volume, phi, grain_c_[i],
                                            suspension_settings_.whole);
  }
  communicate(false, &grain_c_, 1);
  for (SuspensionPair &p : suspension_pairs_)
    p.c = suspension::pair_damping(p.c, grain_c_[p.i], grain_c_[p.j]);
}

//- The forward (owners to ghosts) or reverse (ghosts summed into their owners) communication of
//  a vector of `width` values per atom.
void FixNearbedLubrication::communicate(bool reverse, std::vector<double> *x, int width)
{
  comm_vector_ = x;
  comm_width_ = width;
  if (reverse) comm->reverse_comm_fix(this);
  else comm->forward_comm_fix(this);
  comm_vector_ = NULL;
}

//- The force of a pair's dashpot on grain i at the velocities xi, xj: -c ((xi - xj) . n) n, or
//  -c (xi - xj) with dashpots whole.
void FixNearbedLubrication::dashpot_force(const SuspensionPair &p, const double *xi,
                                          const double *xj, double force[3]) const
{
  if (suspension_settings_.whole) {
    for (int d = 0; d < 3; ++d) force[d] = -p.c * (xi[d] - xj[d]);
    return;
  }
  const double fn = -p.c * ((xi[0] - xj[0]) * p.n[0] + (xi[1] - xj[1]) * p.n[1]
                            + (xi[2] - xj[2]) * p.n[2]);
  for (int d = 0; d < 3; ++d) force[d] = fn * p.n[d];
}

//- out = M x + dt C x on the moving local grains (0 on the others), x on the ghosts as well
//  (forwarded here from the owners).
void FixNearbedLubrication::apply_suspension_operator(std::vector<double> &x,
                                                      std::vector<double> &out)
{
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  const bool newton = force->newton_pair;
  const double dt = update->dt;
  communicate(false, &x);
  out.assign(3 * nall, 0.0);
  for (const SuspensionPair &p : suspension_pairs_) {
    double force[3];
    dashpot_force(p, &x[3*p.i], &x[3*p.j], force);
    for (int d = 0; d < 3; ++d) out[3*p.i+d] -= dt * force[d];
    if (p.j < nlocal || newton)
      for (int d = 0; d < 3; ++d) out[3*p.j+d] += dt * force[d];
  }
  if (newton) communicate(true, &out);
  for (int i = 0; i < nlocal; ++i)
    if (!is_moving_[i]) out[3*i] = out[3*i+1] = out[3*i+2] = 0.0;
  const double *rmass = atom->rmass;
  for (int i : moving_local_)
    for (int d = 0; d < 3; ++d) out[3*i+d] += rmass[i] * x[3*i+d];
}

//- a . b over the moving local grains, summed over the ranks
double FixNearbedLubrication::dot_moving(const std::vector<double> &a,
                                         const std::vector<double> &b) const
{
  double local = 0.0;
  for (int i : moving_local_)
    local += a[3*i] * b[3*i] + a[3*i+1] * b[3*i+1] + a[3*i+2] * b[3*i+2];
  double sum = 0.0;
  MPI_Allreduce(&local, &sum, 1, MPI_DOUBLE, MPI_SUM, world);
  return sum;
}

void FixNearbedLubrication::solve_suspension()
{
  const int nlocal = atom->nlocal, nall = nlocal + atom->nghost;
  const bool newton = force->newton_pair;
  const double dt = update->dt;
  double **v = atom->v, **f = atom->f;

  // v* of the moving grains, the velocity of the others; the solve starts from v* and the
  // grain's velocity change by the dashpots at its last step
  double **last = fix_last_change_->array_atom;
  v_free_.assign(3 * nall, 0.0);
  u_.assign(3 * nall, 0.0);
  for (int i = 0; i < nlocal; ++i) {
    const bool moves = is_moving_[i];
    const double kick = moves ? dt / atom->rmass[i] : 0.0;
    for (int d = 0; d < 3; ++d) {
      v_free_[3*i+d] = v[i][d] + kick * f[i][d];
      u_[3*i+d] = v_free_[3*i+d] + (moves ? last[i][d] : 0.0);
    }
  }

  // the preconditioner: m I + dt sum_j c n n^T of each moving grain, inverted
  precond_.assign(6 * nall, 0.0);
  for (const SuspensionPair &p : suspension_pairs_) {
    // the pair's block (xx, yy, zz, xy, xz, yz): c n n^T, or c I with dashpots whole
    const double *n = p.n;
    const double projection[6] = {n[0]*n[0], n[1]*n[1], n[2]*n[2], n[0]*n[1], n[0]*n[2],
                                  n[1]*n[2]};
    const double identity[6] = {1.0, 1.0, 1.0, 0.0, 0.0, 0.0};
    const double *b = suspension_settings_.whole ? identity : projection;
    for (int k = 0; k < 6; ++k) precond_[6*p.i+k] += dt * p.c * b[k];
    if (p.j < nlocal || newton)
      for (int k = 0; k < 6; ++k) precond_[6*p.j+k] += dt * p.c * b[k];
  }
  if (newton) communicate(true, &precond_, 6);
  for (int i = 0; i < nlocal; ++i) {
    double *a = &precond_[6*i];
    if (!is_moving_[i]) {
      for (int k = 0; k < 6; ++k) a[k] = 0.0;
      continue;
    }
    const double m = atom->rmass[i];
    const double xx = a[0] + m, yy = a[1] + m, zz = a[2] + m, xy = a[3], xz = a[4], yz = a[5];
    const double cxx = yy * zz - yz * yz, cxy = xz * yz - xy * zz, cxz = xy * yz - xz * yy;
    const double det = xx * cxx + xy * cxy + xz * cxz;
    a[0] = cxx / det;
    a[1] = (xx * zz - xz * xz) / det;
    a[2] = (xx * yy - xy * xy) / det;
    a[3] = cxy / det;
    a[4] = cxz / det;
    a[5] = (xy * xz - xx * yz) / det;
  }
  auto precondition = [&](const std::vector<double> &in, std::vector<double> &out) {
    out.assign(3 * nall, 0.0);
    for (int i = 0; i < nlocal; ++i) {
      const double *a = &precond_[6*i], *r = &in[3*i];
      out[3*i] = a[0] * r[0] + a[3] * r[1] + a[4] * r[2];
      out[3*i+1] = a[3] * r[0] + a[1] * r[1] + a[5] * r[2];
      out[3*i+2] = a[4] * r[0] + a[5] * r[1] + a[2] * r[2];
    }
  };

  // r = M v* - A u
  apply_suspension_operator(u_, ap_);
  r_.assign(3 * nall, 0.0);
  std::vector<double> &rhs = p_;  // M v*, in p_ until the directions need it
  rhs.assign(3 * nall, 0.0);
  for (int i : moving_local_) {
    for (int d = 0; d < 3; ++d) {
      rhs[3*i+d] = atom->rmass[i] * v_free_[3*i+d];
      r_[3*i+d] = rhs[3*i+d] - ap_[3*i+d];
    }
  }
  precondition(rhs, z_);
  const double scale = dot_moving(rhs, z_);
  precondition(r_, z_);
  double rz = dot_moving(r_, z_);
  const double limit = kSolveTolerance * kSolveTolerance * scale;
  p_ = z_;
  int iterations = 0;
  while (rz > limit) {
    if (iterations == kSolveMaxIterations) {
      std::string msg = format("suspension: the dashpots' step did not converge in %d "
                               "iterations (residual %g of the right-hand side, tolerance %g)",
                               kSolveMaxIterations, sqrt(rz / scale), kSolveTolerance);
      error->all(FLERR, msg.c_str());
    }
    ++iterations;
    apply_suspension_operator(p_, ap_);
    const double alpha = rz / dot_moving(p_, ap_);
    for (int i : moving_local_) {
      for (int d = 0; d < 3; ++d) {
        u_[3*i+d] += alpha * p_[3*i+d];
        r_[3*i+d] -= alpha * ap_[3*i+d];
      }
    }
    precondition(r_, z_);
    const double rz_next = dot_moving(r_, z_);
    const double beta = rz_next / rz;
    rz = rz_next;
    for (int i = 0; i < nlocal; ++i)
      for (int d = 0; d < 3; ++d) p_[3*i+d] = z_[3*i+d] + beta * p_[3*i+d];
  }
  local_[SUSPENSION_ITERATIONS] = comm->me == 0 ? iterations : 0;
  for (int i = 0; i < nlocal; ++i)
    for (int d = 0; d < 3; ++d)
      last[i][d] = is_moving_[i] ? u_[3*i+d] - v_free_[3*i+d] : 0.0;

  // the forces, pair by pair on the solution, and their power
  communicate(false, &u_);
  ap_.assign(3 * nall, 0.0);  // the ghosts' forces, for their owners (newton on)
  for (const SuspensionPair &p : suspension_pairs_) {
    const double *ui = &u_[3*p.i], *uj = &u_[3*p.j];
    double force[3], power = 0.0;
    dashpot_force(p, ui, uj, force);
    for (int d = 0; d < 3; ++d) power -= force[d] * (ui[d] - uj[d]);
    for (int d = 0; d < 3; ++d) f[p.i][d] += force[d];
    if (p.j < nlocal) {
      for (int d = 0; d < 3; ++d) f[p.j][d] -= force[d];
    } else if (newton) {
      for (int d = 0; d < 3; ++d) ap_[3*p.j+d] -= force[d];
    }
    const double share = (p.j < nlocal || newton) ? 1.0 : 0.5;
    local_[SUSPENSION_PAIRS] += share;
    local_[SUSPENSION_POWER] += share * power;
  }
  if (newton) {
    communicate(true, &ap_);
    for (int i = 0; i < nlocal; ++i)
      for (int d = 0; d < 3; ++d) f[i][d] += ap_[3*i+d];
  }
}

/* ---------------------------------------------------------------------- */

int FixNearbedLubrication::pack_reverse_comm(int n, int first, double *buf)
{
  int m = 0;
  if (comm_vector_) {
    const std::vector<double> &x = *comm_vector_;
    for (int i = first; i < first + n; ++i)
      for (int d = 0; d < comm_width_; ++d) buf[m++] = x[comm_width_*i+d];
    return comm_width_;
  }
  const bool shear = film_.shear;
  if (reverse_load_) {
    for (int i = first; i < first + n; ++i) {
      buf[m++] = load_[2*i];
      if (shear) buf[m++] = load_[2*i+1];
    }
    return shear ? 2 : 1;
  }
  const int size = shear ? 6 : 3;
  for (int i = first; i < first + n; ++i)
    for (int d = 0; d < size; ++d) buf[m++] = ghost_force_[6*i+d];
  return size;
}

void FixNearbedLubrication::unpack_reverse_comm(int n, int *list, double *buf)
{
  int m = 0;
  if (comm_vector_) {
    std::vector<double> &x = *comm_vector_;
    for (int k = 0; k < n; ++k)
      for (int d = 0; d < comm_width_; ++d) x[comm_width_*list[k]+d] += buf[m++];
    return;
  }
  const bool shear = film_.shear;
  if (reverse_load_) {
    for (int k = 0; k < n; ++k) {
      load_[2*list[k]] += buf[m++];
      if (shear) load_[2*list[k]+1] += buf[m++];
    }
    return;
  }
  const int size = shear ? 6 : 3;
  for (int k = 0; k < n; ++k)
    for (int d = 0; d < size; ++d) ghost_force_[6*list[k]+d] += buf[m++];
}

int FixNearbedLubrication::pack_comm(int n, int *list, double *buf, int, int *)
{
  int m = 0;
  if (comm_vector_) {
    const std::vector<double> &x = *comm_vector_;
    for (int k = 0; k < n; ++k)
      for (int d = 0; d < comm_width_; ++d) buf[m++] = x[comm_width_*list[k]+d];
    return comm_width_;
  }
  for (int k = 0; k < n; ++k) {
    const int i = list[k];
    buf[m++] = load_[2*i];
    for (int d = 0; d < 3; ++d) buf[m++] = accel_[6*i+d];
    if (film_.shear) {
      buf[m++] = load_[2*i+1];
      for (int d = 3; d < 6; ++d) buf[m++] = accel_[6*i+d];
    }
  }
  return film_.shear ? 8 : 4;
}

void FixNearbedLubrication::unpack_comm(int n, int first, double *buf)
{
  int m = 0;
  if (comm_vector_) {
    std::vector<double> &x = *comm_vector_;
    for (int k = 0; k < n; ++k)
      for (int d = 0; d < comm_width_; ++d) x[comm_width_*(first+k)+d] = buf[m++];
    return;
  }
  for (int k = 0; k < n; ++k) {
    const int i = first + k;
    load_[2*i] = buf[m++];
    for (int d = 0; d < 3; ++d) accel_[6*i+d] = buf[m++];
    if (film_.shear) {
      load_[2*i+1] = buf[m++];
      for (int d = 3; d < 6; ++d) accel_[6*i+d] = buf[m++];
    }
  }
}

//- The sums of the last step over all ranks, reduced once per step when an output asks.
double FixNearbedLubrication::compute_vector(int n)
{
  if (sums_step_ != update->ntimestep) {
    MPI_Allreduce(local_, sums_, NELEMENTS, MPI_DOUBLE, MPI_SUM, world);
    sums_step_ = update->ntimestep;
  }
  return sums_[n];
}

double FixNearbedLubrication::memory_usage()
{
  return sizeof(double) * (x_built_.capacity() + ghost_force_.capacity() + load_.capacity()
                            + accel_.capacity() + grain_c_.capacity() + v_free_.capacity()
                            + u_.capacity() + r_.capacity() + z_.capacity() + p_.capacity()
                            + ap_.capacity() + precond_.capacity())
         + sizeof(PairFilm) * pair_films_.capacity() + sizeof(WallFilm) * wall_films_.capacity()
         + sizeof(SuspensionPair) * suspension_pairs_.capacity();
}
