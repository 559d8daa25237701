/* ----------------------------------------------------------------------
   sandswim - event-driven engine (internal): collisions: disk-disk,
   floor and lid, with the TC model's restitution and the swimmer's work
   (core.h has the overview of the algorithm)
------------------------------------------------------------------------- */

#ifndef SANDSWIM_EDMD_COLLISIONS_H
#define SANDSWIM_EDMD_COLLISIONS_H

#include "next_event.h"
#include "swimmer.h"
#include "watchdog.h"

#include <algorithm>
#include <cmath>

namespace sandswim {
namespace edmd {

  /* ----------------------------------------------------------------------
   restitution e0 of a collision, unless a cure of inelastic collapse makes
   it elastic: the TC model (a partner collided less than tc ago; tlast: the
   latest partner's time), or the slow-impact rule (the normal approach
   speed below elastic_below: the restitution of viscoelastic contacts goes
   to 1 as the impact speed goes to 0, here as a step; 0 = off)
------------------------------------------------------------------------- */

  inline double tc_restitution(State &s, double e0, double tlast, double speed)
  {
    if (e0 < 1.0 && s.now - tlast < s.tc) {
      ++s.n_tc;
      return 1.0;
    }
    if (e0 < 1.0 && speed < s.v_elastic) {
      ++s.n_slow;
      return 1.0;
    }
    return e0;
  }

  /* ----------------------------------------------------------------------
   pair collision; i and j are brought to now
------------------------------------------------------------------------- */

  template <class F> void collide_pair(State &s, int i, int j)
  {
    if (F::SWIMMER && s.aux[i].kind == GRAIN && s.aux[j].kind != GRAIN)
      std::swap(i, j);    // i = swimmer
    // both neighbour lists on their way while the collision is resolved
    const int32_t *list_j = &s.nb[static_cast<std::size_t>(j) * s.cap];
    __builtin_prefetch(&s.nb[static_cast<std::size_t>(i) * s.cap]);
    __builtin_prefetch(list_j);
    advance<F>(s, i);
    advance<F>(s, j);
    Disk &a = s.disk[i];
    Disk &b = s.disk[j];
    Cold &ca = s.cold[i];
    Cold &cb = s.cold[j];
    const double dx = s.min_image_x(b.x - a.x);
    const double dy = s.min_image_y(b.y - a.y);
    const double dist = std::sqrt(dx * dx + dy * dy);
    const double nx = dx / dist, ny = dy / dist;
    const double sig = a.r + b.r;
    double sdot = 0.0;
    bool swim = false;
    if (F::SWIMMER) {
      swim = s.aux[i].kind != GRAIN;
      if (swim) sdot = s.rate_of(i) + s.rate_of(j);
    }
    const double u = (b.vx - a.vx) * nx + (b.vy - a.vy) * ny - sdot;
    const double ov = (sig - dist) / sig;
    if (ov > s.max_contact_overlap) s.max_contact_overlap = ov;
    SANDSWIM_EDMD_DEBUG_CHECK(std::fabs(ov) < 1e-8,
                              "edmd: collision off contact, atoms " + std::to_string(s.id[i]) +
                                  " " + std::to_string(s.id[j]));
    if (u >= 0.0) {
      ++s.n_null;
      if (F::WATCH) {
        watchdog(s, i);
        watchdog(s, j);
      }
      predict<F>(s, i);
      predict<F>(s, j);
      return;
    }
    double e = 1.0;
    if (F::DISSIPATION)
      e = tc_restitution(s, swim ? (s.aux[j].kind != GRAIN ? 1.0 : s.e_sg) : s.e_gg,
                         std::max(ca.tlast, cb.tlast), -u);
    const double mu = ca.m * cb.m / (ca.m + cb.m);
    const double J = -(1.0 + e) * mu * u;
    const double van = a.vx * nx + a.vy * ny;
    const double vbn = b.vx * nx + b.vy * ny;
    a.vx -= J / ca.m * nx;
    a.vy -= J / ca.m * ny;
    b.vx += J / cb.m * nx;
    b.vy += J / cb.m * ny;
    s.virial += J * dist;
    s.virial_yy += J * dist * ny * ny;
    ++s.n_pair;
    ++a.count;
    ++b.count;
    if (F::DISSIPATION) {
      if (e < 1.0) s.dissipated += 0.5 * mu * (1.0 - e * e) * u * u;
      ca.tlast = s.now;
      cb.tlast = s.now;
    }
    if (F::SWIMMER) {
      if (swim) {
        ++s.n_swimmer;
        s.sw.total_inflation += J * sdot;
        s.sw.stroke_inflation += J * sdot;
        if (s.aux[j].kind == GRAIN) {
          const double van2 = a.vx * nx + a.vy * ny;
          const double vbn2 = b.vx * nx + b.vy * ny;
          const double work = 0.5 * J * (vbn + vbn2);
          tally_swimmer_work(s, s.sw_index(i), work, 0.5 * J * (van + van2), J * sdot);
        }
      }
    }
    if (F::WATCH) {
      watchdog(s, i);
      watchdog(s, j);
    }
    (void) van;
    (void) vbn;
    // j's neighbours' lines on their way while i predicts
    for (int k = 0, nn = s.aux[j].nnb; k < nn; ++k) __builtin_prefetch(&s.disk[list_j[k]]);
    predict<F>(s, i);
    predict<F>(s, j);
  }

  /* ---------------------------------------------------------------------- */

  template <class F> void collide_wall(State &s, int i)
  {
    advance<F>(s, i);
    Disk &a = s.disk[i];
    Cold &ca = s.cold[i];
    const double rate = F::SWIMMER ? s.rate_of(i) : 0.0;
    const double w = a.vy - rate;
    if (w >= 0.0) {
      ++s.n_null;
      if (F::WATCH) watchdog(s, i);
      predict<F>(s, i);
      return;
    }
    const double e = F::DISSIPATION ? tc_restitution(s, s.e_wall, ca.tlast, -w) : 1.0;
    const double vy_new = rate - e * w;
    const double J = ca.m * (vy_new - a.vy);
    a.vy = vy_new;
    if (F::DISSIPATION) {
      s.dissipated += 0.5 * ca.m * (1.0 - e * e) * w * w;
      ca.tlast = s.now;
    }
    s.wall_impulse += J;
    if (F::SWIMMER && s.aux[i].kind != GRAIN) {
      s.sw.total_inflation += J * rate;
      s.sw.stroke_inflation += J * rate;
      ++s.n_swimmer;
    }
    ++s.n_wall;
    ++a.count;
    if (F::WATCH) watchdog(s, i);
    predict<F>(s, i);
  }

  /* ---------------------------------------------------------------------- */

  template <class F> void collide_lid(State &s, int i)
  {
    advance_lid<F>(s);
    advance<F>(s, i);
    Disk &a = s.disk[i];
    Cold &ca = s.cold[i];
    const double rate = F::SWIMMER ? s.rate_of(i) : 0.0;
    const double w = s.lid_vy - a.vy - rate;
    if (w >= 0.0) {
      ++s.n_null;
      if (F::WATCH) watchdog(s, i);
      predict<F>(s, i);
      predict_lid<F>(s);
      return;
    }
    const double e = F::DISSIPATION ? tc_restitution(s, s.e_lid, ca.tlast, -w) : 1.0;
    const double mu = ca.m * s.lid_mass / (ca.m + s.lid_mass);
    const double J = -(1.0 + e) * mu * w;
    const double vl0 = s.lid_vy, va0 = a.vy;
    s.lid_vy += J / s.lid_mass;
    a.vy -= J / ca.m;
    if (F::DISSIPATION) {
      s.dissipated += 0.5 * mu * (1.0 - e * e) * w * w;
      ca.tlast = s.now;
    }
    s.lid_impulse += J;
    if (F::SWIMMER && s.aux[i].kind != GRAIN) {
      s.sw.total_inflation += J * rate;
      s.sw.stroke_inflation += J * rate;
      tally_swimmer_work(s, s.sw_index(i), 0.5 * J * (vl0 + s.lid_vy), 0.5 * J * (va0 + a.vy),
                         J * rate);
      ++s.n_swimmer;
    }
    ++s.n_lidc;
    ++a.count;
    ++s.scount[0];
    if (F::WATCH) watchdog(s, i);
    predict<F>(s, i);
    predict_lid<F>(s);
  }

  /* ----------------------------------------------------------------------
   grain i meets the driven disk, which has an infinite mass: the grain
   reflects in the disk's frame, its normal velocity relative to the disk
   reversed and scaled by the swimmer's restitution (a grain-swimmer
   contact: the driven disk stands for a swimmer disk; elastic by default),
   the TC model looking at the grain's last collision only (as at the
   floor).  The disk keeps its velocity; it books the momentum it received
   and the work of the drive, J.V (J: the grain's momentum change)
------------------------------------------------------------------------- */

  template <class F> void collide_driven(State &s, int i)
  {
    advance<F>(s, i);
    Disk &a = s.disk[i];
    Cold &ca = s.cold[i];
    DrivenState &w = s.drv;
    const Disk &b = s.disk[w.disk];
    const double dt = s.now - b.t;
    const double dx = s.min_image_x(b.x + b.vx * dt - a.x);
    const double dy = s.min_image_y(b.y + b.vy * dt - a.y);
    const double dist = std::sqrt(dx * dx + dy * dy);
    const double nx = dx / dist, ny = dy / dist;
    const double sig = a.r + b.r;
    const double ov = (sig - dist) / sig;
    if (ov > s.max_contact_overlap) s.max_contact_overlap = ov;
    SANDSWIM_EDMD_DEBUG_CHECK(std::fabs(ov) < 1e-8,
                              "edmd: driven-disk collision off contact, atom " +
                                  std::to_string(s.id[i]));
    const double u = (b.vx - a.vx) * nx + (b.vy - a.vy) * ny;    // < 0: closing
    if (u >= 0.0) {
      ++s.n_null;
      if (F::WATCH) watchdog(s, i);
      predict<F>(s, i);
      return;
    }
    const double e = F::DISSIPATION ? tc_restitution(s, s.e_sg, ca.tlast, -u) : 1.0;
    const double k = (1.0 + e) * u;    // the grain's velocity change along n
    const double Jx = ca.m * k * nx, Jy = ca.m * k * ny;
    a.vx += k * nx;
    a.vy += k * ny;
    w.impulse[0] -= Jx;
    w.impulse[1] -= Jy;
    w.work += Jx * b.vx + Jy * b.vy;
    ++w.collisions;
    if (F::DISSIPATION) {
      if (e < 1.0) s.dissipated += 0.5 * ca.m * (1.0 - e * e) * u * u;
      ca.tlast = s.now;
    }
    ++a.count;
    if (F::WATCH) watchdog(s, i);
    predict<F>(s, i);
  }

}    // namespace edmd
}    // namespace sandswim

#endif
