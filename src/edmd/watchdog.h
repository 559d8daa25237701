/* ----------------------------------------------------------------------
   sandswim - event-driven engine (internal): the watchdogs: the per-
   disk collapse watchdog (inline, at collisions) and the global runaway
   watchdog (watchdog.cpp, every block of events)
   (core.h has the overview of the algorithm)
------------------------------------------------------------------------- */

#ifndef SANDSWIM_EDMD_WATCHDOG_H
#define SANDSWIM_EDMD_WATCHDOG_H

#include "state.h"

#include <string>

namespace sandswim {
namespace edmd {

  /* ----------------------------------------------------------------------
   watchdog: too many events for one particle within a tiny window
------------------------------------------------------------------------- */

  std::string watchdog_message(const State &s, int i);    // watchdog.cpp
  // a block of events is done: its rate and time step against the bounds
  void global_watchdog(State &s);    // watchdog.cpp
  // the global watchdog's block, bounds and history from the scene
  void global_watchdog_reset(State &s, const Scene &sc);    // watchdog.cpp

  inline void watchdog(State &s, int i)
  {
    Cold &c = s.cold[i];
    if (s.now - c.wd_start > s.wd_window) {
      c.wd_start = s.now;
      c.wd_count = 0;
    }
    if (++c.wd_count > s.wd_max) throw WatchdogError(watchdog_message(s, i));
  }

}    // namespace edmd
}    // namespace sandswim

#endif
