/* -*- c++ -*- ----------------------------------------------------------
   sandswim - swimmers in granular media
   compute packing/grid: the packing-fraction field phi(x, y) of the
   group's disks on a regular grid (exact area deposit, Gaussian smoothing
   by FFT: src/field), and the void around the swimmer measured from it.
   See docs/compute_packing_grid.rst and docs/packing.md.
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(packing/grid,ComputePackingGrid);
// clang-format on
#else

#ifndef LMP_COMPUTE_PACKING_GRID_H
#define LMP_COMPUTE_PACKING_GRID_H

#include "compute.h"

#include <cstdio>
#include <string>

namespace sandswim {
namespace field {
  class PackingField;
}
}    // namespace sandswim

namespace LAMMPS_NS {

class ComputePackingGrid : public Compute {
 public:
  // the fixed elements of the vector (docs/compute_packing_grid.rst)
  enum {
    VOID_AREA,
    REGION_AREA,
    VOID_FRACTION,
    DEPOSITED,
    OUTSIDE,
    PROFILE_START,
    PROFILE_STEP,
    NFIXED
  };

  ComputePackingGrid(class LAMMPS *, int, char **);
  ~ComputePackingGrid() override;
  void init() override;
  double compute_scalar() override;
  void compute_vector() override;
  void compute_array() override;
  double memory_usage() override;

 private:
  int nx, ny;
  double sigma, threshold, radius, max_bytes;
  int nshell, nprofile;
  int ybounds_set;
  double ybound_lo, ybound_hi;
  std::string swimmer_id;
  int swimmer_fix;    // index of fix swimmer, or -1 when the swimmer is a group
  int swimmer_groupbit;
  tagint swimmer_tags[2];    // group: the lower ID is disk 0 (the anterior)
  std::string filename;
  FILE *fp;
  sandswim::field::PackingField *field;
  bigint evaluated_step;    // the step of the last evaluation, -1: none since init

  void evaluate();
  void swimmer_disks(double *);
  void write_frame();
};

}    // namespace LAMMPS_NS

#endif
#endif
