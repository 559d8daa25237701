/* ----------------------------------------------------------------------
   sandswim - event-driven engine: exact event times (a disk meeting a disk, the floor, the lid or its shell)

   Pure functions, no engine state, so each one is unit-tested against
   brute-force time stepping (tests/cpp/test_edmd_predict.cpp).
   All return a time *interval* tau >= 0 from "now", or NEVER.

   Under uniform gravity two free bodies accelerate alike, so their
   relative motion is straight: pair and lid predictions never see g.
   Only the fixed bottom wall and the driven disk (which does not fall)
   see the parabola.
------------------------------------------------------------------------- */

#ifndef SANDSWIM_EDMD_EVENT_TIMES_H
#define SANDSWIM_EDMD_EVENT_TIMES_H

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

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
   a grain and the driven disk (docs/edmd.md, The driven disk).  The
   driven disk does not fall, so under gravity their relative motion is a
   parabola: p(tau) = dr + dv tau + a tau^2/2, dr = r_D - r_i,
   dv = v_D - v_i, a = (0, g) (the driven disk's acceleration relative to
   the grain), and f(tau) = |p|^2 - sigma^2 is a quartic.  Its first
   closing root in [0, tmax] (tmax: the caller's earliest event so far; a
   later root is not needed) is found on the pieces where f is monotone:
   f''/2 = (dv^2 + g dy) + 3 g dvy tau + 3/2 g^2 tau^2 has at most two
   roots; between them f' is monotone and has at most one root (found by
   a bracketed Newton iteration); between those f is monotone, and on the
   first decreasing piece that reaches f <= 0 the same iteration finds the
   contact.  f, f' and f'' are evaluated from p and dp/dtau, not from
   expanded coefficients, so the root is as accurate as the gap itself.
   In a round-off overlap (f <= 0) while closing: now.  An opening contact
   (just collided) finds the next closing crossing (a grain falling back
   onto the disk).  g = 0: the straight pair_time.
------------------------------------------------------------------------- */

  namespace detail {

    struct DrivenGap {
      double dx, dy, dvx, dvy, g, s2;
      double f(double t) const
      {
        const double px = dx + dvx * t, py = dy + (dvy + 0.5 * g * t) * t;
        return px * px + py * py - s2;
      }
      double f1(double t) const
      {
        const double px = dx + dvx * t, py = dy + (dvy + 0.5 * g * t) * t;
        return 2.0 * (px * dvx + py * (dvy + g * t));
      }
      double f2(double t) const
      {
        const double py = dy + (dvy + 0.5 * g * t) * t, qy = dvy + g * t;
        return 2.0 * (dvx * dvx + qy * qy + py * g);
      }
    };

    // the root of h (monotone on [a, b], h(a) and h(b) of opposite signs,
    // or h(b) == 0) by Newton steps kept inside the bracket, bisection
    // where a step leaves it
    template <class H, class DH> double bracketed_root(H h, DH dh, double a, double b)
    {
      const bool up = h(a) < 0.0;    // h rises through 0
      double lo = a, hi = b, t = 0.5 * (a + b);
      for (int k = 0; k < 200; ++k) {
        const double ht = h(t);
        if (ht == 0.0) return t;
        if ((ht < 0.0) == up)
          lo = t;
        else
          hi = t;
        const double d = dh(t);
        double next = t - ht / d;
        if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
        if (next == t || !(hi - lo > 4.0 * std::numeric_limits<double>::epsilon() * hi))
          return next;
        t = next;
      }
      return t;
    }

  }    // namespace detail

  inline double driven_pair_time(double dx, double dy, double dvx, double dvy, double g,
                                 double sigma, double tmax)
  {
    if (g == 0.0) return pair_time(dx, dy, dvx, dvy, sigma);
    // no contact within the horizon: |p| >= |dr| - |dv| T - g T^2/2 > sigma
    const double speed = std::fabs(dvx) + std::fabs(dvy);
    const double r2 = dx * dx + dy * dy;
    {
      // beyond this the grain has fallen past the disk for good
      const double rmax = std::sqrt(r2) + sigma;
      const double fall = (speed + std::sqrt(speed * speed + 2.0 * g * rmax)) / g;
      if (!(tmax < fall)) tmax = fall;
    }
    const double reach = sigma + (speed + 0.5 * g * tmax) * tmax;
    if (r2 > reach * reach) return NEVER;
    const detail::DrivenGap P{dx, dy, dvx, dvy, g, sigma * sigma};
    auto f = [&](double t) {
      return P.f(t);
    };
    auto f1 = [&](double t) {
      return P.f1(t);
    };
    auto f2 = [&](double t) {
      return P.f2(t);
    };
    // the roots of f'' in (0, tmax): A t^2 + B t + C with A > 0
    double knots[4];
    int nk = 0;
    knots[nk++] = 0.0;
    {
      const double A = 1.5 * g * g, B = 3.0 * g * dvy, C = dvx * dvx + dvy * dvy + g * dy;
      const double disc = B * B - 4.0 * A * C;
      if (disc > 0.0) {
        const double q = -0.5 * (B + std::copysign(std::sqrt(disc), B));
        double a = q / A, b = q != 0.0 ? C / q : a;
        if (a > b) std::swap(a, b);
        if (a > 0.0 && a < tmax) knots[nk++] = a;
        if (b > 0.0 && b < tmax && b != a) knots[nk++] = b;
      }
    }
    knots[nk++] = tmax;
    // the roots of f' between those: the ends of the pieces where f is monotone
    double cuts[5];
    int nc = 0;
    cuts[nc++] = 0.0;
    for (int k = 0; k + 1 < nk; ++k) {
      const double a = knots[k], b = knots[k + 1];
      const double fa = f1(a), fb = f1(b);
      if (fa != 0.0 && fb != 0.0 && (fa < 0.0) != (fb < 0.0)) {
        const double c = detail::bracketed_root(f1, f2, a, b);
        if (c > cuts[nc - 1] && c < tmax) cuts[nc++] = c;
      }
    }
    cuts[nc++] = tmax;
    for (int k = 0; k + 1 < nc; ++k) {
      const double a = cuts[k], b = cuts[k + 1];
      if (!(f1(0.5 * (a + b)) < 0.0)) continue;    // opening on this piece
      if (f(a) <= 0.0) return a;                   // closing in contact: now
      if (f(b) > 0.0) continue;
      return detail::bracketed_root(f, f1, a, b);
    }
    return NEVER;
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
