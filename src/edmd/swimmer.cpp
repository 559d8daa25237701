/* ----------------------------------------------------------------------
   sandswim - event-driven engine: the swimmer's bond energy, rate
   segments and stroke boundaries (booked in the model's stroke ledger)
------------------------------------------------------------------------- */

#include "swimmer.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace sandswim {
namespace edmd {

  /* ----------------------------------------------------------------------
   swimmer: bond energy and the stroke's rate segments
------------------------------------------------------------------------- */

  double bond_energy(const State &s)
  {
    if (!s.sw.on) return 0.0;
    double xa, ya, vxa, vya, xp, yp, vxp, vyp;
    s.state_at(s.sw.disk[0], s.now, xa, ya, vxa, vya);
    s.state_at(s.sw.disk[1], s.now, xp, yp, vxp, vyp);
    const double dx = s.min_image_x(xa - xp), dy = s.min_image_y(ya - yp);
    const double ext = std::sqrt(dx * dx + dy * dy) - s.l0_at(s.now);
    return 0.5 * s.sw.K * ext * ext;
  }

  void swimmer_set_segment(State &s, long index, int sub)
  {
    SwimmerState &w = s.sw;
    const StrokeParams &p = w.params;
    w.seg_index = index;
    w.seg_sub = sub;
    if (index < 0) {
      w.phase = -1;
      w.seg_end = w.start;
      w.base_t = 0.0;
      w.base_r[0] = 0.5 * p.dminus;
      w.base_r[1] = 0.5 * p.dplus;
      w.rate_r[0] = w.rate_r[1] = 0.0;
      return;
    }
    w.phase = static_cast<int>(index % 4);
    const double t0 = w.start + static_cast<double>(index) * p.period;
    // the model's rate segments of the phase (one, or two when a fast
    // deflation ends within B or D)
    const PhaseSegment seg = phase_segment(p, w.phase, sub);
    const double begin = t0 + seg.begin, end = t0 + seg.end;
    w.seg_end = end;
    const double tmid = 0.5 * (begin + end);
    const StrokeState st = Stroke(p).at(tmid - w.start);
    w.base_t = tmid;
    w.base_r[0] = 0.5 * st.da;
    w.base_r[1] = 0.5 * st.dp;
    w.rate_r[0] = 0.5 * st.da_rate;
    w.rate_r[1] = 0.5 * st.dp_rate;
  }

  static void swimmer_midpoint(const State &s, double &mx, double &my)
  {
    const int a = s.sw.disk[0], p = s.sw.disk[1];
    double xa, ya, vxa, vya, xp, yp, vxp, vyp;
    s.state_at(a, s.now, xa, ya, vxa, vya);
    s.state_at(p, s.now, xp, yp, vxp, vyp);
    xa += s.imgx[a] * s.Lx;
    xp += s.imgx[p] * s.Lx;
    ya += s.imgy[a] * s.Ly;
    yp += s.imgy[p] * s.Ly;
    mx = 0.5 * (xa + xp);
    my = 0.5 * (ya + yp);
  }

  /* ----------------------------------------------------------------------
   a stroke boundary (the clock's first event included): the ledger starts
   at the clock's first event, with the direction posterior -> anterior and
   the midpoint then; later boundaries close the open stroke, with the
   actuators' work over it (inflation, kicks, bond energy change), and
   write its row
------------------------------------------------------------------------- */

  void swimmer_stroke_boundary(State &s)
  {
    SwimmerState &w = s.sw;
    double mid[3] = {0.0, 0.0, 0.0};
    swimmer_midpoint(s, mid[0], mid[1]);
    const double U = bond_energy(s);
    if (!w.ledger.started()) {
      double xa, ya, vxa, vya, xp, yp, vxp, vyp;
      s.state_at(w.disk[0], s.now, xa, ya, vxa, vya);
      s.state_at(w.disk[1], s.now, xp, yp, vxp, vyp);
      const double axis[3] = {s.min_image_x(xa - xp), s.min_image_y(ya - yp), 0.0};
      if (!w.ledger.start(axis, mid, 0))
        throw std::logic_error("edmd: the swimmer's disks are concentric at the clock's start");
    } else {
      w.ledger.add_actuator(w.stroke_inflation + w.stroke_kicks + U - w.stroke_U0);
      const StrokeRecord r = w.ledger.close(s.now, mid);
      w.records.push_back(r);
      if (s.strokes_out.is_open()) {
        const std::string why = s.strokes_out.write(r);
        if (!why.empty()) throw IOError(why);
      }
    }
    w.stroke_inflation = 0.0;
    w.stroke_kicks = 0.0;
    w.stroke_U0 = U;
  }

}    // namespace edmd
}    // namespace sandswim
