/* -*- c++ -*- ----------------------------------------------------------
   sandswim - swimmers in granular media
   fix wall/disk: flat, frictionless, specular walls y = lo and y = hi for
   2D disks, a Hooke normal force kn * overlap (and an optional velocity
   dashpot): what fix wall/gran granular hooke KN GAMMA damping velocity
   tangential linear_nohistory 0 0 yplane LO HI computes, without the rest.
   See docs/fix_wall_disk.rst.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(wall/disk,FixWallDisk);
// clang-format on
#else

#ifndef LMP_FIX_WALL_DISK_H
#define LMP_FIX_WALL_DISK_H

#include "fix.h"

namespace LAMMPS_NS {

class FixWallDisk : public Fix {
 public:
  FixWallDisk(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void setup(int) override;
  void min_setup(int) override;
  void post_force(int) override;
  void min_post_force(int) override;
  double compute_scalar() override;
  double compute_vector(int) override;
  void *extract(const char *, int &) override;

  // layout of the global vector (0-based here, f_ID[n] = index + 1)
  enum Output { FORCE_LO, FORCE_HI, NCONTACT_LO, NCONTACT_HI, NOUTPUT };

 private:
  double kn;        // normal stiffness (force/distance)
  double gamma;     // normal velocity damping (force/velocity), 0: elastic
  double lo, hi;    // the walls' heights (has_lo, has_hi: given, not NULL)
  int has_lo, has_hi;

  // this rank's sums of the last force evaluation, [NOUTPUT] = elastic energy
  double local[NOUTPUT + 1];
  double total[NOUTPUT + 1];
  int reduced;    // 1 once total holds the sums of the last evaluation

  template <int LO, int HI> void wall_contacts();
  void reduce();
  void check_timestep();
};

}    // namespace LAMMPS_NS

#endif
#endif
