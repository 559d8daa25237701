/* ----------------------------------------------------------------------
   sandswim - event-driven engine (internal): the next event: the event
   table's bookkeeping, each disk's next event (pairs, floor, lid, shell
   exit; a swimmer disk's with its growth) and the lid's
   (from the exact times of event_times.h; core.h has the overview of the
   algorithm)
------------------------------------------------------------------------- */

#ifndef SANDSWIM_EDMD_NEXT_EVENT_H
#define SANDSWIM_EDMD_NEXT_EVENT_H

#include "state.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace sandswim {
namespace edmd {

  /* ---------------------------------------------------------------------- */

  inline uint32_t count_of(const State &s, int slot)
  {
    return slot < s.n ? s.disk[slot].count : s.scount[slot - s.n];
  }

  // event of disk i (a particle partner, or the lid, or none)
  inline void set_event(State &s, int i, double tau, int type, int partner)
  {
    Disk &d = s.disk[i];
    d.type = type;
    d.partner = partner;
    d.pcount = partner >= 0 ? count_of(s, partner) : 0u;
    s.calendar.update(i, s.now + tau);
  }

  // event of the lid or the clock slot
  inline void set_special_event(State &s, int slot, double tau, int type, int partner)
  {
    Event &e = s.sev[slot - s.n];
    e.t = s.now + tau;
    e.type = type;
    e.partner = partner;
    e.pcount = partner >= 0 ? count_of(s, partner) : 0u;
    s.calendar.update(slot, e.t);
  }

  // any slot's event, with its time from the calendar
  inline Event event_of(const State &s, int slot)
  {
    if (slot >= s.n) return s.sev[slot - s.n];
    const Disk &d = s.disk[slot];
    return Event{s.calendar.time_of(slot), d.type, d.partner, d.pcount, 0u};
  }

  /* ----------------------------------------------------------------------
   `ok ? a : b` and max(x, 0) without branches, by bit masks: the approach
   test is a coin flip per neighbour, and the compiler makes branches of
   the ternaries, which would be mispredicted half the time
------------------------------------------------------------------------- */

  inline double select_double(bool ok, double a, double b)
  {
    uint64_t ba, bb;
    std::memcpy(&ba, &a, sizeof ba);
    std::memcpy(&bb, &b, sizeof bb);
    const uint64_t mask = static_cast<uint64_t>(0) - static_cast<uint64_t>(ok);
    const uint64_t r = (ba & mask) | (bb & ~mask);
    double out;
    std::memcpy(&out, &r, sizeof out);
    return out;
  }

  // `ok ? t : NEVER`
  inline double select_time(bool ok, double t)
  {
    return select_double(ok, t, NEVER);
  }

  inline double max_zero(double x)
  {
#if defined(__SSE2__)
    return _mm_cvtsd_f64(_mm_max_sd(_mm_set_sd(x), _mm_setzero_pd()));
#else
    return x > 0.0 ? x : 0.0;
#endif
  }

  /* ----------------------------------------------------------------------
   shell exit of a grain
------------------------------------------------------------------------- */

  template <class F> inline double rebuild_tau(const State &s, int i)
  {
    const Disk &d = s.disk[i];
    const double d0x = s.min_image_x(d.x - s.aux[i].bx);
    const double d0y = s.min_image_y(d.y - s.aux[i].by);
    if (F::GRAVITY)
      return shell_time_bound(std::sqrt(d0x * d0x + d0y * d0y),
                              std::sqrt(d.vx * d.vx + d.vy * d.vy), s.g, s.shell);
    return shell_time(d0x, d0y, d.vx, d.vy, s.shell);
  }

  /* ----------------------------------------------------------------------
   predictions; the particle is at "now"
------------------------------------------------------------------------- */

  template <class F> void predict_swimmer(State &s, int i);
  template <class F> void predict_driven(State &s, int i);

  template <class F> void predict(State &s, int i)
  {
    if (F::SWIMMER && s.aux[i].kind != GRAIN) {
      predict_swimmer<F>(s, i);
      return;
    }
    if (F::DRIVEN && s.aux[i].kind == DRIVEN_DISK) {
      predict_driven<F>(s, i);
      return;
    }
    const Disk di = s.disk[i];
    const double now = s.now;
    double best = rebuild_tau<F>(s, i);
    int type = EV_REBUILD, partner = -1;

    const int32_t *list = &s.nb[static_cast<std::size_t>(i) * s.cap];
    const int nn = s.aux[i].nnb;
    // start every neighbour's cache line on its way before the first is used
    for (int k = 0; k < nn; ++k) __builtin_prefetch(&s.disk[list[k]]);
    int k = 0;
#if defined(__SSE2__) && !defined(SANDSWIM_EDMD_SCALAR)
    // two neighbours at a time: lane by lane the same IEEE operations in the
    // same order as the scalar loop below, so the same roots bit for bit
    if (nn >= 2) {
      const __m128d zero = _mm_setzero_pd();
      const __m128d never = _mm_set1_pd(NEVER);
      const __m128d vnow = _mm_set1_pd(now);
      const __m128d xi = _mm_set1_pd(di.x), yi = _mm_set1_pd(di.y);
      const __m128d vxi = _mm_set1_pd(di.vx), vyi = _mm_set1_pd(di.vy);
      const __m128d ri = _mm_set1_pd(di.r);
      const __m128d Lx = _mm_set1_pd(s.Lx), hLx = _mm_set1_pd(s.hLx), mhLx = _mm_set1_pd(-s.hLx);
      const __m128d Ly = _mm_set1_pd(s.Ly), hLy = _mm_set1_pd(s.hLy), mhLy = _mm_set1_pd(-s.hLy);
      const __m128d half_g = _mm_set1_pd(0.5 * s.g), g = _mm_set1_pd(s.g);
      // x - L where x > h, x + L where x < -h, else x (min_image_x's branches)
      auto image = [](__m128d x, __m128d L, __m128d h, __m128d mh) {
        const __m128d hi = _mm_cmpgt_pd(x, h), lo = _mm_cmplt_pd(x, mh);
        const __m128d mid = _mm_andnot_pd(_mm_or_pd(hi, lo), x);
        return _mm_or_pd(
            mid, _mm_or_pd(_mm_and_pd(hi, _mm_sub_pd(x, L)), _mm_and_pd(lo, _mm_add_pd(x, L))));
      };
      for (; k + 1 < nn; k += 2) {
        const int j0 = list[k], j1 = list[k + 1];
        const Disk &a = s.disk[j0];
        const Disk &b = s.disk[j1];
        const __m128d dt = _mm_sub_pd(vnow, _mm_setr_pd(a.t, b.t));
        const __m128d vxj = _mm_setr_pd(a.vx, b.vx), vyj = _mm_setr_pd(a.vy, b.vy);
        __m128d dx = _mm_sub_pd(_mm_add_pd(_mm_setr_pd(a.x, b.x), _mm_mul_pd(vxj, dt)), xi);
        __m128d dy = _mm_sub_pd(_mm_add_pd(_mm_setr_pd(a.y, b.y), _mm_mul_pd(vyj, dt)), yi);
        __m128d dvy = _mm_sub_pd(vyj, vyi);
        if (F::GRAVITY) {
          dy = _mm_sub_pd(dy, _mm_mul_pd(_mm_mul_pd(half_g, dt), dt));
          dvy = _mm_sub_pd(dvy, _mm_mul_pd(g, dt));
        }
        dx = image(dx, Lx, hLx, mhLx);
        if (s.periodic_y) dy = image(dy, Ly, hLy, mhLy);
        const __m128d dvx = _mm_sub_pd(vxj, vxi);
        const __m128d bb = _mm_add_pd(_mm_mul_pd(dx, dvx), _mm_mul_pd(dy, dvy));
        const __m128d sig = _mm_add_pd(ri, _mm_setr_pd(a.r, b.r));
        const __m128d c =
            _mm_sub_pd(_mm_add_pd(_mm_mul_pd(dx, dx), _mm_mul_pd(dy, dy)), _mm_mul_pd(sig, sig));
        const __m128d v2 = _mm_add_pd(_mm_mul_pd(dvx, dvx), _mm_mul_pd(dvy, dvy));
        const __m128d disc = _mm_sub_pd(_mm_mul_pd(bb, bb), _mm_mul_pd(v2, c));
        const __m128d den = _mm_sub_pd(_mm_sqrt_pd(_mm_max_pd(disc, zero)), bb);
        const __m128d ok = _mm_and_pd(_mm_cmplt_pd(bb, zero), _mm_cmpge_pd(disc, zero));
        const __m128d tau = _mm_or_pd(_mm_and_pd(ok, _mm_div_pd(_mm_max_pd(c, zero), den)),
                                      _mm_andnot_pd(ok, never));
        const double t0 = _mm_cvtsd_f64(tau), t1 = _mm_cvtsd_f64(_mm_unpackhi_pd(tau, tau));
        const bool e0 = t0 < best;
        best = select_double(e0, t0, best);
        partner = e0 ? j0 : partner;
        const bool e1 = t1 < best;
        best = select_double(e1, t1, best);
        partner = e1 ? j1 : partner;
      }
    }
#endif
    for (; k < nn; ++k) {
      const int j = list[k];
      const Disk &dj = s.disk[j];
      const double dt = now - dj.t;
      double dx = dj.x + dj.vx * dt - di.x;
      double dy = dj.y + dj.vy * dt - di.y;
      double dvy = dj.vy - di.vy;
      if (F::GRAVITY) {
        dy -= 0.5 * s.g * dt * dt;
        dvy -= s.g * dt;
      }
      dx = s.min_image_x(dx);
      dy = s.min_image_y(dy);
      const double dvx = dj.vx - di.vx;
      // no branch: the root where the disks approach (b < 0) and meet
      // (disc >= 0), else NEVER; the earliest kept with selects.  An overlap
      // left by round-off (c <= 0) collides now.  (den > 0 when b < 0;
      // otherwise the quotient, inf or NaN, is not selected.)
      const double b = dx * dvx + dy * dvy;
      const double sig = di.r + dj.r;
      const double c = dx * dx + dy * dy - sig * sig;
      const double v2 = dvx * dvx + dvy * dvy;
      const double disc = b * b - v2 * c;
      const double den = std::sqrt(max_zero(disc)) - b;
      const double tau = select_time((b < 0.0) & (disc >= 0.0), max_zero(c) / den);
      const bool earlier = tau < best;
      best = select_double(earlier, tau, best);
      partner = earlier ? j : partner;
    }
    if (partner >= 0) type = EV_PAIR;

    if (F::WALLS || F::SWIMMER || F::DRIVEN) {
      const uint8_t f = s.aux[i].flags;
      if (f) {
        if (F::WALLS && (f & NEAR_WALL)) {
          const double h0 = di.y - di.r - s.ywall;
          const double tau = F::GRAVITY ? floor_time(h0, di.vy, s.g) : floor_time_flat(h0, di.vy);
          if (tau < best) {
            best = tau;
            type = EV_WALL;
            partner = -1;
          }
        }
        if (F::WALLS && (f & NEAR_LID)) {
          double yl, vl;
          s.lid_at(now, yl, vl);
          const double tau = lid_time(yl - di.y - di.r, vl - di.vy);
          if (tau < best) {
            best = tau;
            type = EV_LID;
            partner = s.LID;
          }
        }
        if (F::DRIVEN && (f & NEAR_D)) {
          // the driven disk flies straight from its own time (no gravity)
          const int j = s.drv.disk;
          const Disk &dj = s.disk[j];
          const double dt = now - dj.t;
          const double dx = s.min_image_x(dj.x + dj.vx * dt - di.x);
          const double dy = s.min_image_y(dj.y + dj.vy * dt - di.y);
          const double tau = driven_pair_time(dx, dy, dj.vx - di.vx, dj.vy - di.vy,
                                              F::GRAVITY ? s.g : 0.0, di.r + dj.r, best);
          if (tau < best) {
            best = tau;
            type = EV_DRIVEN;
            partner = j;
          }
        }
        for (int k = 0; F::SWIMMER && k < 2; ++k) {
          if (!(f & (NEAR_A << k))) continue;
          const int j = s.sw.disk[k];
          double xj, yj, vxj, vyj;
          s.state_at(j, now, xj, yj, vxj, vyj);
          const double dx = s.min_image_x(xj - di.x);
          const double dy = s.min_image_y(yj - di.y);
          const double tau = growing_pair_time(dx, dy, vxj - di.vx, vyj - di.vy,
                                               di.r + s.sw_radius(k, now), s.sw.rate_r[k]);
          if (tau < best) {
            best = tau;
            type = EV_PAIR;
            partner = j;
          }
        }
      }
    }
    set_event(s, i, best, type, partner);
  }

  /* ---------------------------------------------------------------------- */

  template <class F> void predict_swimmer(State &s, int i)
  {
    const int k = s.sw_index(i);
    const Disk di = s.disk[i];
    const double now = s.now;
    const double rate = s.sw.rate_r[k];
    // shell exit including growth of the disk inside its bounding disk
    const double d0x = s.min_image_x(di.x - s.sw.bx[k]);
    const double d0y = s.min_image_y(di.y - s.sw.by[k]);
    const double used = std::sqrt(d0x * d0x + d0y * d0y) + di.r - (s.sw.bR[k] - s.sw.shell);
    double best = shell_time_bound(
        used, std::sqrt(di.vx * di.vx + di.vy * di.vy) + std::max(rate, 0.0), s.g, s.sw.shell);
    int type = EV_REBUILD, partner = -1;

    for (int j : s.swimlist[k].members) {
      double xj, yj, vxj, vyj;
      s.state_at(j, now, xj, yj, vxj, vyj);
      const double dx = s.min_image_x(xj - di.x);
      const double dy = s.min_image_y(yj - di.y);
      const double tau =
          growing_pair_time(dx, dy, vxj - di.vx, vyj - di.vy, di.r + s.disk[j].r, rate);
      if (tau < best) {
        best = tau;
        type = EV_PAIR;
        partner = j;
      }
    }
    {
      // the other swimmer disk
      const int j = s.sw.disk[1 - k];
      double xj, yj, vxj, vyj;
      s.state_at(j, now, xj, yj, vxj, vyj);
      const double dx = s.min_image_x(xj - di.x);
      const double dy = s.min_image_y(yj - di.y);
      const double tau =
          growing_pair_time(dx, dy, vxj - di.vx, vyj - di.vy, di.r + s.sw_radius(1 - k, now),
                            rate + s.sw.rate_r[1 - k]);
      if (tau < best) {
        best = tau;
        type = EV_PAIR;
        partner = j;
      }
    }
    if (!s.periodic_y) {
      const double tau = floor_time(di.y - di.r - s.ywall, di.vy - rate, s.g);
      if (tau < best) {
        best = tau;
        type = EV_WALL;
        partner = -1;
      }
    }
    if (s.lid) {
      double yl, vl;
      s.lid_at(now, yl, vl);
      const double tau = lid_time(yl - di.y - di.r, vl - di.vy - rate);
      if (tau < best) {
        best = tau;
        type = EV_LID;
        partner = s.LID;
      }
    }
    set_event(s, i, best, type, partner);
  }

  /* ----------------------------------------------------------------------
   the driven disk's own event: its shell exit (straight flight), or
   reaching the floor (driven_check_walls refuses that); its collisions
   are in its grains' slots, since its trajectory never changes
------------------------------------------------------------------------- */

  template <class F> void predict_driven(State &s, int i)
  {
    const Disk &d = s.disk[i];
    const double dt = s.now - d.t;
    const double d0x = s.min_image_x(d.x + d.vx * dt - s.drv.bx);
    const double d0y = s.min_image_y(d.y + d.vy * dt - s.drv.by);
    double tau = shell_time(d0x, d0y, d.vx, d.vy, s.drv.shell);
    // moving down: a rebuild also when it reaches the floor, which refuses it
    if (!s.periodic_y && d.vy < 0.0)
      tau = std::min(tau, max_zero((d.y + d.vy * dt - d.r - s.ywall) / -d.vy));
    set_event(s, i, tau, EV_REBUILD, -1);
  }

  /* ---------------------------------------------------------------------- */

  template <class F> void predict_lid(State &s)
  {
    const double now = s.now;
    const double yl = s.lid_y, vl = s.lid_vy;    // lid is at now
    double best = shell_time_bound(std::fabs(yl - s.lid_Y), std::fabs(vl), s.g, s.lid_shell);
    int type = EV_REBUILD, partner = -1;
    for (int j : s.lidlist.members) {
      const Disk &dj = s.disk[j];
      const double dt = now - dj.t;
      const double yj = dj.y + dj.vy * dt - 0.5 * s.g * dt * dt;
      const double vyj = dj.vy - s.g * dt;
      const double tau = lid_time(yl - yj - dj.r, vl - vyj);
      if (tau < best) {
        best = tau;
        type = EV_LID;
        partner = j;
      }
    }
    if (F::SWIMMER && s.sw.on) {
      for (int k = 0; k < 2; ++k) {
        const int j = s.sw.disk[k];
        double xj, yj, vxj, vyj;
        s.state_at(j, now, xj, yj, vxj, vyj);
        const double tau = lid_time(yl - yj - s.sw_radius(k, now), vl - vyj - s.sw.rate_r[k]);
        if (tau < best) {
          best = tau;
          type = EV_LID;
          partner = j;
        }
      }
    }
    set_special_event(s, s.LID, best, type, partner);
  }

}    // namespace edmd
}    // namespace sandswim

#endif
