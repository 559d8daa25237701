/* ----------------------------------------------------------------------
   sandswim - event-driven engine: state and event kernels (internal)

   Algorithm (docs/edmd.md has the long form):
   - one event per slot (disk, lid, swimmer clock) in the event calendar;
     an event names its partner and the partner's collision counter at
     prediction time; a popped event whose partner has changed its
     trajectory since is stale and only makes its owner predict again
   - lazy state: a disk's (x, y, v) is stored at its own time t and moved
     to "now" only when it takes part in an event
   - neighbour lists with a shell (Donev-style bounding disks): disk i stays
     within `shell` of its build position b_i until its rebuild event;
     i and j are neighbours when their bounding disks overlap; the lists
     are symmetric, so prediction only scans them; the cell grid holds
     build positions, which change only at rebuilds: no cell-crossing events
   - the lid and the two swimmer disks are "special bodies": not in the
     grid, each with its own member list of the grains that can reach it,
     and a flag bit on each member so a grain checks them without a scan
   - the kernels are templates on Features, one flag per optional effect:
     GRAVITY (parabolic flights, or straight ones with no g arithmetic at
     all), WALLS (floor and lid), SWIMMER, DISSIPATION (restitution < 1 and
     the TC model); the engine runs the kernel with exactly the scene's
     effects (engine.cpp, dispatch_run), so an effect that is off has no
     code in the event loop.  The general kernel (WALLS, SWIMMER and
     DISSIPATION compiled in, each switched by the scene at run time) is
     kept for benchmarks and for a test that every specialised kernel
     takes its trajectory bit for bit
   - a driven disk (DRIVEN): one disk at a prescribed constant velocity,
     infinitely massive in its collisions and not falling; a special body
     with a member list like a swimmer disk, its collisions predicted by
     its grains (a parabola relative to it under gravity: a quartic,
     event_times.h driven_pair_time); its scenes run two kernels of their own
     (driven.cpp), so the 16 above are compiled as without it
------------------------------------------------------------------------- */

#ifndef SANDSWIM_EDMD_CORE_H
#define SANDSWIM_EDMD_CORE_H

// the kernels by concept; none calls back into engine.cpp
#include "collisions.h"         // pair, floor, lid and driven-disk collisions
#include "driven.h"             // the driven disk's kernels (driven.cpp)
#include "event_loop.h"         // run_until<F>
#include "event_times.h"        // exact event times: pure functions of two bodies
#include "neighbour_lists.h"    // list rebuilds at shell exits
#include "next_event.h"         // the event table; the next event of a disk or the lid
#include "state.h"              // disks, State, advance()
#include "swimmer.h"            // the stroke clock, ledger boundaries (swimmer.cpp)
#include "watchdog.h"           // collapse and runaway watchdogs (watchdog.cpp)

#endif
