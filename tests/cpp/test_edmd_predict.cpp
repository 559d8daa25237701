// Unit tests of the EDMD engine's exact event predictions and event queues.
// Each prediction is checked against brute-force fine time stepping of the
// same motion: the predicted time must bracket the first sign change of the
// gap found by stepping (to the stepping resolution), and no earlier contact
// may exist.

#include "event_calendar.h"
#include "event_heap.h"
#include "event_times.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

using namespace sandswim::edmd;

namespace {

// first time the gap function changes sign from positive, by stepping with dt
template <class Gap> double first_contact(Gap gap, double tmax, double dt)
{
  double prev = gap(0.0);
  for (double t = dt; t <= tmax; t += dt) {
    const double g = gap(t);
    if (prev > 0.0 && g <= 0.0) return t;
    prev = g;
  }
  return NEVER;
}

}    // namespace

/* ----------------------------------------------------------------------
   constant radii: head-on, grazing, receding, missing
------------------------------------------------------------------------- */

TEST(EdmdPredict, PairHeadOn)
{
  // gap 1.0 closing at speed 2: contact at 0.5
  EXPECT_DOUBLE_EQ(pair_time(2.0, 0.0, -2.0, 0.0, 1.0), 0.5);
  EXPECT_EQ(pair_time(2.0, 0.0, 2.0, 0.0, 1.0), NEVER);     // receding
  EXPECT_EQ(pair_time(0.0, 2.0, 1.0, 0.0, 1.0), NEVER);     // b = 0: passing by
  EXPECT_EQ(pair_time(2.0, 1.5, -1.0, 0.0, 1.0), NEVER);    // misses: offset 1.5 > sigma
  EXPECT_EQ(pair_time(0.9, 0.0, -1.0, 0.0, 1.0), 0.0);      // round-off overlap, closing
}

TEST(EdmdPredict, PairAgainstStepping)
{
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int hits = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const double dx = 3.0 * u(rng), dy = 3.0 * u(rng);
    const double dvx = u(rng), dvy = u(rng);
    const double sigma = 1.0 + 0.3 * u(rng);
    if (dx * dx + dy * dy <= sigma * sigma) continue;
    const double tau = pair_time(dx, dy, dvx, dvy, sigma);
    const double dt = 1e-4;
    const double ref = first_contact(
        [&](double t) {
          const double x = dx + dvx * t, y = dy + dvy * t;
          return x * x + y * y - sigma * sigma;
        },
        20.0, dt);
    if (ref == NEVER) {
      EXPECT_TRUE(tau == NEVER || tau > 20.0 - dt) << trial;
    } else {
      ++hits;
      EXPECT_LE(tau, ref) << trial;
      EXPECT_GT(tau, ref - dt) << trial;
    }
  }
  EXPECT_GT(hits, 200);
}

/* ----------------------------------------------------------------------
   growing and shrinking contact distance (the swimmer's disks)
------------------------------------------------------------------------- */

TEST(EdmdPredict, GrowingDiskCatchesRestingGrain)
{
  // a resting grain at distance 3 from a disk whose contact distance is 2
  // growing at 0.5: contact at t = 2 exactly
  EXPECT_NEAR(growing_pair_time(3.0, 0.0, 0.0, 0.0, 2.0, 0.5), 2.0, 1e-15);
  // shrinking: never
  EXPECT_EQ(growing_pair_time(3.0, 0.0, 0.0, 0.0, 2.0, -0.5), NEVER);
  // a grain fleeing slower than the surface grows: caught at 1 / (0.5 - 0.2) = 10/3
  EXPECT_NEAR(growing_pair_time(3.0, 0.0, 0.2, 0.0, 2.0, 0.5), 1.0 / 0.3, 1e-14);
  // at contact, separating faster than the surface: no collision now,
  // and with A > 0 never again
  EXPECT_EQ(growing_pair_time(2.0, 0.0, 1.0, 0.0, 2.0, 0.5), NEVER);
  // at contact, receding from a shrinking disk slower than it shrinks... gap opens
  EXPECT_EQ(growing_pair_time(2.0, 0.0, -0.1, 0.0, 2.0, -0.5), NEVER);
  // at contact and closing (grain slower than the growing surface): now
  EXPECT_EQ(growing_pair_time(2.0, 0.0, 0.1, 0.0, 2.0, 0.5), 0.0);
}

TEST(EdmdPredict, GrowingPairAgainstStepping)
{
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int hits = 0, grow_hits = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const double dx = 6.0 * u(rng), dy = 6.0 * u(rng);
    const double dvx = u(rng), dvy = u(rng);
    const double sigma0 = 3.0 + u(rng);
    const double sdot = 0.6 * u(rng);
    if (dx * dx + dy * dy <= sigma0 * sigma0) continue;
    const double tmax = 8.0;    // sigma stays positive: sigma0 - 0.6 tmax > -2 ... keep small
    const double tau = growing_pair_time(dx, dy, dvx, dvy, sigma0, sdot);
    const double dt = 1e-4;
    const double ref = first_contact(
        [&](double t) {
          const double x = dx + dvx * t, y = dy + dvy * t;
          const double s = sigma0 + sdot * t;
          if (s <= 0.0) return 1.0;
          return std::sqrt(x * x + y * y) - s;
        },
        tmax, dt);
    if (ref == NEVER) {
      EXPECT_TRUE(tau == NEVER || tau > tmax - dt) << trial << " tau " << tau;
    } else {
      ++hits;
      if (sdot > 0.0) ++grow_hits;
      EXPECT_LE(tau, ref) << trial;
      EXPECT_GT(tau, ref - dt) << trial;
    }
  }
  EXPECT_GT(hits, 300);
  EXPECT_GT(grow_hits, 150);
}

// at contact (or in a round-off overlap) the gap rate decides, including
// the surface speed: closing collides now, opening does not come back
// while the relative speed exceeds the surface speed
TEST(EdmdPredict, GrowingDiskAtContact)
{
  const double c = 1e-14;
  // normal separation speed 0.6 > surface speed 0.5: the grain escapes
  EXPECT_EQ(growing_pair_time(2.0 - c, 0.0, 0.6, 0.0, 2.0, 0.5), NEVER);
  // normal speed 0.3 < 0.5: the growing surface still pushes it: now
  EXPECT_EQ(growing_pair_time(2.0 - c, 0.0, 0.3, 0.4, 2.0, 0.5), 0.0);
  // a shrinking disk leaves a resting grain behind
  EXPECT_EQ(growing_pair_time(2.0 - c, 0.0, 0.0, 0.0, 2.0, -0.5), NEVER);
}

/* ----------------------------------------------------------------------
   floor under gravity, lid, shells
------------------------------------------------------------------------- */

TEST(EdmdPredict, FloorUnderGravity)
{
  // dropped from rest at height h: t = sqrt(2 h / g)
  EXPECT_NEAR(floor_time(2.0, 0.0, 1.0), 2.0, 1e-15);
  // thrown up at w: lands at (w + sqrt(w^2 + 2 g h)) / g
  EXPECT_NEAR(floor_time(0.5, 3.0, 2.0), (3.0 + std::sqrt(9.0 + 2.0)) / 2.0, 1e-15);
  // resting on the floor after a bounce (h0 = 0, w > 0): back after 2 w / g
  EXPECT_NEAR(floor_time(0.0, 1.5, 1.0), 3.0, 1e-15);
  // round-off overlap, falling: now
  EXPECT_EQ(floor_time(-1e-15, -1.0, 1.0), 0.0);
  // round-off overlap deeper than the rise (w^2 < 2 g |h0|), opening:
  // back at this height after 2 w / g, not at once (that would loop)
  EXPECT_DOUBLE_EQ(floor_time(-1e-12, 1e-9, 1.0), 2e-9);
  // a shallower one: when it crosses the floor's height on the way down
  EXPECT_NEAR(floor_time(-1e-15, 0.25, 2.0), 0.25, 1e-13);
  // no gravity
  EXPECT_EQ(floor_time_flat(1.0, 1.0), NEVER);
  EXPECT_DOUBLE_EQ(floor_time_flat(1.0, -4.0), 0.25);
  // the cancellation-free form for fast falls matches the naive one
  const double h = 1e-3, w = -10.0, g = 1.0;
  EXPECT_NEAR(floor_time(h, w, g), (w + std::sqrt(w * w + 2 * g * h)) / g, 1e-12);
  EXPECT_GT(floor_time(h, w, g), 0.0);
}

TEST(EdmdPredict, FloorAgainstStepping)
{
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 500; ++trial) {
    const double h0 = 2.0 * u(rng), w = 4.0 * (u(rng) - 0.5), g = 0.5 + u(rng);
    const double tau = floor_time(h0, w, g);
    const double dt = 1e-5;
    const double ref = first_contact(
        [&](double t) {
          return h0 + w * t - 0.5 * g * t * t;
        },
        50.0, dt);
    EXPECT_LE(tau, ref) << trial;
    EXPECT_GT(tau, ref - dt) << trial;
  }
}

TEST(EdmdPredict, LidAndShell)
{
  EXPECT_DOUBLE_EQ(lid_time(1.0, -0.5), 2.0);
  EXPECT_EQ(lid_time(1.0, 0.5), NEVER);
  // exact shell exit along a straight line
  EXPECT_DOUBLE_EQ(shell_time(0.0, 0.0, 2.0, 0.0, 1.0), 0.5);
  EXPECT_NEAR(shell_time(0.3, 0.4, -1.0, 0.0, 1.0), 0.3 + std::sqrt(1.0 - 0.16), 1e-15);
  // the gravity bound is never later than the true exit
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 500; ++trial) {
    const double d0x = 0.2 * u(rng), d0y = 0.2 * u(rng), vx = u(rng), vy = u(rng), g = 1.0;
    const double s = 0.5;
    const double bound = shell_time_bound(std::hypot(d0x, d0y), std::hypot(vx, vy), g, s);
    const double ref = first_contact(
        [&](double t) {
          const double x = d0x + vx * t, y = d0y + vy * t - 0.5 * g * t * t;
          return s - std::hypot(x, y);
        },
        20.0, 1e-5);
    EXPECT_LE(bound, ref) << trial;
  }
}

/* ----------------------------------------------------------------------
   the two event queues behind one interface agree on random workloads
------------------------------------------------------------------------- */

template <class Q> std::vector<std::pair<double, int>> drain_order(Q &q, int nslot, uint64_t seed)
{
  std::mt19937_64 rng(seed);
  std::exponential_distribution<double> later(1.0);
  std::uniform_int_distribution<int> pick(0, nslot - 1);
  std::vector<std::pair<double, int>> popped;
  q.reset(nslot, NEVER);
  double now = 0.0;
  for (int i = 0; i < nslot; ++i) q.update(i, now + later(rng));
  for (int step = 0; step < 60000; ++step) {
    const int slot = q.top();
    const double t = q.top_time();
    EXPECT_GE(t, now);
    now = t;
    popped.emplace_back(t, slot);
    // the popped slot and a random "partner" get new times, sometimes never
    q.update(slot, now + later(rng));
    const int other = pick(rng);
    const double r = later(rng);
    q.update(other, r > 4.0 ? NEVER : now + r);
    if (step % 5000 == 0) { EXPECT_TRUE(q.valid()); }
  }
  return popped;
}

TEST(EdmdQueue, CalendarPopsInTimeOrderLikeHeap)
{
  for (int nslot : {7, 100, 3000}) {
    EventHeap heap;
    EventCalendar cal;
    const auto a = drain_order(heap, nslot, 42);
    const auto b = drain_order(cal, nslot, 42);
    ASSERT_EQ(a.size(), b.size());
    // both queues pop the same times in the same sequence (ties in times
    // cannot occur with continuous random times)
    for (std::size_t k = 0; k < a.size(); ++k) {
      ASSERT_EQ(a[k].first, b[k].first) << "nslot " << nslot << " pop " << k;
      ASSERT_EQ(a[k].second, b[k].second);
    }
  }
}

TEST(EdmdQueue, AllNeverThenOne)
{
  EventCalendar cal;
  cal.reset(10, NEVER);
  EXPECT_EQ(cal.top_time(), NEVER);
  cal.update(3, 2.5);
  EXPECT_EQ(cal.top(), 3);
  EXPECT_EQ(cal.top_time(), 2.5);
  cal.update(3, NEVER);
  EXPECT_EQ(cal.top_time(), NEVER);
  EXPECT_TRUE(cal.valid());
}
