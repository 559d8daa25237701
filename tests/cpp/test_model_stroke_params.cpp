/* ----------------------------------------------------------------------
   sandswim - unit tests of src/model/stroke.h beyond the schedule
   (test_model_stroke.cpp): the one derivation of a stroke from D+, T and
   overrides, the phase segments of a fast-deflation stroke, the mass rules
   and the start rule.  References: the paper's proportions (Shimada et
   al.: D+/D- = 2, L0- = 2.5 D-, L0+/L0- = 2), the disk area pi d^2/4 and
   volume pi d^3/6, LAMMPS' read_data rule m = density pi d^3/6, and the
   contracts written in stroke.h, with the numbers worked out by hand.
------------------------------------------------------------------------- */

#include "stroke.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace sandswim;

namespace {
const double NaN = std::numeric_limits<double>::quiet_NaN();
}

/* ---------------------------------------------------------------------- */

TEST(ModelDerive, NoOverrideIsThePaper)
{
  const StrokeParams p = StrokeParams::derive(8.0, 16.0, {});
  EXPECT_EQ(p.dminus, 4.0);     // D+/2
  EXPECT_EQ(p.lminus, 10.0);    // 2.5 D-
  EXPECT_EQ(p.lplus, 20.0);     // 2 L0-
  EXPECT_EQ(p.period, 16.0);
  EXPECT_EQ(p.deflate, 1.0);
  EXPECT_EQ(p.problem(), "");
}

TEST(ModelDerive, AnOverrideFeedsWhatDerivesFromIt)
{
  StrokeParams::Overrides o;
  o.dminus = 3.0;
  StrokeParams p = StrokeParams::derive(8.0, 16.0, o);
  EXPECT_EQ(p.lminus, 7.5);    // 2.5 * 3
  EXPECT_EQ(p.lplus, 15.0);    // 2 * 7.5

  o = {};
  o.lminus = 11.0;
  p = StrokeParams::derive(8.0, 16.0, o);
  EXPECT_EQ(p.dminus, 4.0);    // D- still from D+
  EXPECT_EQ(p.lplus, 22.0);    // from the overridden L0-

  o = {};
  o.lplus = 30.0;
  o.deflate = 0.25;
  p = StrokeParams::derive(8.0, 16.0, o);
  EXPECT_EQ(p.lminus, 10.0);
  EXPECT_EQ(p.lplus, 30.0);
  EXPECT_EQ(p.deflate, 0.25);

  o = {};
  o.dminus = 2.0;
  o.lminus = 6.0;
  o.lplus = 7.0;
  p = StrokeParams::derive(8.0, 16.0, o);
  EXPECT_EQ(p.dminus, 2.0);
  EXPECT_EQ(p.lminus, 6.0);
  EXPECT_EQ(p.lplus, 7.0);
}

TEST(ModelDerive, ProblemNamesTheValue)
{
  StrokeParams::Overrides o;
  o.dminus = 9.0;
  EXPECT_EQ(StrokeParams::derive(8.0, 16.0, o).problem(), "dminus 9 must be smaller than dplus 8");
  EXPECT_EQ(StrokeParams::derive(std::numeric_limits<double>::infinity(), 16.0, {}).problem(),
            "dplus inf must be a finite number");
  o = {};
  o.lplus = 5.0;    // below L0- = 10
  EXPECT_EQ(StrokeParams::derive(8.0, 16.0, o).problem(),
            "lplus 5 must not be smaller than lminus 10");
  o = {};
  o.deflate = 1.5;
  EXPECT_EQ(StrokeParams::derive(8.0, 16.0, o).problem(), "deflate 1.5 must be in (0, 1]");
  // a NaN override is "the paper's", not an error
  o = {};
  o.lminus = NaN;
  EXPECT_EQ(StrokeParams::derive(8.0, 16.0, o).problem(), "");
}

/* ---------------------------------------------------------------------- */

TEST(ModelPhaseSegments, DeflateSplitsBAndD)
{
  StrokeParams::Overrides o;
  o.deflate = 0.25;
  const StrokeParams p = StrokeParams::derive(8.0, 16.0, o);
  // A and C: one segment; B and D: the deflating disk shrinks over 0.25 T = 4
  EXPECT_EQ(phase_segment_count(p, 0), 1);
  EXPECT_EQ(phase_segment_count(p, 1), 2);
  EXPECT_EQ(phase_segment_count(p, 2), 1);
  EXPECT_EQ(phase_segment_count(p, 3), 2);
  EXPECT_EQ(phase_segment(p, 1, 0).begin, 0.0);
  EXPECT_EQ(phase_segment(p, 1, 0).end, 4.0);
  EXPECT_EQ(phase_segment(p, 1, 1).begin, 4.0);
  EXPECT_EQ(phase_segment(p, 1, 1).end, 16.0);
  EXPECT_EQ(phase_segment(p, 3, 1).end, 16.0);
  EXPECT_EQ(phase_segment(p, 0, 0).end, 16.0);
  // the rates are constant inside each segment and change across: in B,
  // D_P shrinks at (8 - 4) / 4 = 1 per time, then holds
  const Stroke s(p);
  for (int sub = 0; sub < 2; ++sub) {
    const PhaseSegment g = phase_segment(p, 1, sub);
    const StrokeState a = s.at(16.0 + g.begin + 1e-9), b = s.at(16.0 + g.end - 1e-9);
    EXPECT_EQ(a.dp_rate, b.dp_rate) << "segment " << sub;
    EXPECT_EQ(a.da_rate, 0.25);    // the inflating disk: (8 - 4) / 16
  }
  EXPECT_EQ(s.at(16.0 + 1.0).dp_rate, -1.0);
  EXPECT_EQ(s.at(16.0 + 5.0).dp_rate, 0.0);
}

TEST(ModelPhaseSegments, ThePapersStrokeHasOneSegmentAPhase)
{
  const StrokeParams p = StrokeParams::paper(8.0, 16.0);
  for (int phase = 0; phase < 4; ++phase) {
    EXPECT_EQ(phase_segment_count(p, phase), 1);
    EXPECT_EQ(phase_segment(p, phase, 0).begin, 0.0);
    EXPECT_EQ(phase_segment(p, phase, 0).end, 16.0);
  }
}

/* ---------------------------------------------------------------------- */

TEST(ModelMassRules, SwimmerMass)
{
  const StrokeParams p = StrokeParams::paper(8.0, 16.0);
  const double rho = 0.68;
  // AREA: the disk's area now, rho pi d^2 / 4
  EXPECT_DOUBLE_EQ(swimmer_disk_mass(SwimmerMass::AREA, rho, p, 0, 6.0, 2), rho * M_PI * 9.0);
  // FIXED: the start shape whatever d is now, anterior at D- = 4, posterior at D+ = 8
  EXPECT_DOUBLE_EQ(swimmer_disk_mass(SwimmerMass::FIXED, rho, p, 0, 6.0, 2), rho * M_PI * 4.0);
  EXPECT_DOUBLE_EQ(swimmer_disk_mass(SwimmerMass::FIXED, rho, p, 1, 6.0, 2), rho * M_PI * 16.0);
  // 3D: the volume, rho pi d^3 / 6
  EXPECT_DOUBLE_EQ(swimmer_disk_mass(SwimmerMass::AREA, 1.0, p, 1, 6.0, 3), M_PI * 36.0);

  SwimmerMass rule = SwimmerMass::AREA;
  ASSERT_TRUE(parse_swimmer_mass("fixed", rule));
  EXPECT_EQ(rule, SwimmerMass::FIXED);
  EXPECT_STREQ(swimmer_mass_name(rule), "fixed");
  EXPECT_FALSE(parse_swimmer_mass("Fixed", rule));    // words are lower case
  EXPECT_FALSE(parse_swimmer_mass("", rule));
  EXPECT_EQ(rule, SwimmerMass::FIXED);    // untouched by a failed parse
}

TEST(ModelMassRules, DataFileDensity)
{
  // LAMMPS' read_data: m = density pi d^3 / 6; AREA: m = density pi d^2 / 4
  EXPECT_DOUBLE_EQ(data_file_mass(DataDensity::VOLUME, 2.0, 3.0), 2.0 * M_PI * 27.0 / 6.0);
  EXPECT_DOUBLE_EQ(data_file_mass(DataDensity::AREA, 2.0, 3.0), 2.0 * M_PI * 9.0 / 4.0);
  // the bed's column 1.5 rho / d gives the area mass under read_data's rule
  const double column = data_density_for_area(0.68, 0.9);
  EXPECT_DOUBLE_EQ(column, 1.5 * 0.68 / 0.9);
  EXPECT_DOUBLE_EQ(data_file_mass(DataDensity::VOLUME, column, 0.9), 0.68 * M_PI * 0.81 / 4.0);
  DataDensity rule = DataDensity::VOLUME;
  ASSERT_TRUE(parse_data_density("area", rule));
  EXPECT_STREQ(data_density_name(rule), "area");
  EXPECT_FALSE(parse_data_density("mass", rule));
}

TEST(ModelStartRule, TheClockMayNotStartInThePast)
{
  EXPECT_EQ(stroke_start_problem(5.0, 5.0), "");    // at the run's start: fine
  EXPECT_EQ(stroke_start_problem(6.0, 5.0), "");
  EXPECT_EQ(stroke_start_problem(-1.0, 0.0),
            "start -1 is before the current time 0: the stroke clock cannot start in the past");
  EXPECT_EQ(stroke_start_problem(NaN, 0.0).rfind("start ", 0), 0u);
  EXPECT_NE(stroke_start_problem(NaN, 0.0).find("must be a finite number"), std::string::npos);
}
