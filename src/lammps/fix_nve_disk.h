/* -*- c++ -*- ----------------------------------------------------------
   sandswim - swimmers in granular media
   fix nve/disk: velocity Verlet of the translation of 2D frictionless
   disks, x and y only, with an optional gravity along -y (in place of fix
   nve + fix enforce2d + fix gravity).  See docs/fix_nve_disk.rst.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(nve/disk,FixNVEDisk);
// clang-format on
#else

#ifndef LMP_FIX_NVE_DISK_H
#define LMP_FIX_NVE_DISK_H

#include "fix.h"

namespace LAMMPS_NS {

class FixNVEDisk : public Fix {
 public:
  FixNVEDisk(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void setup(int) override;
  void initial_integrate(int) override;
  void post_force(int) override;
  void final_integrate() override;
  void reset_dt() override;
  double compute_scalar() override;
  void *extract(const char *, int &) override;

 private:
  int has_gravity;    // 1: the gravity keyword was given
  double gravity;     // g: the force m g acts along -y
  double gvec[3];     // the acceleration (0, -g, 0), as fix gravity's "gvec"
  double dtv, dtf;

  template <int RMASS> void initial_integrate_mass();
  template <int RMASS> void final_integrate_mass();
  template <int RMASS> void add_gravity();
};

}    // namespace LAMMPS_NS

#endif
#endif
