/* ----------------------------------------------------------------------
   nearbed: fix nearbed/lubrication for LIGGGHTS 3.8.0

   The normal squeeze-film force between the particles of the group (moving and static alike)
   and between a particle and a plane wall z = Z0, below a cut-off gap and down to a roughness
   gap, in a fluid of dynamic viscosity mu; with 'shear yes' the shear film's force and torques
   on the relative surface velocity beside it. The law is nearbed_lubrication_law.h; this fix finds
   the films (a granular neighbour list that it keeps complete up to the cut-off), takes each
   film through the implicit or the exponential step (the particles' loads and accelerations:
   a reverse and a forward communication) or as it is (step explicit), applies the force to
   each pair once and sums what it reports. With 'suspension PHI_M' it adds the suspension's
   stress (nearbed_suspension_law.h) as central dashpots between neighbours, through a
   backward-Euler step of all of them together (a conjugate-gradient solve over the ranks), on
   the solid fraction 1 - nearbed_voidfraction at each grain.

   Doc page: doc/fix_nearbed_lubrication.txt (every error of the fix is listed there)
---------------------------------------------------------------------- */

#ifdef FIX_CLASS

FixStyle(nearbed/lubrication,FixNearbedLubrication)

#else

#ifndef LMP_FIX_NEARBED_LUBRICATION_H
#define LMP_FIX_NEARBED_LUBRICATION_H

#include "fix.h"
#include "nearbed_lubrication_law.h"
#include "nearbed_suspension_law.h"
#include <set>
#include <string>
#include <vector>

namespace LAMMPS_NS {

class FixNearbedLubrication : public Fix {
 public:
  //- Elements of the global vector (1-based in f_ID[i]): the films between particles and on
  //  the wall at the last step, the power they dissipated, the shear films held at their cap
  //  (shear yes); the suspension's pairs, the power of its dashpots and the iterations of its
  //  solve (suspension).
  enum Element { PAIR_FILMS, WALL_FILMS, POWER, CAPPED_SHEAR_FILMS, SUSPENSION_PAIRS,
                 SUSPENSION_POWER, SUSPENSION_ITERATIONS, NELEMENTS };

  FixNearbedLubrication(class LAMMPS *, int, char **);
  ~FixNearbedLubrication();
  int setmask();
  void post_create();
  void init();
  void init_list(int, class NeighList *);
  void setup_pre_neighbor();
  void setup(int);
  void pre_neighbor();
  void post_integrate();
  void pre_final_integrate();
  double compute_vector(int);
  int pack_reverse_comm(int, int, double *);
  void unpack_reverse_comm(int, int *, double *);
  int pack_comm(int, int *, double *, int, int *);
  void unpack_comm(int, int, double *);
  double memory_usage();

  //- the suspension's dashpots read the per-atom void fraction (the coupling sends it then)
  bool reads_void_fraction() const { return suspension_; }

 private:
  // settings
  double mu_;
  nearbed::lubrication::Settings film_;
  bool wall_;
  double wall_z_;
  enum Step { IMPLICIT, EXPLICIT, EXPONENTIAL };
  Step step_;      // step implicit (the default), explicit or exponential
  std::set<std::string> given_;
  bool films_;        // films yes (the default) | no
  bool suspension_;   // suspension PHI_M given
  nearbed::suspension::Settings suspension_settings_;
  class FixPropertyAtom *fix_voidfraction_;
  // each grain's velocity change by the dashpots at its last step (3 per atom, migrating with it
  // and in restart files): the next step's solve starts from it
  class FixPropertyAtom *fix_last_change_;

  // the neighbour list, kept complete up to the cut-off: positions of the local atoms at its
  // last build, and the distance an atom may move before the list is rebuilt
  class NeighList *list_;
  std::vector<double> x_built_;
  double trigger_;

  // newton on: the force and torque on ghost atoms (6 per atom), summed into their owners
  std::vector<double> ghost_force_;

  // the films of this step: pairs (atoms, damping c of the squeeze film and c_t of the shear
  // film, unit normal from j to i) and walls (atom, c, c_t, side), and each atom's loads
  // D = (dt/m) sum of c and D_t = (dt/m) sum of 3.5 c_t (2 per atom, local and ghost atoms; 0
  // for the atoms no integrator moves) that the implicit step divides by
  struct PairFilm { int i, j; double c, ct, n[3]; };
  struct WallFilm { int i; double c, ct, side; };
  std::vector<PairFilm> pair_films_;
  std::vector<WallFilm> wall_films_;
  std::vector<double> load_;
  // the acceleration f/m and angular acceleration torque/I of the step's other forces (6 per
  // atom; 0 for the atoms no integrator moves), local and ghost atoms: the implicit film acts
  // on v + dt f/m (and the shear film on the surface velocity the spins add to it)
  std::vector<double> accel_;
  int moved_;            // group bits of the integrated atoms (set at init)
  bool reverse_load_;    // the reverse communication carries the load (else the forces)

  // the suspension's dashpots of this step: pairs (atoms, weight then coefficient c_ij, unit
  // normal from j to i); per atom (local and ghost) the grain's sum of w r^2, then its c_i; and
  // the vectors of the solve (3 per atom): the velocity the step gives without the dashpots,
  // the solution, the residual, the preconditioned residual, the direction and the operator on
  // it; the preconditioner, each moving grain's 3x3 diagonal block inverted (6 values)
  struct SuspensionPair { int i, j; double c, n[3]; };
  std::vector<SuspensionPair> suspension_pairs_;
  std::vector<double> grain_c_;
  std::vector<double> v_free_, u_, r_, z_, p_, ap_, precond_;
  // the grains the solve moves: a flag per atom (local and ghost), the local ones' indices
  std::vector<char> is_moving_;
  std::vector<int> moving_local_;
  // what a communication of the fix carries: the films' data, or (when set) a vector of
  // comm_width_ values per atom
  std::vector<double> *comm_vector_;
  int comm_width_;

  // per step on this rank: films between particles (a film with a ghost atom counts half with
  // newton off, both ranks see it), films on the wall, dissipated power; reduced on demand
  double local_[NELEMENTS];
  double sums_[NELEMENTS];
  bigint sums_step_;

  void parse_arguments(int narg, char **arg);
  void check_neighbor_list();
  double reach_over_r_eff() const;
  void check_time_step();
  int moved_bit() const;
  void store_positions();
  void apply();
  template <class Visit> void for_each_pair(Visit visit);
  void find_pair_films();
  void find_wall_films();
  void compute_loads();
  void apply_films();
  void find_suspension_pairs();
  void compute_grain_damping();
  void solve_suspension();
  bool moving(int i) const;
  void dashpot_force(const SuspensionPair &p, const double *xi, const double *xj,
                     double force[3]) const;
  void find_moving();
  class FixPropertyAtom *find_last_change(bool create);
  void apply_suspension_operator(std::vector<double> &x, std::vector<double> &out);
  void communicate(bool reverse, std::vector<double> *x, int width = 3);
  double dot_moving(const std::vector<double> &a, const std::vector<double> &b) const;
  nearbed::lubrication::StepCoefficients step_coefficients(double c, double load_i,
                                                           double load_j) const;
  double shear_force(const double *v_i, const double *w_i, const double *a_i, double r_i,
                     const double *v_j, const double *w_j, const double *a_j, double r_j,
                     const double n[3], double ct, double load_i, double load_j,
                     nearbed::lubrication::StepCoefficients squeeze, double dt,
                     double ft[3], bool &capped) const;
  double load_of(int i) const { return step_ == EXPLICIT ? 0.0 : load_[2*i]; }
  double shear_load_of(int i) const { return step_ == EXPLICIT ? 0.0 : load_[2*i+1]; }
};

}

#endif
#endif

/* ERROR/WARNING messages: see doc/fix_nearbed_lubrication.txt, section "Errors". */
