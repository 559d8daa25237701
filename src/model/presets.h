/* ----------------------------------------------------------------------
   sandswim - the numbers of the contact presets (potentials/*.lmp) and
   of the bed tool, derived from the paper's constants (paper.h) and the
   contact law (contact.h).  sandswim.presets and sandswim.beds take them
   through sandswim._model; no formula is retyped in Python.

   The bed's grains: diameters uniform on GRAIN_DIAMETER +- GRAIN_POLYDISPERSITY
   (1 +- 0.15), area density SAND_DENSITY.  A preset's grain-grain contact
   is a Hooke spring of stiffness kn with the sand's restitution
   (SAND_RESTITUTION = 0.7) through LAMMPS' "damping tsuji"; its timestep
   is set from the contact time of the lightest pair, two grains of the
   smallest diameter.
------------------------------------------------------------------------- */

#ifndef SANDSWIM_MODEL_PRESETS_H
#define SANDSWIM_MODEL_PRESETS_H

#include "contact.h"
#include "paper.h"
#include "stroke.h"

namespace sandswim {

// smallest and largest grain diameter of the bed (0.85 and 1.15)
inline constexpr double grain_diameter_min()
{
  return PaperDefaults::GRAIN_DIAMETER - PaperDefaults::GRAIN_POLYDISPERSITY;
}

inline constexpr double grain_diameter_max()
{
  return PaperDefaults::GRAIN_DIAMETER + PaperDefaults::GRAIN_POLYDISPERSITY;
}

// effective mass of two sand grains of diameter d (2D: area masses)
inline double grain_pair_effective_mass(double diameter)
{
  const double m = disk_mass(PaperDefaults::SAND_DENSITY, diameter, 2);
  return effective_mass(m, m);
}

// a preset's grain-grain contact: stiffness kn, the sand's restitution
inline HookeContact grain_contact(double kn)
{
  return HookeContact::with_restitution(kn, PaperDefaults::SAND_RESTITUTION);
}

// duration of a binary contact of two grains of diameter d at stiffness kn
inline double grain_contact_time(double kn, double diameter)
{
  return grain_contact(kn).contact_time(grain_pair_effective_mass(diameter));
}

// the value a preset types after "hooke kn" with "damping tsuji" (LAMMPS
// maps it through Tsuji's polynomial to the eta of the sand's restitution)
inline double grain_tsuji_input()
{
  return tsuji_input_for_restitution(PaperDefaults::SAND_RESTITUTION);
}

}    // namespace sandswim

#endif
