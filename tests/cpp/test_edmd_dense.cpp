// Round-off robustness over 1e7 events in the densest scene the engine
// runs: a lid-loaded, TC-limited polydisperse bed under gravity with a
// swimmer whose disks grow and shrink.  No overlap may appear or grow:
// checked by brute force (every pair, the floor, the lid) every 1e6
// events and at every collision through the largest contact overlap.
// (A Debug build also asserts contact at every collision.)

#include "builders.h"
#include "edmd.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace sandswim::edmd;

TEST(EdmdDense, TenMillionEventsWithoutOverlap)
{
  // fast strokes: many growing-disk contacts
  Engine e(with_swimmer(lid_bed_scene(0.5), 6.0, 1.0), swimmer_bed(40, 24, 6.0, 31));
  double worst = -1.0;
  int checks = 0;
  while (e.counters().events < 10000000u) {
    const uint64_t target = e.counters().events + 1000000u;
    while (e.counters().events < target) e.run_until(e.time() + 0.05);
    const OverlapReport r = e.check_overlaps();
    worst = std::max(worst, r.worst);
    ++checks;
    ASSERT_LT(r.worst, 1e-10) << "atoms " << r.id_a << " and " << r.id_b << " at t = " << e.time();
    ASSERT_EQ(e.check_invariants(), "") << "t = " << e.time();
  }
  const Counters c = e.counters();
  const EnergyTerms E = e.energy();
  std::printf("%llu events (%llu collisions, %llu swimmer, %llu TC-elastic), t = %.3f, %d checks, "
              "worst overlap %.3e, worst at contact %.3e, residual %.3e\n",
              (unsigned long long) c.events, (unsigned long long) c.collisions,
              (unsigned long long) c.swimmer, (unsigned long long) c.tc_elastic, e.time(), checks,
              worst, c.max_contact_overlap, E.residual);
  EXPECT_GE(c.events, 10000000u);
  EXPECT_GT(c.swimmer, 10000u);
  EXPECT_GT(c.lid, 1000u);
  EXPECT_LT(c.max_contact_overlap, 1e-10);
  EXPECT_GE(e.swimmer().strokes, 1);
  const double scale =
      std::fabs(E.initial) + E.dissipated + std::fabs(E.work_inflation) + std::fabs(E.work_bond);
  EXPECT_LT(std::fabs(E.residual) / scale, 1e-11);
}
