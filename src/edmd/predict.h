/* ----------------------------------------------------------------------
   sandswim - event-driven engine: exact event-time predictions

   Pure functions, no engine state, so each one is unit-tested against
   brute-force time stepping (tests/cpp/test_edmd_predict.cpp).
   All return a time *interval* tau >= 0 from "now", or NEVER.

   Under uniform gravity two free bodies accelerate alike, so their
   relative motion is straight: pair and lid predictions never see g.
   Only the fixed bottom wall sees the parabola.
------------------------------------------------------------------------- */

#ifndef SANDSWIM_EDMD_PREDICT_H
#define SANDSWIM_EDMD_PREDICT_H

#include <cmath>
#include <limits>

namespace sandswim {
namespace edmd {

  static constexpr double NEVER = std::numeric_limits<double>::infinity();

  /* ----------------------------------------------------------------------
   two disks of constant radii: |dr + dv tau| = sigma
   dr = r_j - r_i, dv = v_j - v_i.  Numerically stable root
   tau = c / (-b + sqrt(b^2 - v^2 c)) (Donev, Torquato, Stillinger 2005).
   An overlap left by round-off (c <= 0) while approaching collides now.
------------------------------------------------------------------------- */

  inline double pair_time(double dx, double dy, double dvx, double dvy, double sigma)
  {
    const double b = dx * dvx + dy * dvy;
    if (b >= 0.0) return NEVER;
    const double c = dx * dx + dy * dy - sigma * sigma;
    if (c <= 0.0) return 0.0;
    const double v2 = dvx * dvx + dvy * dvy;
    const double disc = b * b - v2 * c;
    if (disc < 0.0) return NEVER;
    return c / (-b + std::sqrt(disc));
  }

  /* ----------------------------------------------------------------------
   two disks whose contact distance changes linearly:
   sigma(tau) = sigma0 + sdot tau (sdot = dR_i/dt + dR_j/dt).
   f(tau) = |dr + dv tau|^2 - sigma(tau)^2 = A tau^2 + 2 B tau + c,
   A = dv^2 - sdot^2, B = dr.dv - sigma0 sdot, c = dr^2 - sigma0^2.
   The first root where the gap closes is c / (-B + sqrt(B^2 - A c)) for
   every sign of A (for A < 0 the roots have opposite signs and this is the
   positive one).  At contact or in a round-off overlap (c <= 0) the sign
   of the gap rate dr.dv/|dr| - sdot decides: closing collides now, opening
   collides again only if the disk outgrows the separation (A < 0).
------------------------------------------------------------------------- */

  inline double growing_pair_time(double dx, double dy, double dvx, double dvy, double sigma0,
                                  double sdot)
  {
    const double b = dx * dvx + dy * dvy;
    const double A = dvx * dvx + dvy * dvy - sdot * sdot;
    const double B = b - sigma0 * sdot;
    const double r2 = dx * dx + dy * dy;
    const double c = r2 - sigma0 * sigma0;
    if (c <= 0.0) {
      const double rate = b - std::sqrt(r2) * sdot;    // gap rate times |dr|
      if (rate < 0.0) return 0.0;
      if (A >= 0.0) return NEVER;
      // separating now, but the contact distance outgrows the separation:
      // the later root of f (both roots positive here)
      const double disc = B * B - A * c;
      if (disc < 0.0) return 0.0;    // never separates: treat as contact
      const double tau = (-B - std::sqrt(disc)) / A;
      return sigma0 + sdot * tau > 0.0 ? tau : NEVER;
    }
    if (A >= 0.0 && B >= 0.0) return NEVER;
    const double disc = B * B - A * c;
    if (disc < 0.0) return NEVER;
    const double den = -B + std::sqrt(disc);
    if (!(den > 0.0)) return NEVER;
    const double tau = c / den;
    // a root of the squared equation where the extrapolated contact distance
    // is negative is no contact (a shrinking disk): then none follows either
    if (!(sigma0 + sdot * tau > 0.0)) return NEVER;
    return tau;
  }

  /* ----------------------------------------------------------------------
   disk above a fixed floor under gravity g >= 0:
   h(tau) = h0 + w tau - g tau^2 / 2 = 0 with h0 = y - R - ywall and
   w = vy - dR/dt (gap rate).  Stable forms of the positive root.
   In contact or a round-off overlap (h0 <= 0) closing collides now.  An
   overlap deeper than the rise (w >= 0 but w^2 < 2 g |h0|: the parabola
   never clears the floor) comes back to its height after 2 w / g; "now"
   would find it opening again, for ever.  w = 0 in contact is a disk at
   rest on the floor, which a hard disk under gravity cannot be: the setup
   refuses it (engine.cpp).
------------------------------------------------------------------------- */

  inline double floor_time(double h0, double w, double g)
  {
    if (g == 0.0) {
      if (w >= 0.0) return NEVER;
      return h0 <= 0.0 ? 0.0 : h0 / (-w);
    }
    if (h0 <= 0.0 && w < 0.0) return 0.0;
    const double disc = w * w + 2.0 * g * h0;
    if (disc < 0.0) return 2.0 * w / g;    // h0 < 0 and w >= 0 here
    const double sq = std::sqrt(disc);
    if (w >= 0.0) return (w + sq) / g;
    return 2.0 * h0 / (sq - w);
  }

  // no-gravity path of the same, without the g test
  inline double floor_time_flat(double h0, double w)
  {
    if (w >= 0.0) return NEVER;
    return h0 <= 0.0 ? 0.0 : h0 / (-w);
  }

  /* ----------------------------------------------------------------------
   disk below the lid (both fall alike): gap = h0 + w tau, w = vlid - vy - dR/dt
------------------------------------------------------------------------- */

  inline double lid_time(double h0, double w)
  {
    if (w >= 0.0) return NEVER;
    return h0 <= 0.0 ? 0.0 : h0 / (-w);
  }

  /* ----------------------------------------------------------------------
   leaving a neighbour-list shell of radius s around the build position:
   |d0 + v tau| = s exactly (straight flight)
------------------------------------------------------------------------- */

  inline double shell_time(double d0x, double d0y, double vx, double vy, double s)
  {
    const double v2 = vx * vx + vy * vy;
    const double c = s * s - (d0x * d0x + d0y * d0y);
    if (c <= 0.0) return 0.0;
    if (v2 == 0.0) return NEVER;
    const double b = d0x * vx + d0y * vy;
    const double sq = std::sqrt(b * b + v2 * c);
    if (b <= 0.0) return (sq - b) / v2;
    return c / (b + sq);
  }

  /* ----------------------------------------------------------------------
   a lower bound of the same under gravity (and of any growth at rate
   grow >= 0 of what must stay inside): d0 + speed tau + g tau^2/2 = s.
   The true exit can only come later, so the rebuild is never late.
------------------------------------------------------------------------- */

  inline double shell_time_bound(double d0, double speed, double g, double s)
  {
    const double room = s - d0;
    if (room <= 0.0) return 0.0;
    if (g == 0.0) return speed > 0.0 ? room / speed : NEVER;
    return 2.0 * room / (speed + std::sqrt(speed * speed + 2.0 * g * room));
  }

}    // namespace edmd
}    // namespace sandswim

#endif
