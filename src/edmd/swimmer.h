/* ----------------------------------------------------------------------
   sandswim - event-driven engine (internal): the swimmer: its clock
   (rate changes and bond kicks), the stroke boundaries booked in the
   model's ledger, its work tally, and the bond energy (swimmer.cpp)
   (core.h has the overview of the algorithm)
------------------------------------------------------------------------- */

#ifndef SANDSWIM_EDMD_SWIMMER_H
#define SANDSWIM_EDMD_SWIMMER_H

#include "next_event.h"

#include <cmath>

namespace sandswim {
namespace edmd {

  /* ----------------------------------------------------------------------
   the stroke's rate segments, the ledger's stroke boundaries and the bond
   energy (swimmer.cpp)
------------------------------------------------------------------------- */

  void swimmer_set_segment(State &s, long index, int sub);
  void swimmer_stroke_boundary(State &s);
  double bond_energy(const State &s);

  /* ----------------------------------------------------------------------
   swimmer clock: next rate change or bond kick
------------------------------------------------------------------------- */

  inline double next_kick_time(const State &s)
  {
    return s.sw.kick_t0 + (static_cast<double>(s.sw.kick_k) + 0.5) * s.sw.h;
  }

  inline void predict_clock(State &s)
  {
    const double t = std::min(s.sw.seg_end, next_kick_time(s));
    Event &e = s.sev[s.CLOCK - s.n];
    e.t = t;
    e.type = EV_CLOCK;
    e.partner = -1;
    e.pcount = 0;
    s.calendar.update(s.CLOCK, t);
  }

  /* ----------------------------------------------------------------------
   work of a swimmer disk on its surroundings
------------------------------------------------------------------------- */

  inline void tally_swimmer_work(State &s, int k, double work, double translation, double inflation)
  {
    s.sw.total_work[k] += work;
    s.sw.total_translation[k] += translation;
    s.sw.total_disk_inflation[k] += inflation;
    // the ledger books work only while the stroke clock runs
    if (s.sw.ledger.started()) s.sw.ledger.add_work(k, s.sw.phase, work);
  }

  /* ----------------------------------------------------------------------
   swimmer clock events
------------------------------------------------------------------------- */

  template <class F> void clock_event(State &s)
  {
    SwimmerState &w = s.sw;
    const int a = w.disk[0], p = w.disk[1];
    advance<F>(s, a);
    advance<F>(s, p);
    ++s.n_clock;
    if (w.seg_end <= next_kick_time(s)) {
      // a rate change: the next segment of the stroke
      long index = w.seg_index;
      int sub = w.seg_sub;
      if (index < 0) {
        index = 0;
        sub = 0;
      } else if (sub + 1 < phase_segment_count(w.params, static_cast<int>(index % 4))) {
        sub = 1;
      } else {
        ++index;
        sub = 0;
      }
      if (sub == 0 && index % 4 == 0) swimmer_stroke_boundary(s);
      swimmer_set_segment(s, index, sub);
      advance<F>(s, a);    // radius and mass from the new segment
      advance<F>(s, p);
    } else {
      // a bond kick: impulse K (L0 - L) h along the bond
      Disk &da = s.disk[a];
      Disk &dp = s.disk[p];
      const double dx = s.min_image_x(da.x - dp.x);
      const double dy = s.min_image_y(da.y - dp.y);
      const double L = std::sqrt(dx * dx + dy * dy);
      const double nx = dx / L, ny = dy / L;
      const double imp = -w.K * (L - s.l0_at(s.now)) * w.h;
      const double ke0 = 0.5 * s.cold[a].m * (da.vx * da.vx + da.vy * da.vy) +
          0.5 * s.cold[p].m * (dp.vx * dp.vx + dp.vy * dp.vy);
      da.vx += imp / s.cold[a].m * nx;
      da.vy += imp / s.cold[a].m * ny;
      dp.vx -= imp / s.cold[p].m * nx;
      dp.vy -= imp / s.cold[p].m * ny;
      const double ke1 = 0.5 * s.cold[a].m * (da.vx * da.vx + da.vy * da.vy) +
          0.5 * s.cold[p].m * (dp.vx * dp.vx + dp.vy * dp.vy);
      w.total_kicks += ke1 - ke0;
      w.stroke_kicks += ke1 - ke0;
      ++w.kick_k;
      ++s.n_kick;
    }
    ++s.disk[a].count;
    ++s.disk[p].count;
    predict<F>(s, a);
    predict<F>(s, p);
    predict_clock(s);
  }

}    // namespace edmd
}    // namespace sandswim

#endif
