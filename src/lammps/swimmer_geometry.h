/* -*- c++ -*- ----------------------------------------------------------
   sandswim - swimmers in granular media
   fix swimmer's geometry, shared by its files (fix_swimmer.cpp,
   fix_swimmer_checks.cpp, fix_swimmer_contacts.cpp): the dot product and
   the one minimum-image rule of every site.  Not a style header (the
   style list takes fix_*.h), so it is named apart.
------------------------------------------------------------------------- */

#ifndef LMP_SANDSWIM_SWIMMER_GEOMETRY_H
#define LMP_SANDSWIM_SWIMMER_GEOMETRY_H

#include "domain.h"

namespace sandswim {

inline double dot3(const double *a, const double *b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* ----------------------------------------------------------------------
   the orthogonal minimum image, one period at most (every position is
   within a box length of the box): the one rule of every site (candidate
   lists, contacts, the bond's step, the disks' roles); inline, so the
   contact loop tests one flag and two bounds per component
------------------------------------------------------------------------- */

struct MinimumImage {
  int periodic[3];
  double prd[3], half[3];

  explicit MinimumImage(const LAMMPS_NS::Domain *domain) :
      periodic{domain->xperiodic, domain->yperiodic,
               domain->dimension == 3 ? domain->zperiodic : 0},
      prd{domain->prd[0], domain->prd[1], domain->prd[2]}, half{domain->prd_half[0],
                                                                domain->prd_half[1],
                                                                domain->prd_half[2]}
  {
  }

  double operator()(int k, double d) const
  {
    if (!periodic[k]) return d;
    return d > half[k] ? d - prd[k] : (d < -half[k] ? d + prd[k] : d);
  }

  void apply(double *del) const
  {
    for (int k = 0; k < 3; k++) del[k] = (*this)(k, del[k]);
  }
};

}    // namespace sandswim

#endif
