/* ----------------------------------------------------------------------
   sandswim - event-driven engine: the driven disk's kernels and checks
   (driven.h; docs/edmd.md, The driven disk)
------------------------------------------------------------------------- */

#include "driven.h"

#include "core.h"
#include "messages.h"

namespace sandswim {
namespace edmd {

  void run_driven_kernel(State &s, double t)
  {
#ifdef SANDSWIM_EDMD_FLAT_ONLY
    (void) s;
    (void) t;
    throw InputError("this engine was built with SANDSWIM_EDMD_FLAT_ONLY (a benchmark's "
                     "reference): it has no driven-disk kernel");
#else
    if (s.g > 0.0 || s.force_gravity_kernel)
      run_until<DrivenGravity>(s, t);
    else
      run_until<DrivenFlat>(s, t);
#endif
  }

  std::string driven_kernel_name(const State &s)
  {
    return std::string(s.g > 0.0 || s.force_gravity_kernel ? "gravity" : "flat") +
        " walls dissipation driven";
  }

  void driven_check_walls(const State &s)
  {
    const int i = s.drv.disk;
    double x, y, vx, vy;
    s.body_at(i, s.now, x, y, vx, vy);
    const double r = s.disk[i].r;
    std::string where;
    // touching counts (to round-off): its floor event comes when it touches
    const double tol = 1e-9 * r;
    if (!s.periodic_y && y - r <= s.ywall + tol)
      where = "the floor at y = " + message_number(s.ywall + s.ylo);
    if (s.lid) {
      double yl, vl;
      s.lid_at(s.now, yl, vl);
      if (y + r >= yl - tol) where = "the lid at y = " + message_number(yl + s.ylo);
    }
    if (!where.empty())
      throw InputError("driven: the driven disk (atom " + std::to_string(s.id[i]) + ", diameter " +
                       message_number(2.0 * r) + ") at y = " + message_number(y + s.ylo) +
                       " reaches " + where + " at t = " + message_number(s.now) +
                       "; it has no floor or lid collisions: keep it inside the bed "
                       "(driven_vy, its start height)");
  }

  namespace {

    using AllFlat = Features<false, true, true, true>;
    using AllGravity = Features<true, true, true, true>;

    template <class F> void sink(State &s)
    {
      double p = 0.0, m = 0.0;
      for (int i = 0; i < s.n; ++i) {
        if (s.aux[i].kind != GRAIN) continue;
        advance<F>(s, i);
        p += s.cold[i].m * s.disk[i].vx;
        m += s.cold[i].m;
      }
      if (!(m > 0.0)) return;
      const double u = p / m;
      double ke = 0.0;
      for (int i = 0; i < s.n; ++i) {
        if (s.aux[i].kind != GRAIN) continue;
        const double v = s.disk[i].vx;
        s.disk[i].vx = v - u;
        ke += 0.5 * s.cold[i].m * (v * v - (v - u) * (v - u));
      }
      s.sink_momentum += p;
      s.sink_energy += ke;
      // the setup's predictions (general features: valid for every kernel)
      for (int i = 0; i < s.n; ++i) predict<F>(s, i);
      if (s.lid) predict_lid<F>(s);
    }

  }    // namespace

  void remove_grain_momentum_x(State &s)
  {
    if (s.sw.on) throw InputError("momentum_every: not with a swimmer");
    const bool g = s.g > 0.0;
    if (s.drv.on) {
      if (g)
        sink<DrivenGravity>(s);
      else
        sink<DrivenFlat>(s);
    } else if (g) {
      sink<AllGravity>(s);
    } else {
      sink<AllFlat>(s);
    }
  }

}    // namespace edmd
}    // namespace sandswim
