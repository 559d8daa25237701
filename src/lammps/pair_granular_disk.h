/* ----------------------------------------------------------------------
   sandswim - pair style granular/disk: frictionless polydisperse 2D disks

   The Hooke contact of pair granular's preset lines (potentials/*.lmp),
     pair_coeff * * hooke kn c damping tsuji tangential linear_nohistory 0 0
   computed for 2D disks only: normal force, no tangential force, no torque,
   no history, no z.  Same pair_coeff words as pair granular; what it does
   not implement is refused.  Doc: docs/pair_granular_disk.rst.
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(granular/disk,PairGranularDisk);
// clang-format on
#else

#ifndef LMP_PAIR_GRANULAR_DISK_H
#define LMP_PAIR_GRANULAR_DISK_H

#include "pair.h"

namespace LAMMPS_NS {

class PairGranularDisk : public Pair {
 public:
  PairGranularDisk(class LAMMPS *);
  ~PairGranularDisk() override;

  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  void write_restart_settings(FILE *) override;
  void read_restart_settings(FILE *) override;
  double single(int, int, int, int, double, double, double, double &) override;
  void *extract(const char *, int &) override;
  double memory_usage() override;
  double atom2cut(int) override;
  double radii2cut(double, double) override;

  // the damping models pair granular names (the same words in pair_coeff)
  enum Damping { VELOCITY = 0, TSUJI = 1 };

  // one type pair's law as the hot loop reads it: F = kn delta - damp D vnnr,
  // D = 1 (velocity) or sqrt(meff kn) (tsuji), and F at least fn_floor (0 with
  // limit_damping, else -infinity); 32 bytes
  struct Law {
    double kn;
    double damp;
    double fn_floor;
    int damping;
  };

 protected:
  double cutoff_global;    // pair_style's optional cutoff, -1: from the radii

  // per type pair, as pair_coeff gave them (after mixing in init_one); damp
  // is the coefficient the force uses (tsuji: Tsuji's polynomial of the
  // typed value); eta_tsuji and gamma_velocity are extract()'s eta and gamma
  double **kn, **damp, **eta_tsuji, **gamma_velocity;
  double **cutoff_type;    // the cutoff keyword, -1: none
  int **damping, **limit_damping;

  Law *law;    // the hot loop's table: law[itype * (ntypes + 1) + jtype]
  int freeze_group_bit;
  double *onerad_dynamic, *onerad_frozen, *maxrad_dynamic, *maxrad_frozen;

  void allocate();
  template <int EVFLAG, int NEWTON_PAIR, int FREEZE> void eval();
};

}    // namespace LAMMPS_NS

#endif
#endif
