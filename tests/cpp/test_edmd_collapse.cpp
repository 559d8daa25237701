// Hard case of issue 10 ("Hard cases stay numerically stable"): a dense
// inelastic bed without the TC model collapses (McNamara & Young's
// inelastic collapse: infinitely many collisions in finite time).  The
// per-disk collapse watchdog must stop the run with a message naming the
// disk and the window, within a bounded wall time, and a run resumed from
// a checkpoint taken just before must stop the same way: never hang,
// never crash.

#include "builders.h"
#include "edmd.h"
#include "edmd_test_support.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>

using namespace sandswim::edmd;
using sandswim::edmd::test::error_of;

namespace {

// the wall-time bound of each run below: the collapse of this bed takes
// a few milliseconds (measured: t = 0.32, 2022 events); 20 s is the CI
// budget of one test
constexpr double WALL_LIMIT = 20.0;
// simulated horizon: the bed collapses long before (measured t = 0.32)
constexpr double HORIZON = 100.0;
// a checkpoint every CHUNK time units, so the last one is taken just
// before the collapse
constexpr double CHUNK = 0.25;

std::string tmp_path(const std::string &name)
{
  return std::string(SANDSWIM_BUILD_DIR) + "/edmd_collapse_" + name;
}

double seconds_since(std::chrono::steady_clock::time_point t0)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// a dense bed (40 x 12 lattice rows of spacing 1.16 on the floor, d =
// 1 +- 0.15), restitution 0.5 for grains and the floor, TC off, gravity
Scene collapse_scene()
{
  return sandswim::edmd::test::inelastic_scene();
}

DataFile collapse_bed()
{
  BedSpec b;
  b.columns = 40;
  b.layers = 12;
  b.spacing = 1.16;
  b.seed = 7;
  return lattice_bed(b);
}

// run to `horizon` in chunks, checkpointing after each chunk that
// completed; the watchdog's message, or "" if the run reached the horizon
std::string run_with_checkpoints(Engine &e, double horizon, const std::string &checkpoint)
{
  try {
    while (e.time() < horizon) {
      e.run_until(std::min(horizon, e.time() + CHUNK));
      e.save_checkpoint(checkpoint);
    }
  } catch (const WatchdogError &err) {
    return err.what();
  }
  return "";
}

std::string run_to(Engine &e, double horizon)
{
  try {
    e.run_until(horizon);
  } catch (const WatchdogError &err) {
    return err.what();
  }
  return "";
}

void expect_collapse_message(const std::string &msg)
{
  // names the disk ("atom N (grain)"), the window (the default 1000 events
  // within 1e-6 time units) and the cause (TC off)
  EXPECT_EQ(msg.rfind("collapse watchdog: atom ", 0), 0u) << msg;
  EXPECT_NE(msg.find(" (grain) had 1000 events within 1e-06 time units, at t = "),
            std::string::npos)
      << msg;
  EXPECT_NE(msg.find("; its current partner is "), std::string::npos) << msg;
  EXPECT_NE(msg.find("TC model is off"), std::string::npos) << msg;
  EXPECT_NE(msg.find("Raise watchdog_events or watchdog_window"), std::string::npos) << msg;
}

}    // namespace

/* ----------------------------------------------------------------------
   the collapse stops the run, and a run resumed from the checkpoint
   just before stops with the same message (a resumed run is bit for bit
   the uninterrupted one, test_edmd_io.cpp), both within WALL_LIMIT
------------------------------------------------------------------------- */

TEST(EdmdCollapse, WatchdogStopsAndResumeStopsTheSameWay)
{
  const std::string checkpoint = tmp_path("before.bin");
  std::remove(checkpoint.c_str());

  auto t0 = std::chrono::steady_clock::now();
  Engine e(collapse_scene(), collapse_bed());
  const std::string msg = run_with_checkpoints(e, HORIZON, checkpoint);
  const double wall = seconds_since(t0);
  const double t_stop = e.time();
  std::printf("collapse: stopped at t = %.6g after %.3g s, %llu events: %s\n", t_stop, wall,
              static_cast<unsigned long long>(e.counters().events), msg.c_str());
  expect_collapse_message(msg);
  EXPECT_LT(wall, WALL_LIMIT);
  ASSERT_LT(t_stop, HORIZON);

  // resume from the last checkpoint (at most CHUNK before the stop)
  t0 = std::chrono::steady_clock::now();
  Engine resumed = Engine::load_checkpoint(checkpoint);
  EXPECT_LE(resumed.time(), t_stop);
  EXPECT_GT(resumed.time(), t_stop - 2.0 * CHUNK);
  const std::string again = run_to(resumed, HORIZON);
  const double wall2 = seconds_since(t0);
  std::printf("resumed from t = %.6g: stopped after %.3g s\n",
              Engine::load_checkpoint(checkpoint).time(), wall2);
  expect_collapse_message(again);
  EXPECT_LT(wall2, WALL_LIMIT);
  // the same disk at the same time: the resumed run is the uninterrupted one
  EXPECT_EQ(again, msg);
  EXPECT_EQ(resumed.counters().events, e.counters().events);
}

/* ----------------------------------------------------------------------
   a checkpoint of the collapsed state itself (saved after the watchdog
   stopped the run) loads, and running on from it stops again with the
   watchdog at once rather than hanging or crashing
------------------------------------------------------------------------- */

TEST(EdmdCollapse, CheckpointOfTheCollapsedStateStopsAgain)
{
  Engine e(collapse_scene(), collapse_bed());
  const std::string msg = run_to(e, HORIZON);
  expect_collapse_message(msg);
  const std::string checkpoint = tmp_path("collapsed.bin");
  e.save_checkpoint(checkpoint);

  const auto t0 = std::chrono::steady_clock::now();
  Engine resumed = Engine::load_checkpoint(checkpoint);
  EXPECT_EQ(resumed.time(), e.time());
  const std::string again = run_to(resumed, HORIZON);
  const double wall = seconds_since(t0);
  std::printf("from the collapsed state at t = %.6g: %.3g s, %s\n", e.time(), wall, again.c_str());
  expect_collapse_message(again);
  EXPECT_LT(wall, WALL_LIMIT);
  // within a few time units of the stop: the collapse is still there
  EXPECT_LT(resumed.time(), e.time() + 1.0);
}

/* ----------------------------------------------------------------------
   the slow-impact rule (scene key elastic_below), another cure of
   inelastic collapse (issue 21): a collision whose normal approach speed
   is below the key's value is elastic, a faster one has the grains'
   restitution.  Reference: the impulse rule of two equal disks meeting
   head-on, v' = -e v (exact to round-off); and the collapsing bed of the
   watchdog test above, which the rule cures as the TC model does
------------------------------------------------------------------------- */

namespace {
  // two equal grains on the x axis, closing at 2 v, no gravity, a periodic box
  DataFile head_on(double v)
  {
    DataFile d;
    d.xlo = 0.0;
    d.xhi = 20.0;
    d.ylo = 0.0;
    d.yhi = 20.0;
    d.id = {1, 2};
    d.type = {1, 1};
    d.diameter = {1.0, 1.0};
    d.density = {1.0, 1.0};
    d.x = {8.0, 12.0};
    d.y = {10.0, 10.0};
    d.vx = {v, -v};
    d.vy = {0.0, 0.0};
    d.ix = {0, 0};
    d.iy = {0, 0};
    d.has_velocities = true;
    return d;
  }
}    // namespace

TEST(EdmdSlowImpact, SlowCollisionsAreElasticFastOnesKeepTheRestitution)
{
  Scene sc;
  sc.periodic_y = true;
  sc.restitution_grain = 0.7;
  sc.tc = 0.0;
  sc.elastic_below = 0.5;    // the approach speed is 2 v
  for (double v : {0.2, 0.3}) {
    Engine e(sc, head_on(v));
    e.run_until(10.0);
    const double expect = 2.0 * v < sc.elastic_below ? 1.0 : 0.7;
    EXPECT_NEAR(e.velocities()[0], -expect * v, 1e-12) << "v = " << v;    // vx of atom 1
    EXPECT_NEAR(e.velocities()[2], expect * v, 1e-12) << "v = " << v;     // vx of atom 2
    EXPECT_EQ(e.counters().slow_elastic, expect == 1.0 ? 1u : 0u) << "v = " << v;
    EXPECT_EQ(e.counters().tc_elastic, 0u);
  }
  // off (0, the default): the restitution always
  sc.elastic_below = 0.0;
  Engine off(sc, head_on(0.01));
  off.run_until(200.0);    // they meet at t = 150
  EXPECT_NEAR(off.velocities()[0], -0.7 * 0.01, 1e-14);
}

TEST(EdmdSlowImpact, TheRuleCuresTheCollapseOfTheWatchdogTest)
{
  Scene sc = sandswim::edmd::test::inelastic_scene();
  sc.elastic_below = 0.05;
  Engine e(sc, lattice_bed(sandswim::edmd::test::inelastic_bed()));
  EXPECT_NO_THROW(e.run_until(5.0));    // without the rule: a watchdog stop (above)
  EXPECT_GT(e.counters().slow_elastic, 0u);
  EXPECT_EQ(e.counters().tc_elastic, 0u);
  // the key is a scene key like any other: parsed, written back, refused if negative
  EXPECT_NE(Scene::from_text("elastic_below 0.05\n", "t").to_text().find("elastic_below 0.05"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              Scene::from_text("elastic_below -1\n", "t");
            }).find("elastic_below"),
            std::string::npos);
}
