// The swimmer in the EDMD engine: exact energy accounting, the per-stroke
// rows, the bond's kick scheme and its convergence, growing-disk contacts.

#include "builders.h"
#include "edmd.h"
#include "edmd_test_support.h"
#include "stroke.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace sandswim;
using namespace sandswim::edmd;

using sandswim::edmd::test::error_of;
using sandswim::edmd::test::slurp;

namespace {

Scene swimmer_scene(double dplus, double period)
{
  return with_swimmer(Scene(), dplus, period);
}

Scene bed_scene(double dplus, double period)
{
  return with_swimmer(lid_bed_scene(0.3), dplus, period);
}

DataFile small_bed(double dplus, int columns, int layers, uint64_t seed)
{
  return swimmer_bed(columns, layers, dplus, seed);
}

double swimmer_energy(const Engine &e, double g)
{
  // kinetic + gravitational energy of the two swimmer disks (IDs 1, 2 at 0, 1)
  const auto v = e.velocities(), x = e.positions(), m = e.masses();
  double E = 0.0;
  for (int i = 0; i < 2; ++i)
    E += 0.5 * m[i] * (v[2 * i] * v[2 * i] + v[2 * i + 1] * v[2 * i + 1]) + m[i] * g * x[2 * i + 1];
  return E;
}

}    // namespace

/* ----------------------------------------------------------------------
   kinetic + gravitational + lid + bond + dissipated = initial + swimmer
   work, to round-off, in a lid-loaded inelastic bed with TC and mass
   following area; and the same with fixed mass
------------------------------------------------------------------------- */

TEST(EdmdSwimmer, EnergyBalanceClosesToRoundOff)
{
  for (bool area : {true, false}) {
    Scene sc = bed_scene(6.0, 2.0);
    sc.swimmer_mass = area ? SwimmerMass::AREA : SwimmerMass::FIXED;
    Engine e(sc, small_bed(6.0, 30, 16, 4));
    e.run_until(8.5);    // a full stroke and a bit
    const EnergyTerms E = e.energy();
    const double scale = std::fabs(E.initial) + E.dissipated + std::fabs(E.work_inflation) +
        std::fabs(E.work_bond) + std::fabs(E.mass_change);
    std::printf("mass %s: residual %.3e of %.4g (dissipated %.4g, inflation %.4g, bond %.4g, "
                "mass %.4g), %llu events\n",
                area ? "area" : "fixed", E.residual, scale, E.dissipated, E.work_inflation,
                E.work_bond, E.mass_change, (unsigned long long) e.counters().events);
    EXPECT_GT(e.counters().swimmer, 1000u);
    EXPECT_GT(e.counters().tc_elastic, 1000u);
    EXPECT_GT(E.dissipated, 0.0);
    EXPECT_GT(E.work_inflation, 0.0);
    EXPECT_LT(std::fabs(E.residual) / scale, 1e-12);
    if (area)
      EXPECT_NE(E.mass_change, 0.0);
    else
      EXPECT_EQ(E.mass_change, 0.0);
    EXPECT_EQ(e.check_invariants(), "");
    EXPECT_LT(e.check_overlaps().worst, 1e-10);
    EXPECT_EQ(e.swimmer().strokes, 1);
  }
}

/* ----------------------------------------------------------------------
   per-stroke rows: W is the sum of the eight disk-phase columns, and the
   actuators' work differs from W by the swimmer's own energy change
   (kinetic, gravitational, bond) minus what the mass change created
------------------------------------------------------------------------- */

TEST(EdmdSwimmer, StrokeRowsAddUp)
{
  const double dplus = 6.0, period = 2.0;
  Scene sc = bed_scene(dplus, period);
  Engine e(sc, small_bed(dplus, 30, 16, 5));
  double es_prev = swimmer_energy(e, 1.0), u_prev = e.energy().bond,
         mass_prev = e.energy().mass_change;
  for (int k = 1; k <= 2; ++k) {
    e.run_until(k * 4.0 * period);
    ASSERT_EQ(static_cast<int>(e.strokes().size()), k);
    const StrokeRecord &r = e.strokes().back();
    EXPECT_DOUBLE_EQ(r.time, k * 4.0 * period);
    double sum = 0.0;
    for (auto &disk : r.work_disk)
      for (double w : disk) sum += w;
    EXPECT_EQ(sum, r.work());
    const double es = swimmer_energy(e, 1.0), u = e.energy().bond, mass = e.energy().mass_change;
    const double own = (es - es_prev) + (u - u_prev) - (mass - mass_prev);
    EXPECT_NEAR(r.work_actuator - r.work(), own, 1e-9 * std::fabs(r.work_actuator))
        << "stroke " << k;
    // the posterior disk anchors in A and inflates in D; the anterior inflates in B
    EXPECT_GT(r.work_disk[0][1], 0.0);
    EXPECT_GT(r.work_disk[1][3], 0.0);
    es_prev = es;
    u_prev = u;
    mass_prev = mass;
  }
  // the work on the surroundings splits into translation and inflation (e = 1)
  const SwimmerInfo s = e.swimmer();
  for (int k = 0; k < 2; ++k)
    EXPECT_NEAR(s.work[k], s.translation[k] + s.inflation[k], 1e-9 * std::fabs(s.work[k]));
}

/* ----------------------------------------------------------------------
   a swimmer in empty space under fixed mass: the centre of mass stays at
   rest (kicks are equal and opposite), the shape follows L0 within the
   lag K predicts, and the kick scheme converges like h^2 to the exact
   phase-A solution L(t) = L0(t) - (v/omega) sin(omega t), v = dL0/dt
------------------------------------------------------------------------- */

TEST(EdmdSwimmer, FreeSwimmerBondConverges)
{
  const double dplus = 4.0, period = 1.0;
  const StrokeParams p = StrokeParams::paper(dplus, period);
  const double ma = disk_mass(0.68, p.dminus, 2), mp = disk_mass(0.68, p.dplus, 2);
  const double mu = ma * mp / (ma + mp);
  const double K = 1.0e4, omega = std::sqrt(K / mu), v = (p.lplus - p.lminus) / period;
  const double t_check = 0.9 * period;
  const double exact = p.lminus + v * t_check - (v / omega) * std::sin(omega * t_check);
  double previous_error = 0.0;
  const double h0 = 0.02 / omega;
  for (int level = 0; level < 4; ++level) {
    Scene sc = swimmer_scene(dplus, period);
    sc.swimmer_mass = SwimmerMass::FIXED;
    sc.bond_dt = h0 * std::pow(0.5, level);
    sc.periodic_y = true;
    Engine e(sc, lone_swimmer(dplus));
    e.run_until(t_check);
    const double err = std::fabs(e.swimmer().length - exact);
    // centre of mass at rest (fixed mass, no other bodies)
    const auto vel = e.velocities(), m = e.masses();
    const double px = m[0] * vel[0] + m[1] * vel[2], py = m[0] * vel[1] + m[1] * vel[3];
    EXPECT_LT(std::hypot(px, py), 1e-12 * (ma + mp) * v);
    // shape follows L0 within the lag amplitude v / omega
    EXPECT_LT(std::fabs(e.swimmer().length - e.swimmer().l0), 1.01 * v / omega);
    std::printf("bond_dt %.3e: |L - L_exact| = %.3e\n", sc.bond_dt, err);
    if (level > 0) {
      const double ratio = previous_error / err;
      EXPECT_GT(ratio, 3.0) << "level " << level;
      EXPECT_LT(ratio, 5.0) << "level " << level;
    }
    previous_error = err;
  }
}

/* ----------------------------------------------------------------------
   a growing disk meets a resting grain exactly when the gap has closed,
   and the elastic kick includes the surface speed.  The grain sits above
   where the anterior disk ends phase A (it slides along x beneath it, at
   more than contact distance); in phase B the disk grows at
   dR/dt = (D+ - D-)/(2T), closing the gap at t = T + gap / (dR/dt); a
   disk of mass M at rest then gives the grain 2 (dR/dt) M / (M + m).
------------------------------------------------------------------------- */

TEST(EdmdSwimmer, GrowingDiskHitsRestingGrainOnTime)
{
  const double dplus = 4.0, period = 10.0;
  const StrokeParams p = StrokeParams::paper(dplus, period);
  DataFile d = lone_swimmer(dplus);
  const double M = disk_mass(0.68, p.dminus, 2), Mp = disk_mass(0.68, p.dplus, 2);
  const double shift = (p.lplus - p.lminus) * Mp / (M + Mp);    // anterior's move in phase A
  const double gap = 0.3, rg = 0.5, m = disk_mass(1.0, 2.0 * rg, 2);
  d.id.push_back(3);
  d.type.push_back(1);
  d.diameter.push_back(2.0 * rg);
  d.density.push_back(sphere_density(1.0, 2.0 * rg));
  d.x.push_back(d.x[0] + shift);
  d.y.push_back(d.y[0] + 0.5 * p.dminus + rg + gap);
  d.vx.push_back(0.0);
  d.vy.push_back(0.0);
  Scene sc = swimmer_scene(dplus, period);
  sc.periodic_y = true;
  sc.swimmer_mass = SwimmerMass::FIXED;
  Engine e(sc, d);
  const double rate = 0.5 * (p.dplus - p.dminus) / period;
  const double t_hit = period + gap / rate;
  e.run_until(t_hit - 1e-3);
  EXPECT_EQ(e.counters().swimmer, 0u);
  e.run_until(t_hit + 1e-3);
  EXPECT_EQ(e.counters().swimmer, 1u);
  const auto v = e.velocities();
  // tolerance: after phase A the bond still rings with relative speed up to
  // v = dL0/dt = 0.5 and amplitude v/omega = 0.007, so the disk's x speed
  // (<= 0.4) projects onto a contact normal tilted by up to 0.007/2.5: a
  // normal-speed error up to 1.2e-3, 1.2% of dR/dt.  2% bounds it.
  EXPECT_NEAR(v[5], 2.0 * rate * M / (M + m), 0.02 * 2.0 * rate * M / (M + m));
  EXPECT_NEAR(v[4], 0.0, 1e-2 * rate);
  // the inflation work equals the grain's energy gain plus the disk's (e = 1)
  const SwimmerInfo s = e.swimmer();
  EXPECT_NEAR(s.work[0], 0.5 * m * (v[4] * v[4] + v[5] * v[5]), 1e-12);
}
