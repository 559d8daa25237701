/* ----------------------------------------------------------------------
   sandswim - registration of the sandswim styles into a LAMMPS instance
------------------------------------------------------------------------- */

#ifndef LMP_SANDSWIM_H
#define LMP_SANDSWIM_H

namespace LAMMPS_NS {
class LAMMPS;
}

namespace sandswim {
// insert every sandswim style into lmp's style maps (idempotent)
void register_styles(LAMMPS_NS::LAMMPS *lmp);
}    // namespace sandswim

extern "C" {
// C entry points: a LAMMPS handle (void * to LAMMPS_NS::LAMMPS) as the
// library interface and Python's lammps.lmp hand it out
int sandswim_register(void *lmp);
// NUL-separated style list, for diagnostics: "fix swimmer\0fix wall/lid\0\0"
const char *sandswim_styles();
// the standard entry point of LAMMPS' PLUGIN package ("plugin load")
void lammpsplugin_init(void *lmp, void *handle, void *regfunc);
}

#endif
