/* -*- c++ -*- ----------------------------------------------------------
   sandswim - swimmers in granular media
   fix check/timestep/gran: the DEM stability guard.  Every N steps (and at
   setup) it checks the timestep against the contact time of every type
   pair, the largest overlap and the largest distance an atom travels in
   one step, and says what to change.  See docs/fix_check_timestep_gran.rst.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(check/timestep/gran,FixCheckTimestepGran);
// clang-format on
#else

#ifndef LMP_FIX_CHECK_TIMESTEP_GRAN_H
#define LMP_FIX_CHECK_TIMESTEP_GRAN_H

#include "fix.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

class FixCheckTimestepGran : public Fix {
 public:
  FixCheckTimestepGran(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void setup(int) override;
  void end_of_step() override;
  double compute_vector(int) override;

  // layout of the global vector (0-based here, f_ID[n] = index + 1)
  enum Output {
    STEPS_PER_CONTACT,    // smallest t_c / dt over the checked type pairs (0: none)
    OVERLAP_RATIO,        // largest overlap / smaller radius of the pair (0: no contact)
    TRAVEL_RATIO,         // largest |v| dt / smallest radius of the group
    DT_ADVISED,           // largest dt the steps rule allows: t_c,min / steps (0: none)
    OVERLAP,              // that largest overlap (distance)
    OVERLAP_ATOM_I,       // its pair's atom IDs, smaller first (0: none)
    OVERLAP_ATOM_J,
    SPEED,         // largest |v| in the group
    SPEED_ATOM,    // its atom ID (0: none)
    CHECK_STEP,    // the step of the last check
    WALL_OVERLAP_RATIO,    // largest overlap / radius of an atom with a wall or lid (0: none)
    WALL_OVERLAP_ATOM,     // its atom ID (0: none)
    NOUTPUTS
  };

  // one criterion's bound and the worst value it has warned about this run
  enum Criterion { STEPS, OVERLAPS, TRAVEL, WALLS, NCRITERIA };

 private:
  double min_steps, overlap_bound, travel_bound;
  int action_error;    // 1: a violated bound is an error; 0: a warning
  int user_law;        // 1: kn and restitution given, used for every type pair
  double user_kn, user_eta;
  int pair_law_available;             // the pair style gives its law (contact_law.h)
  std::vector<int> pair_law_known;    // per type pair (i*(ntypes+1)+j): 1 = Hooke, checked
  double values[NOUTPUTS];
  double warned[NCRITERIA];    // the value of the last warning (0: none this run)
  int said_pair;               // the pair style's laws were reported (once per fix)
  int said_no_list;            // "no neighbor list" was said (once per fix)
  int said_wall_gran;          // "stock wall/gran is not checked" was said (once per fix)

  void check();
  void check_contact_times();
  void check_overlaps();
  void check_speeds();
  void check_walls();
  bool pair_law(int itype, int jtype, double meff, double &kn, double &eta) const;
  void report(Criterion which, double value, bool hard, const std::string &text);
};

}    // namespace LAMMPS_NS

#endif
#endif
