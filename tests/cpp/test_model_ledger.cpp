/* ----------------------------------------------------------------------
   sandswim - unit tests of src/model/ledger.h, the stroke ledger both
   engines book a swimmer's strokes in.  References: the ledger's contract
   in ledger.h (direction = unit(anterior - posterior) taken at start(),
   dx = (mid_end - mid_start) . direction, work booked per disk and phase,
   close() resets the open stroke and keeps the totals) with the numbers
   worked out by hand in each comment.
------------------------------------------------------------------------- */

#include "ledger.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using sandswim::StrokeLedger;
using sandswim::StrokeRecord;

namespace {

// every field visit() lists, as doubles, and how many of each kind
struct Snapshot {
  std::vector<double> values;
  int nbool = 0, nlong = 0, ndouble = 0;
  void operator()(bool &b)
  {
    values.push_back(b ? 1.0 : 0.0);
    ++nbool;
  }
  void operator()(long &l)
  {
    values.push_back(static_cast<double>(l));
    ++nlong;
  }
  void operator()(double &x)
  {
    values.push_back(x);
    ++ndouble;
  }
};

// writes a snapshot's values back, in the same order
struct Restore {
  const std::vector<double> &values;
  std::size_t i = 0;
  void operator()(bool &b) { b = values[i++] != 0.0; }
  void operator()(long &l) { l = static_cast<long>(values[i++]); }
  void operator()(double &x) { x = values[i++]; }
};

Snapshot snapshot(StrokeLedger &l)
{
  Snapshot s;
  l.visit(s);
  return s;
}

}    // namespace

/* ---------------------------------------------------------------------- */

TEST(ModelLedger, StartTakesTheUnitAxis)
{
  StrokeLedger l;
  EXPECT_FALSE(l.started());
  const double axis[3] = {3.0, 4.0, 0.0}, mid[3] = {1.0, 2.0, 0.0};
  ASSERT_TRUE(l.start(axis, mid, 0));
  EXPECT_TRUE(l.started());
  // (3, 4, 0) / 5
  EXPECT_DOUBLE_EQ(l.direction()[0], 0.6);
  EXPECT_DOUBLE_EQ(l.direction()[1], 0.8);
  EXPECT_EQ(l.direction()[2], 0.0);
  EXPECT_EQ(l.open_stroke(), 0);
}

TEST(ModelLedger, ZeroAxisIsRefused)
{
  StrokeLedger l;
  const double axis[3] = {0.0, 0.0, 0.0}, mid[3] = {1.0, 2.0, 0.0};
  EXPECT_FALSE(l.start(axis, mid, 0));
  EXPECT_FALSE(l.started());    // the contract: nothing is taken from a refused start
}

TEST(ModelLedger, CloseBooksTheStrokeAndResetsIt)
{
  StrokeLedger l;
  const double axis[3] = {3.0, 4.0, 0.0}, mid0[3] = {1.0, 2.0, 0.0};
  l.start(axis, mid0, 0);
  l.add_work(0, 0, 1.0);     // anterior, phase A
  l.add_work(0, 0, 0.5);     // booked twice: 1.5
  l.add_work(1, 3, -2.0);    // posterior, phase D
  l.add_actuator(7.0);
  // the midpoint moved by (0.6, 0.8) * 2 + a sideways (0.8, -0.6) * 5
  const double mid1[3] = {1.0 + 1.2 + 4.0, 2.0 + 1.6 - 3.0, 0.0};
  const StrokeRecord r = l.close(64.0, mid1);
  EXPECT_EQ(r.stroke, 1);           // 1-based: the first stroke closed
  EXPECT_EQ(r.time, 64.0);          // the time passed in
  EXPECT_NEAR(r.dx, 2.0, 1e-14);    // only the part along the start direction
  EXPECT_EQ(r.work_disk[0][0], 1.5);
  EXPECT_EQ(r.work_disk[1][3], -2.0);
  EXPECT_EQ(r.work_disk[0][1], 0.0);
  EXPECT_EQ(r.work(), -0.5);    // 1.5 - 2
  EXPECT_EQ(r.work_actuator, 7.0);
  EXPECT_EQ(l.completed(), 1);
  EXPECT_EQ(l.open_stroke(), 1);
  EXPECT_EQ(l.last().dx, r.dx);
  // the open stroke starts from zero, the totals keep everything
  EXPECT_EQ(l.work_open(0, 0), 0.0);
  EXPECT_EQ(l.work_total(0, 0), 1.5);
  EXPECT_EQ(l.actuator_total(), 7.0);
  // the next stroke is measured from the midpoint at the close, along the
  // direction of the clock start (not re-taken)
  l.add_work(0, 0, 4.0);
  const double mid2[3] = {mid1[0] + 0.6, mid1[1] + 0.8, 0.0};
  const StrokeRecord r2 = l.close(128.0, mid2);
  EXPECT_EQ(r2.stroke, 2);
  EXPECT_NEAR(r2.dx, 1.0, 1e-14);
  EXPECT_EQ(r2.work_disk[0][0], 4.0);
  EXPECT_EQ(r2.work_actuator, 0.0);
  EXPECT_EQ(l.work_total(0, 0), 5.5);
}

TEST(ModelLedger, StartAtALaterStrokeNumbersFromThere)
{
  StrokeLedger l;
  const double axis[3] = {1.0, 0.0, 0.0}, mid[3] = {0.0, 0.0, 0.0};
  l.start(axis, mid, 3);    // a clock that started three strokes ago
  EXPECT_EQ(l.close(1.0, mid).stroke, 4);
  EXPECT_EQ(l.completed(), 1);    // completed counts this ledger's closes
}

TEST(ModelLedger, VisitRoundTripRestoresEveryField)
{
  StrokeLedger a;
  const double axis[3] = {-1.0, 1.0, 0.0}, mid[3] = {5.0, 6.0, 0.0};
  a.start(axis, mid, 2);
  a.add_work(0, 1, 0.25);
  a.add_work(1, 2, 0.75);
  a.add_actuator(3.0);
  const double mid1[3] = {4.0, 7.0, 0.0};
  a.close(10.0, mid1);
  a.add_work(1, 0, -0.125);    // an open stroke mid-way
  a.add_actuator(1.0);

  Snapshot s = snapshot(a);
  // NFIELD is the count visit() produces: 1 bool, 2 longs, the rest doubles
  EXPECT_EQ(static_cast<int>(s.values.size()), StrokeLedger::NFIELD);
  EXPECT_EQ(s.nbool, 1);
  EXPECT_EQ(s.nlong, 3);    // open_, completed_, last_.stroke

  StrokeLedger b;
  Restore r{s.values};
  b.visit(r);
  EXPECT_EQ(snapshot(b).values, s.values);
  EXPECT_TRUE(b.started());
  EXPECT_EQ(b.completed(), 1);
  EXPECT_EQ(b.open_stroke(), 3);
  EXPECT_EQ(b.work_open(1, 0), -0.125);
  // both close the open stroke to the same record
  const double mid2[3] = {3.0, 8.0, 0.0};
  const StrokeRecord ra = a.close(20.0, mid2), rb = b.close(20.0, mid2);
  EXPECT_EQ(rb.stroke, 4);
  EXPECT_EQ(ra.dx, rb.dx);
  EXPECT_NEAR(rb.dx, std::sqrt(2.0), 1e-14);    // (-1, 1) . (-1, 1) / sqrt 2
  EXPECT_EQ(ra.work_disk[1][0], rb.work_disk[1][0]);
  EXPECT_EQ(rb.work_actuator, 1.0);
}
