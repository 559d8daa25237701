/* ----------------------------------------------------------------------
   src/model/output_bounds.h and the stroke's bond rule (stroke.h): the one
   home of the bounds on a run's outputs (issue 19, class 1) and of the rule
   that the bond follows the stroke (class 9); exact messages
------------------------------------------------------------------------- */

#include "output_bounds.h"
#include "stroke.h"

#include <gtest/gtest.h>

using namespace sandswim;

TEST(ModelOutputBounds, CountsEachWholeMultiple)
{
  EXPECT_EQ(output_count(1.0, 4.0), 4.0);
  EXPECT_EQ(output_count(1.5, 4.0), 2.0);
  EXPECT_EQ(output_count(0.0, 4.0), 0.0);    // off
  EXPECT_EQ(output_bound(OutputKind::RECORDS), 1.0e5);
  EXPECT_EQ(output_bound(OutputKind::FILES), 1.0e3);
  EXPECT_EQ(output_bound(OutputKind::EVENTS), 1.0e9);
}

TEST(ModelOutputBounds, AtTheBoundIsFinePastItNamesCountBoundAndLeastInterval)
{
  EXPECT_EQ(output_interval_problem("k", "1e-5", 1.0e-5, 1.0, OutputKind::RECORDS, "x", "y"), "");
  EXPECT_EQ(output_interval_problem("restart_every", "0.001", 0.001, 3.0, OutputKind::FILES,
                                    "restart files", "3 strokes"),
            "restart_every 0.001 would write 3000 restart files over 3 strokes, more than the "
            "bound of 1000 files a run (src/model/output_bounds.h): use restart_every of at "
            "least 0.003");
  EXPECT_EQ(output_interval_problem("bond_dt", "1e-300", 1.0e-300, 4.0, OutputKind::EVENTS,
                                    "bond kicks", "the run"),
            "bond_dt 1e-300 would make 4e+300 bond kicks over the run, more than the bound of "
            "1e+09 events a run (src/model/output_bounds.h): use bond_dt of at least 4e-09");
}

TEST(ModelStroke, TheBondFollowsTheStrokeOrIsRefused)
{
  // K = 1e4, mu = 1: pi/omega = pi/100
  EXPECT_FALSE(bond_follow(1.0e4, 1.0, 1.0).lagging());
  EXPECT_TRUE(bond_follow(1.0e4, 1.0, 0.2).lagging());
  EXPECT_FALSE(bond_follow(1.0e4, 1.0, 0.2).refused());
  const BondFollow soft = bond_follow(1.0e-300, 1.0, 1.0);
  EXPECT_TRUE(soft.refused());
  EXPECT_NE(soft.text(1.0e-300, 1.0).find("is longer than a phase T = 1: the disks cannot "
                                          "follow the stroke"),
            std::string::npos);
  EXPECT_TRUE(bond_follow(1.0e4, 1.0e300, 1.0).refused());    // swimmer_density 1e300
  StrokeParams p = StrokeParams::derive(4.0, 1.0, {});
  EXPECT_EQ(p.warning(), "");
  StrokeParams::Overrides o;
  o.lminus = o.lplus = 5.0;
  EXPECT_EQ(StrokeParams::derive(4.0, 1.0, o).warning().rfind("lplus 5 equals lminus", 0), 0u);
}
