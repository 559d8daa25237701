/* ----------------------------------------------------------------------
   sandswim - unit tests of src/model/stroke.h: the schedule of Eq. (1) of
   Shimada, Kadau, Shinbrot and Herrmann, "Swimming in granular media",
   the fast-deflation option, disk masses and per-stroke observables.
   Reference values are written out from Eq. (1) by hand, independently of
   the implementation: L0 ramps by (L0+ - L0-)/T in A and back in C, D_A
   grows by (D+ - D-)/T in B and shrinks in D, D_P the opposite.
------------------------------------------------------------------------- */

#include "stroke.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

using sandswim::disk_mass;
using sandswim::Stroke;
using sandswim::StrokeParams;
using sandswim::StrokeState;

namespace {

constexpr double TOL = 1.0e-12;

// Eq. (1) integrated by hand at time t for the paper's proportions
struct Expected {
  int phase;
  double l0, da, dp, l0_rate, da_rate, dp_rate;
};

Expected eq1(const StrokeParams &p, double t)
{
  const double T = p.period;
  const double dL = p.lplus - p.lminus, dD = p.dplus - p.dminus;
  const double tp = std::fmod(t, 4.0 * T);
  Expected e{};
  if (tp < T) {
    e = {0, p.lminus + dL * tp / T, p.dminus, p.dplus, dL / T, 0.0, 0.0};
  } else if (tp < 2.0 * T) {
    const double s = tp - T;
    e = {1, p.lplus, p.dminus + dD * s / T, p.dplus - dD * s / T, 0.0, dD / T, -dD / T};
  } else if (tp < 3.0 * T) {
    const double s = tp - 2.0 * T;
    e = {2, p.lplus - dL * s / T, p.dplus, p.dminus, -dL / T, 0.0, 0.0};
  } else {
    const double s = tp - 3.0 * T;
    e = {3, p.lminus, p.dplus - dD * s / T, p.dminus + dD * s / T, 0.0, -dD / T, dD / T};
  }
  return e;
}

}    // namespace

/* ---------------------------------------------------------------------- */

TEST(Stroke, PaperProportions)
{
  const StrokeParams p = StrokeParams::paper(20.0, 40.0);
  EXPECT_DOUBLE_EQ(p.dminus, 10.0);          // D+/D- = 2
  EXPECT_DOUBLE_EQ(p.lminus, 25.0);          // L0- = 2.5 D-
  EXPECT_DOUBLE_EQ(p.lplus, 50.0);           // L0+/L0- = 2
  EXPECT_DOUBLE_EQ(p.frequency(), 0.125);    // the paper's F = D+/4T for Fig. 3
  EXPECT_DOUBLE_EQ(p.max_area(), M_PI * 100.0);
  EXPECT_DOUBLE_EQ(p.stroke_time(), 160.0);
  EXPECT_TRUE(p.problem().empty());
}

/* ---------------------------------------------------------------------- */

TEST(Stroke, InitialShape)
{
  const Stroke s(StrokeParams::paper(8.0, 16.0));
  const StrokeState st = s.at(0.0);
  EXPECT_EQ(st.stroke, 0);
  EXPECT_EQ(st.phase, 0);
  EXPECT_EQ(st.l0, 10.0);    // (L0-, D-, D+)
  EXPECT_EQ(st.da, 4.0);
  EXPECT_EQ(st.dp, 8.0);
}

/* ---------------------------------------------------------------------- */

TEST(Stroke, MatchesEquationOneAtSampledTimes)
{
  const StrokeParams p = StrokeParams::paper(8.0, 16.0);
  const Stroke s(p);
  // 997 times over three strokes, avoiding exact phase boundaries
  for (int i = 0; i < 997; i++) {
    const double t = 3.0 * p.stroke_time() * (i + 0.5) / 997.0;
    const StrokeState st = s.at(t);
    const Expected e = eq1(p, t);
    ASSERT_EQ(st.phase, e.phase) << "t = " << t;
    EXPECT_EQ(st.stroke, static_cast<long>(std::floor(t / p.stroke_time()))) << "t = " << t;
    EXPECT_NEAR(st.l0, e.l0, TOL) << "t = " << t;
    EXPECT_NEAR(st.da, e.da, TOL) << "t = " << t;
    EXPECT_NEAR(st.dp, e.dp, TOL) << "t = " << t;
    EXPECT_NEAR(st.l0_rate, e.l0_rate, TOL) << "t = " << t;
    EXPECT_NEAR(st.da_rate, e.da_rate, TOL) << "t = " << t;
    EXPECT_NEAR(st.dp_rate, e.dp_rate, TOL) << "t = " << t;
    EXPECT_NEAR(st.tphase, std::fmod(t, p.period), TOL) << "t = " << t;
  }
}

/* ---------------------------------------------------------------------- */

TEST(Stroke, ContinuousAcrossPhaseBoundaries)
{
  const StrokeParams p = StrokeParams::paper(8.0, 16.0);
  const Stroke s(p);
  for (int k = 1; k <= 12; k++) {
    const double tb = k * p.period;
    const StrokeState lo = s.at(std::nextafter(tb, 0.0));
    const StrokeState hi = s.at(tb);
    EXPECT_NEAR(lo.l0, hi.l0, TOL) << "boundary " << k;
    EXPECT_NEAR(lo.da, hi.da, TOL) << "boundary " << k;
    EXPECT_NEAR(lo.dp, hi.dp, TOL) << "boundary " << k;
    EXPECT_EQ(hi.phase, k % 4);
    EXPECT_EQ(hi.stroke, k / 4);
  }
}

/* ---------------------------------------------------------------------- */

TEST(Stroke, ExactRatesIntegrateToTheShape)
{
  // integrate the rates with the midpoint rule over many strokes: piecewise
  // constant rates make it exact up to round-off, and no drift accumulates
  const StrokeParams p = StrokeParams::paper(10.0, 5.0);
  const Stroke s(p);
  const int nstep = 4000;    // 200 steps per phase, boundaries on the grid
  const double dt = 20.0 * p.period / nstep;
  double l0 = p.lminus, da = p.dminus, dp = p.dplus;
  for (int n = 0; n < nstep; n++) {
    const StrokeState mid = s.at((n + 0.5) * dt);
    l0 += mid.l0_rate * dt;
    da += mid.da_rate * dt;
    dp += mid.dp_rate * dt;
  }
  const StrokeState end = s.at(nstep * dt);
  EXPECT_NEAR(l0, end.l0, 1.0e-10);
  EXPECT_NEAR(da, end.da, 1.0e-10);
  EXPECT_NEAR(dp, end.dp, 1.0e-10);
  EXPECT_NEAR(end.l0, p.lminus, 1.0e-10);    // five full strokes: back to the start
  EXPECT_NEAR(end.da, p.dminus, 1.0e-10);
  EXPECT_NEAR(end.dp, p.dplus, 1.0e-10);
}

/* ---------------------------------------------------------------------- */

TEST(Stroke, FastDeflation)
{
  StrokeParams p = StrokeParams::paper(8.0, 16.0);
  p.deflate = 0.25;
  const Stroke s(p);
  const double T = p.period, dD = p.dplus - p.dminus;
  // phase B: the posterior deflates over T/4 at 4 dD/T, then holds at D-
  StrokeState st = s.at(T + 0.1 * T);
  EXPECT_NEAR(st.dp, p.dplus - dD * 0.1 / 0.25, TOL);
  EXPECT_NEAR(st.dp_rate, -dD / (0.25 * T), TOL);
  EXPECT_NEAR(st.da, p.dminus + dD * 0.1, TOL);    // inflation unchanged
  EXPECT_NEAR(st.da_rate, dD / T, TOL);
  st = s.at(T + 0.5 * T);
  EXPECT_NEAR(st.dp, p.dminus, TOL);
  EXPECT_EQ(st.dp_rate, 0.0);
  // phase D: the anterior deflates fast, the posterior inflates at dD/T
  st = s.at(3.0 * T + 0.2 * T);
  EXPECT_NEAR(st.da, p.dplus - dD * 0.2 / 0.25, TOL);
  EXPECT_NEAR(st.da_rate, -dD / (0.25 * T), TOL);
  EXPECT_NEAR(st.dp, p.dminus + dD * 0.2, TOL);
  st = s.at(3.0 * T + 0.9 * T);
  EXPECT_NEAR(st.da, p.dminus, TOL);
  EXPECT_EQ(st.da_rate, 0.0);
  // phases A and C are not affected
  for (double f : {0.1, 0.6, 0.95}) {
    const StrokeState a = s.at(f * T), c = s.at((2.0 + f) * T);
    const Expected ea = eq1(p, f * T), ec = eq1(p, (2.0 + f) * T);
    EXPECT_NEAR(a.l0, ea.l0, TOL);
    EXPECT_NEAR(c.l0, ec.l0, TOL);
  }
}

/* ---------------------------------------------------------------------- */

TEST(Stroke, DeflateOneIsThePaperStroke)
{
  const StrokeParams p = StrokeParams::paper(6.0, 3.0);
  const Stroke s(p);
  for (int i = 0; i < 101; i++) {
    const double t = 4.0 * p.period * (i + 0.37) / 101.0;
    const Expected e = eq1(p, t);
    EXPECT_NEAR(s.at(t).dp, e.dp, TOL);
    EXPECT_NEAR(s.at(t).da, e.da, TOL);
  }
}

/* ---------------------------------------------------------------------- */

TEST(Stroke, RejectsBadParameters)
{
  StrokeParams p = StrokeParams::paper(8.0, 16.0);
  p.dminus = 8.0;
  EXPECT_NE(p.problem().find("dminus"), std::string::npos);
  EXPECT_THROW(Stroke{p}, std::invalid_argument);
  p = StrokeParams::paper(8.0, 0.0);
  EXPECT_NE(p.problem().find("period"), std::string::npos);
  p = StrokeParams::paper(8.0, 16.0);
  p.deflate = 0.0;
  EXPECT_NE(p.problem().find("deflate"), std::string::npos);
  p.deflate = 1.5;
  EXPECT_NE(p.problem().find("deflate"), std::string::npos);
}

/* ---------------------------------------------------------------------- */

TEST(Stroke, DiskMass)
{
  // area density in 2D, volume density in 3D
  EXPECT_NEAR(disk_mass(0.68, 2.0, 2), 0.68 * M_PI, TOL);
  EXPECT_NEAR(disk_mass(0.68, 2.0, 3), 0.68 * M_PI * 8.0 / 6.0, TOL);
}

/* ---------------------------------------------------------------------- */

TEST(Stroke, Observables)
{
  // V = dx/4T, E = S dx/W with S = pi (D+)^2/4, F = D+/4T
  const StrokeParams p = StrokeParams::paper(20.0, 40.0);
  const auto o = sandswim::stroke_observables(p, 12.5, 3000.0);
  EXPECT_NEAR(o.velocity, 12.5 / 160.0, TOL);
  EXPECT_NEAR(o.efficiency, M_PI * 100.0 * 12.5 / 3000.0, TOL);
  EXPECT_NEAR(o.frequency, 0.125, TOL);
  EXPECT_EQ(sandswim::stroke_observables(p, 1.0, 0.0).efficiency, 0.0);
}

// a clock counted in timesteps reaches a phase boundary only to round-off:
// a deck types "timestep ${dt}" with dt = 4T/54548 printed to 15 digits
// (LAMMPS' %.15g), and 54548 such steps make 5.9999999999999982, which must
// read as the end of the first stroke (F = 1, D+ = 6: T = 1.5)
TEST(Stroke, StepCountedClockLandsOnTheBoundary)
{
  const sandswim::Stroke stroke(sandswim::StrokeParams::paper(6.0, 1.5));
  const long nsteps = 54548;
  const double dt = 0.000109994866906211;    // "%.15g" of 6/54548
  const double t = static_cast<double>(nsteps) * dt;
  ASSERT_NE(t, 6.0);    // the round-off this guards against is real here
  const sandswim::StrokeState s = stroke.at(t);
  EXPECT_EQ(s.stroke, 1);
  EXPECT_EQ(s.phase, 0);
  EXPECT_DOUBLE_EQ(s.l0, stroke.params().lminus);
  // one step earlier is still inside phase D of the first stroke
  const sandswim::StrokeState before = stroke.at(static_cast<double>(nsteps - 1) * dt);
  EXPECT_EQ(before.stroke, 0);
  EXPECT_EQ(before.phase, 3);
}
