/* ----------------------------------------------------------------------
   sandswim - event-driven engine (internal): every interval key of a scene
   against the run it is about to make (model: output_bounds.h, the one
   home of the bounds): dump_every, thermo_every, checkpoint_every, the
   driven disk's momentum_every and the swimmer's bond kicks (bond_dt)
------------------------------------------------------------------------- */

#ifndef SANDSWIM_EDMD_INTERVALS_H
#define SANDSWIM_EDMD_INTERVALS_H

#include "state.h"

namespace sandswim {
namespace edmd {

  // an InputError when an interval would make more outputs (or clock
  // events) between now and tend than its kind's bound; the message names
  // the key, its value, the count, the bound and the least interval it allows
  // (outputs false: only the clock events, for run_until, which writes nothing)
  void check_run_intervals(const State &s, double tend, bool outputs = true);

  // the run's output clock did not advance past tnext (an interval below
  // the resolution of the time at tnext): a WatchdogError naming the keys
  [[noreturn]] void output_clock_stalled(const State &s, double tnext);

}    // namespace edmd
}    // namespace sandswim

#endif
