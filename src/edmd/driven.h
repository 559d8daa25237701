/* ----------------------------------------------------------------------
   sandswim - event-driven engine (internal): the driven disk's kernels
   (driven.cpp).  A scene with a driven disk runs one of two kernels of its
   own, with walls and dissipation compiled in and switched by the scene
   at run time, and no swimmer (the scene refuses both together); they live
   in their own translation unit, so the 16 kernels of engine.cpp are
   compiled exactly as without them
   (core.h has the overview of the algorithm, docs/edmd.md the driven disk)
------------------------------------------------------------------------- */

#ifndef SANDSWIM_EDMD_DRIVEN_H
#define SANDSWIM_EDMD_DRIVEN_H

#include "state.h"

#include <string>

namespace sandswim {
namespace edmd {

  using DrivenFlat = Features<false, true, false, true, true>;
  using DrivenGravity = Features<true, true, false, true, true>;

  // the event loop of a scene with a driven disk, up to time t
  void run_driven_kernel(State &s, double t);
  // its name for Engine::kernel()
  std::string driven_kernel_name(const State &s);
  // the driven disk has no floor or lid events: an InputError when it
  // reaches either (at the setup and at its shell exits)
  void driven_check_walls(const State &s);
  // the momentum sink: every grain to "now", their mass-weighted mean x
  // velocity taken from each, every slot's event predicted again (a shift
  // common to all grains leaves each pair's relative motion and every
  // floor and lid event as they were; shell exits and the driven disk's
  // events change)
  void remove_grain_momentum_x(State &s);

}    // namespace edmd
}    // namespace sandswim

#endif
