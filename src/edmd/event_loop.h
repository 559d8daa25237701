/* ----------------------------------------------------------------------
   sandswim - event-driven engine (internal): the event loop: pop,
   check, dispatch
   (core.h has the overview of the algorithm)
------------------------------------------------------------------------- */

#ifndef SANDSWIM_EDMD_EVENT_LOOP_H
#define SANDSWIM_EDMD_EVENT_LOOP_H

#include "collisions.h"
#include "neighbour_lists.h"
#include "swimmer.h"
#include "watchdog.h"

#include <cmath>

namespace sandswim {
namespace edmd {

  /* ----------------------------------------------------------------------
   the event loop: every event up to and including time tend
------------------------------------------------------------------------- */

  template <class F> void run_until(State &s, double tend)
  {
    while (true) {
      const int slot = s.calendar.top();
      const double t = s.calendar.top_time();
      if (!(t <= tend)) break;
      SANDSWIM_EDMD_DEBUG_CHECK(t >= s.now - 1e-12 * (1.0 + std::fabs(s.now)),
                                "edmd: event in the past");
      s.now = t;
      ++s.n_events;
      s.gw_ring[s.n_events & (State::GW_RING - 1)] = slot;
      if (--s.gw_left == 0) global_watchdog(s);
      // own event: disk line for a disk, the small table for lid and clock
      const Disk &own = s.disk[slot < s.n ? slot : 0];
      const Event e = slot < s.n ? Event{t, own.type, own.partner, own.pcount, 0u}
                                 : s.sev[slot - s.n];
      if ((F::WALLS || F::SWIMMER) && slot >= s.n) {
        if (F::WALLS && slot == s.LID) {
          if (e.type == EV_LID) {
            if (s.disk[e.partner].count != e.pcount) {
              ++s.n_invalid;
              advance_lid<F>(s);
              predict_lid<F>(s);
            } else {
              collide_lid<F>(s, e.partner);
            }
          } else {
            rebuild_lid<F>(s);
          }
        } else if (F::SWIMMER && slot == s.CLOCK) {
          clock_event<F>(s);
        }
        continue;
      }
      switch (e.type) {
        case EV_PAIR:
          if (s.disk[e.partner].count != e.pcount) {
            ++s.n_invalid;
            advance<F>(s, slot);
            predict<F>(s, slot);
          } else {
            collide_pair<F>(s, slot, e.partner);
          }
          break;
        case EV_REBUILD:
          rebuild<F>(s, slot);
          break;
        case EV_WALL:
          if (F::WALLS) collide_wall<F>(s, slot);
          break;
        case EV_LID:
          if (F::WALLS) {
            if (s.scount[0] != e.pcount) {
              ++s.n_invalid;
              advance<F>(s, slot);
              predict<F>(s, slot);
            } else {
              collide_lid<F>(s, slot);
            }
          }
          break;
        default:
          // a grain meets the driven disk (whose trajectory never changes,
          // so the event cannot be stale); in the other kernels no event
          // of this type exists
          if (F::DRIVEN && e.type == EV_DRIVEN) {
            collide_driven<F>(s, slot);
            break;
          }
          // no event: park it far away
          s.calendar.update(slot, NEVER);
          break;
      }
    }
    if (tend > s.now) s.now = tend;
  }

}    // namespace edmd
}    // namespace sandswim

#endif
