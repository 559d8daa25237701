// The driven disk of the EDMD engine (docs/edmd.md, The driven disk): a
// disk at a prescribed constant velocity, infinitely massive in its
// collisions and not falling.  References: the analytic reflection off a
// moving wall (v' = V - e (v - V) along the normal, 2V - v when elastic),
// the free-fall parabola, conservation of momentum (the grains' change is
// what the driven disk, gravity, the floor and the lid gave them) and of
// energy (the drive's work), and brute-force time stepping of the gap.

#include "builders.h"
#include "edmd.h"
#include "edmd_test_support.h"
#include "event_times.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

using namespace sandswim::edmd;
using sandswim::edmd::test::error_of;

namespace {

std::string tmp_path(const std::string &name)
{
  return std::string(SANDSWIM_BUILD_DIR) + "/test_edmd_driven_" + name;
}

// a lattice bed with a disk of diameter D (area density 1, type 2, the
// last atom, ID 1000) at (x, y), the grains it overlaps (with a gap) removed
DataFile bed_with_disk(int columns, int layers, double D, double x, double y, uint64_t seed)
{
  BedSpec spec;
  spec.columns = columns;
  spec.layers = layers;
  spec.seed = seed;
  DataFile bed = lattice_bed(spec);
  DataFile out = bed;
  out.id.clear();
  out.type.clear();
  out.diameter.clear();
  out.density.clear();
  out.x.clear();
  out.y.clear();
  out.vx.clear();
  out.vy.clear();
  out.ix.clear();
  out.iy.clear();
  const double Lx = bed.xhi - bed.xlo;
  for (std::size_t i = 0; i < bed.size(); ++i) {
    double dx = bed.x[i] - x;
    dx -= Lx * std::round(dx / Lx);
    const double dy = bed.y[i] - y;
    if (std::sqrt(dx * dx + dy * dy) < 0.5 * (D + bed.diameter[i]) + 0.05) continue;
    out.id.push_back(bed.id[i]);
    out.type.push_back(bed.type[i]);
    out.diameter.push_back(bed.diameter[i]);
    out.density.push_back(bed.density[i]);
    out.x.push_back(bed.x[i]);
    out.y.push_back(bed.y[i]);
    out.vx.push_back(0.0);
    out.vy.push_back(0.0);
  }
  out.id.push_back(1000);
  out.type.push_back(2);
  out.diameter.push_back(D);
  out.density.push_back(1.5 / D);    // area density 1 in the volume rule (docs/edmd.md)
  out.x.push_back(x);
  out.y.push_back(y);
  out.vx.push_back(0.0);
  out.vy.push_back(0.0);
  return out;
}

// disks by hand: (x, y, d, vx, vy), IDs 1.., area density 1
DataFile disks(double Lx, double Ly, const std::vector<std::vector<double>> &list)
{
  DataFile d;
  d.xlo = 0.0;
  d.xhi = Lx;
  d.ylo = 0.0;
  d.yhi = Ly;
  long id = 1;
  for (const auto &p : list) {
    d.id.push_back(id++);
    d.type.push_back(1);
    d.x.push_back(p[0]);
    d.y.push_back(p[1]);
    d.diameter.push_back(p[2]);
    d.density.push_back(1.5 / p[2]);
    d.vx.push_back(p[3]);
    d.vy.push_back(p[4]);
  }
  d.has_velocities = true;
  return d;
}

Scene driven_scene(Scene sc, long id, double vx, double vy)
{
  sc.set("driven", std::to_string(id));
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", vx);
  sc.set("driven_vx", buf);
  std::snprintf(buf, sizeof buf, "%.17g", vy);
  sc.set("driven_vy", buf);
  return sc;
}

// the grains' total momentum (the driven disk left out)
void grain_momentum(const Engine &e, long driven_id, double p[2])
{
  const std::vector<double> v = e.velocities(), m = e.masses();
  const std::vector<long> ids = e.ids();
  p[0] = p[1] = 0.0;
  for (std::size_t i = 0; i < m.size(); ++i) {
    if (ids[i] == driven_id) continue;
    p[0] += m[i] * v[2 * i];
    p[1] += m[i] * v[2 * i + 1];
  }
}

double grain_mass(const Engine &e, long driven_id)
{
  const std::vector<double> m = e.masses();
  const std::vector<long> ids = e.ids();
  double M = 0.0;
  for (std::size_t i = 0; i < m.size(); ++i)
    if (ids[i] != driven_id) M += m[i];
  return M;
}

std::size_t index_of(const Engine &e, long id)
{
  const std::vector<long> ids = e.ids();
  for (std::size_t i = 0; i < ids.size(); ++i)
    if (ids[i] == id) return i;
  return ids.size();
}

}    // namespace

/* ----------------------------------------------------------------------
   driven_pair_time against brute force: f(t) = |dr + dv t + (0, g) t^2/2|^2
   - sigma^2 stepped on a fine grid (1e5 steps over the horizon); the first
   closing crossing must agree with the predicted root to the grid step
   (each root is then refined by bisection on the exact f, to 1e-12), and
   a prediction of NEVER means no crossing on the grid.  Cases: random
   approaches, grazing ones, a grain just bounced off the top (f(0) = 0,
   opening: the next crossing is its fall back), round-off overlaps.
------------------------------------------------------------------------- */

TEST(EdmdDriven, PairTimeAgainstStepping)
{
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  int hits = 0, misses = 0, bounces = 0;
  for (int c = 0; c < 3000; ++c) {
    const double g = c % 5 == 0 ? 0.0 : 0.2 + 1.5 * std::fabs(U(rng));
    const double sigma = 1.0 + 2.0 * std::fabs(U(rng));
    double dx, dy, dvx = 2.0 * U(rng), dvy = 2.0 * U(rng);
    if (c % 7 == 3) {
      // in contact: the grain at angle th on the disk, just reflected (opening)
      const double th = 0.3 + 2.5 * std::fabs(U(rng));
      dx = -sigma * std::cos(th);
      dy = -sigma * std::sin(th);    // dr = r_D - r_i: the grain above when sin > 0
      // opening: dr.dv > 0 (else reflect dv about the normal, as a collision does)
      const double b = dvx * dx + dvy * dy;
      if (b < 0.0) {
        dvx -= 2.0 * b * dx / (sigma * sigma);
        dvy -= 2.0 * b * dy / (sigma * sigma);
      }
      ++bounces;
    } else {
      dx = 4.0 * U(rng);
      dy = 4.0 * U(rng);
      if (dx * dx + dy * dy < sigma * sigma * 1.0001) continue;
    }
    const double T = 3.0;
    const double tau = driven_pair_time(dx, dy, dvx, dvy, g, sigma, T);
    auto f = [&](double t) {
      const double px = dx + dvx * t, py = dy + dvy * t + 0.5 * g * t * t;
      return px * px + py * py - sigma * sigma;
    };
    // the first closing crossing on the grid (a contact at t = 0 counts only when closing)
    const int N = 100000;
    const double h = T / N;
    double first = NEVER;
    for (int k = 0; k < N; ++k) {
      const double a = k * h, b = (k + 1) * h;
      if (f(a) > 0.0 && f(b) <= 0.0) {
        double lo = a, hi = b;
        for (int it = 0; it < 200 && hi - lo > 1e-13; ++it) {
          const double m = 0.5 * (lo + hi);
          (f(m) > 0.0 ? lo : hi) = m;
        }
        first = lo;
        break;
      }
    }
    if (first == NEVER) {
      ++misses;
      EXPECT_TRUE(tau >= T) << "case " << c << ": predicted " << tau << ", no contact before " << T;
    } else {
      ++hits;
      // a grazing pass that the grid sees within one step but the root skips
      // (or the reverse) is the only allowed difference: then the gap at the
      // minimum is below the grid's resolution
      EXPECT_NEAR(tau, first, 1e-9 * (1.0 + first)) << "case " << c;
    }
  }
  EXPECT_GT(hits, 500);
  EXPECT_GT(misses, 500);
  EXPECT_GT(bounces, 300);
  // a round-off overlap while closing collides now; while opening (g = 0) never
  EXPECT_EQ(driven_pair_time(-0.999999999999, 0.0, 1.0, 0.0, 1.0, 1.0, 2.0), 0.0);
  EXPECT_EQ(driven_pair_time(-0.999999999999, 0.0, -1.0, 0.0, 0.0, 1.0, 2.0), NEVER);
}

/* ----------------------------------------------------------------------
   a grain hitting the moving driven disk head-on reflects as off a wall
   moving at V: v' = V - e (v - V) (2V - v elastic), at the time the gap
   closes at the relative speed; the disk keeps its velocity exactly and
   books the grain's momentum change, the drive's work J.V
------------------------------------------------------------------------- */

TEST(EdmdDriven, HeadOnReflectionIsTheMovingWallOne)
{
  for (double e_sg : {1.0, 0.5}) {
    // disk (d = 2) at x = 5 moving +0.5, grain (d = 1) at x = 10 moving -1
    const DataFile d =
        disks(40.0, 20.0, {{10.0, 10.0, 1.0, -1.0, 0.0}, {5.0, 10.0, 2.0, 0.0, 0.0}});
    Scene sc = gas_scene(-1.0, 1);
    sc.temperature = -1.0;    // the file's velocities
    sc.restitution_swimmer = e_sg;
    sc.tc = 0.0;
    Engine e(driven_scene(sc, 2, 0.5, 0.0), d);
    const double t_hit = (10.0 - 5.0 - 1.5) / 1.5;
    e.run_until(t_hit - 1e-9);
    EXPECT_EQ(e.driven().collisions, 0u);
    e.run_until(t_hit + 1e-9);
    ASSERT_EQ(e.driven().collisions, 1u);
    const std::vector<double> v = e.velocities();
    const double want = 0.5 - e_sg * (-1.0 - 0.5);    // 2 V - v = 2 when elastic
    EXPECT_NEAR(v[0], want, 1e-14);
    EXPECT_NEAR(v[1], 0.0, 1e-14);
    EXPECT_EQ(v[2], 0.5);    // the disk: exactly its velocity
    EXPECT_EQ(v[3], 0.0);
    const double m = e.masses()[0];
    EXPECT_NEAR(e.driven().impulse[0], -m * (want + 1.0), 1e-13);
    EXPECT_NEAR(e.driven().work, m * (want + 1.0) * 0.5, 1e-13);
    // the energy balance: the grain's kinetic energy change is the drive's work
    // less what the restitution took
    EXPECT_NEAR(e.energy().residual, 0.0, 1e-13);
    // the grain, at 2 > 0.5, never catches the disk again: exactly one collision
    e.run_until(20.0);
    EXPECT_EQ(e.driven().collisions, 1u);
    EXPECT_NEAR(e.driven().position[0], std::fmod(5.0 + 0.5 * 20.0, 40.0), 1e-12);
    EXPECT_NEAR(e.driven().unwrapped[0], 5.0 + 0.5 * 20.0, 1e-12);
  }
}

/* ----------------------------------------------------------------------
   under gravity a grain falls onto the disk, which does not fall: the
   relative motion is a parabola (the quartic predictor).  A grain at rest
   a height h above the disk's top, carried along at the disk's vx, hits it
   after t1 = sqrt(2 h / g) at -g t1 and leaves at +g t1 (elastic), then
   bounces with contacts at t1, 3 t1, 5 t1, ...  Reference: free fall;
   tolerance 1e-9 over 6 bounces.  (Bouncing on top of a disk is unstable:
   a horizontal offset grows about sixfold a bounce, so round-off of 1e-16
   becomes visible after about ten.)
------------------------------------------------------------------------- */

TEST(EdmdDriven, GrainBouncesOnTheDiskUnderGravity)
{
  const double h = 0.8, g = 1.0, V = 0.37;
  // disk d = 2 at (10, 5); grain d = 1 above it, gap h
  const DataFile d =
      disks(30.0, 30.0, {{10.0, 5.0 + 1.5 + h, 1.0, V, 0.0}, {10.0, 5.0, 2.0, 0.0, 0.0}});
  Scene sc;
  sc.gravity = g;
  sc.tc = 0.0;
  Engine e(driven_scene(sc, 2, V, 0.0), d);
  const double t1 = std::sqrt(2.0 * h / g);
  for (int k = 0; k < 6; ++k) {
    const double tk = (2 * k + 1) * t1;
    e.run_until(tk - 1e-9);
    EXPECT_EQ(e.driven().collisions, static_cast<uint64_t>(k)) << "bounce " << k;
    e.run_until(tk + 1e-9);
    ASSERT_EQ(e.driven().collisions, static_cast<uint64_t>(k + 1)) << "bounce " << k;
    const std::vector<double> v = e.velocities();
    // 2 V - v with V_y = 0, then 1e-9 of free fall
    EXPECT_NEAR(v[1], g * t1 - g * 1e-9, 1e-11) << "bounce " << k;
    EXPECT_NEAR(v[0], V, 1e-9);
  }
  EXPECT_EQ(e.check_invariants(), "");
  EXPECT_NEAR(e.energy().residual, 0.0, 1e-11);
}

/* ----------------------------------------------------------------------
   in a TC bed under the lid the driven disk keeps its velocity exactly and
   moves on a straight line; no overlap, the lists stay consistent
   (check_invariants checks the driven disk's member list against its
   definition); the grains' x momentum changes by exactly what they gave
   the disk and what the momentum sink took (floor, lid and gravity act
   along y), their y momentum by the floor's and the lid's impulses less
   the weight less the disk's share (a conservation law; tolerance 1e-10
   of the largest term: round-off of the sums), and the energy balance
   closes with the drive's work and the sink's energy.  Held by the sink,
   the bed resists: the mean force opposes the motion.
------------------------------------------------------------------------- */

TEST(EdmdDriven, KeepsItsVelocityAndConservesMomentum)
{
  const DataFile d = bed_with_disk(16, 10, 3.0, 9.6, 5.5, 4);
  Scene sc = lid_bed_scene(0.3);
  sc.restitution_grain = 0.7;
  sc.set("momentum_every", "0.01");
  const double vx = 0.4, vy = 0.0;
  Engine e(driven_scene(sc, 1000, vx, vy), d);
  EXPECT_EQ(e.kernel(), "gravity walls dissipation driven");
  e.run(2.0);    // the bed settles under the lid (pressures from here)
  double p0[2];
  grain_momentum(e, 1000, p0);
  const DrivenInfo s0 = e.driven();
  const double t0 = e.time();
  e.reset_virial();
  e.run(6.0);
  const DrivenInfo s1 = e.driven();
  EXPECT_EQ(s1.velocity[0], vx);
  EXPECT_EQ(s1.velocity[1], vy);
  EXPECT_NEAR(s1.unwrapped[0] - s0.unwrapped[0], vx * (e.time() - t0), 1e-10);
  EXPECT_NEAR(s1.unwrapped[1], 5.5, 1e-12);
  EXPECT_GT(s1.collisions - s0.collisions, 1000u);
  EXPECT_EQ(e.check_invariants(), "");
  EXPECT_LT(e.check_overlaps().worst, 1e-9);
  double p1[2];
  grain_momentum(e, 1000, p1);
  const double Jx = s1.impulse[0] - s0.impulse[0], Jy = s1.impulse[1] - s0.impulse[1];
  const Pressures p = e.pressures();
  const double span = e.time() - t0, width = e.box_width();
  const double floor = p.floor * width * span, lid = p.lid * width * span;
  const double weight = grain_mass(e, 1000) * 1.0 * span;
  EXPECT_GT(-Jx, 0.0);    // the drag opposes the motion
  const double sunk = s1.sink_momentum - s0.sink_momentum;
  EXPECT_NEAR((p1[0] - p0[0]) + Jx + sunk, 0.0, 1e-10 * std::fabs(Jx));
  const double scale = std::max(std::fabs(floor), std::fabs(weight));
  EXPECT_NEAR((p1[1] - p0[1]) - (floor - lid - weight - Jy), 0.0, 1e-10 * scale);
  const EnergyTerms E = e.energy();
  EXPECT_GT(E.work_driven, 0.0);
  EXPECT_NEAR(E.residual, 0.0, 1e-10 * (E.initial + E.work_driven + E.dissipated));
}

/* ----------------------------------------------------------------------
   in a periodic elastic gas without gravity, driven diagonally: both
   momentum components balance the disk's impulse, and the energy changes
   by exactly the drive's work (conservation laws, round-off tolerances)
------------------------------------------------------------------------- */

TEST(EdmdDriven, ConservesMomentumAndEnergyInAGas)
{
  DataFile d = hex_lattice(20, 20, 0.5, 0.15, 3, 1.0);
  // the atom nearest the centre becomes a disk of diameter 2.5 (grains it would overlap go)
  const double cx = 0.5 * (d.xlo + d.xhi), cy = 0.5 * (d.ylo + d.yhi);
  DataFile g = d;
  g.id.clear(), g.type.clear(), g.diameter.clear(), g.density.clear(), g.x.clear(), g.y.clear();
  g.vx.clear(), g.vy.clear(), g.ix.clear(), g.iy.clear();
  for (std::size_t i = 0; i < d.size(); ++i) {
    const double dx = d.x[i] - cx, dy = d.y[i] - cy;
    if (std::sqrt(dx * dx + dy * dy) < 1.25 + 0.5 * d.diameter[i] + 0.05) continue;
    g.id.push_back(d.id[i]);
    g.type.push_back(1);
    g.diameter.push_back(d.diameter[i]);
    g.density.push_back(d.density[i]);
    g.x.push_back(d.x[i]);
    g.y.push_back(d.y[i]);
    g.vx.push_back(0.0);
    g.vy.push_back(0.0);
  }
  g.id.push_back(5000);
  g.type.push_back(2);
  g.diameter.push_back(2.5);
  g.density.push_back(d.density[0]);
  g.x.push_back(cx);
  g.y.push_back(cy);
  g.vx.push_back(0.0);
  g.vy.push_back(0.0);
  Engine e(driven_scene(gas_scene(1.0, 9), 5000, 0.6, -0.45), g);
  EXPECT_EQ(e.kernel(), "flat walls dissipation driven");
  double p0[2];
  grain_momentum(e, 5000, p0);
  e.run_until(10.0);
  double p1[2];
  grain_momentum(e, 5000, p1);
  const DrivenInfo s = e.driven();
  EXPECT_GT(s.collisions, 50u);
  const double scale = std::hypot(s.impulse[0], s.impulse[1]);
  EXPECT_NEAR(p1[0] - p0[0] + s.impulse[0], 0.0, 1e-10 * scale);
  EXPECT_NEAR(p1[1] - p0[1] + s.impulse[1], 0.0, 1e-10 * scale);
  EXPECT_NEAR(s.work, -(s.impulse[0] * 0.6 + s.impulse[1] * -0.45), 1e-10 * std::fabs(s.work));
  const EnergyTerms E = e.energy();
  EXPECT_NEAR(E.kinetic - E.initial, s.work, 1e-10 * E.initial);
  EXPECT_NEAR(E.residual, 0.0, 1e-10 * E.initial);
  EXPECT_EQ(e.check_invariants(), "");
  EXPECT_LT(e.check_overlaps().worst, 1e-9);
  // at rest it is a fixed obstacle: no work, energy exactly conserved
  Engine f(driven_scene(gas_scene(1.0, 9), 5000, 0.0, 0.0), g);
  f.run_until(5.0);
  EXPECT_GT(f.driven().collisions, 20u);
  EXPECT_EQ(f.driven().work, 0.0);
  EXPECT_NEAR(f.energy().kinetic, f.energy().initial, 1e-10 * f.energy().initial);
}

/* ----------------------------------------------------------------------
   a checkpoint holds the driven disk (v5): a resumed run is the
   uninterrupted one bit for bit; a v4 file (the same bytes less the driven
   disk's fields, its checksum redone) still loads, with no driven disk
------------------------------------------------------------------------- */

namespace {
  // a checkpoint's closing FNV-1a hash of every byte before it (checkpoint.cpp)
  void append_checksum(std::string &bytes)
  {
    uint64_t h = 1469598103934665603ull;
    for (unsigned char ch : bytes) {
      h ^= ch;
      h *= 1099511628211ull;
    }
    bytes.append(reinterpret_cast<const char *>(&h), sizeof h);
  }
}    // namespace

TEST(EdmdDriven, CheckpointResumesBitForBit)
{
  const DataFile d = bed_with_disk(12, 8, 2.5, 7.2, 4.5, 5);
  const Scene sc = driven_scene(lid_bed_scene(0.3), 1000, 0.5, 0.0);
  Engine a(sc, d);
  a.run_until(1.5);
  const std::string path = tmp_path("resume.bin");
  a.save_checkpoint(path);
  a.run_until(3.0);
  Engine b = Engine::load_checkpoint(path);
  EXPECT_TRUE(b.driven().on);
  b.run_until(3.0);
  EXPECT_EQ(a.positions(), b.positions());
  EXPECT_EQ(a.velocities(), b.velocities());
  EXPECT_EQ(a.driven().impulse[0], b.driven().impulse[0]);
  EXPECT_EQ(a.driven().impulse[1], b.driven().impulse[1]);
  EXPECT_EQ(a.driven().work, b.driven().work);
  EXPECT_EQ(a.driven().collisions, b.driven().collisions);

  // a v4 checkpoint of a scene without a driven disk
  Engine c(lid_bed_scene(0.3), lattice_bed(BedSpec()));
  c.run_until(0.5);
  const std::string p5 = tmp_path("v5.bin");
  c.save_checkpoint(p5);
  std::string bytes;
  {
    std::ifstream in(p5, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  // the driven fields: on, disk, vx vy bx by bR shell, impulse[2], work,
  // collisions, members (empty), slot (n entries), bit; the momentum sink's
  // next index, momentum and energy; then v6's slow-impact rule and count
  const std::size_t n = static_cast<std::size_t>(c.size());
  const std::size_t tail6 = 8 + 8;
  const std::size_t tail = 1 + 4 + 6 * 8 + 2 * 8 + 8 + 8 + 8 + (8 + 4 * n) + 1 + 3 * 8 + tail6;
  std::string v4 = bytes.substr(0, bytes.size() - 8 - tail);
  const std::string m6 = "sandswim-edmd-checkpoint v6";
  ASSERT_EQ(v4.find(m6), 8u);
  v4[8 + m6.size() - 1] = '4';
  append_checksum(v4);
  const std::string p4 = tmp_path("v4.bin");
  std::ofstream(p4, std::ios::binary) << v4;
  // and a v5 one (the previous build's: no slow-impact rule)
  std::string v5 = bytes.substr(0, bytes.size() - 8 - tail6);
  v5[8 + m6.size() - 1] = '5';
  append_checksum(v5);
  const std::string p5old = tmp_path("v5old.bin");
  std::ofstream(p5old, std::ios::binary) << v5;
  Engine r5 = Engine::load_checkpoint(p5), r4 = Engine::load_checkpoint(p4);
  Engine r5old = Engine::load_checkpoint(p5old);
  EXPECT_FALSE(r4.driven().on);
  r5.run_until(1.5);
  r4.run_until(1.5);
  r5old.run_until(1.5);
  EXPECT_EQ(r4.positions(), r5.positions());
  EXPECT_EQ(r4.counters().events, r5.counters().events);
  EXPECT_EQ(r5old.positions(), r5.positions());
  EXPECT_EQ(r5old.counters().slow_elastic, 0u);
}

/* ----------------------------------------------------------------------
   bad input names the key and the value (or the atom)
------------------------------------------------------------------------- */

TEST(EdmdDriven, BadKeysAreRefusedByName)
{
  auto scene_error = [](const std::string &text) {
    return error_of([&] {
      Scene::from_text(text, "s.txt");
    });
  };
  EXPECT_EQ(scene_error("driven abc\n"), "s.txt:1: key 'driven' needs an integer, got 'abc'");
  EXPECT_EQ(scene_error("driven 0\n"),
            "s.txt:1: key 'driven' is the atom ID of the driven disk (a positive integer), got 0");
  EXPECT_EQ(scene_error("driven 4\ndriven_vx fast\n"),
            "s.txt:2: key 'driven_vx' needs a number, got 'fast'");
  EXPECT_EQ(scene_error("driven_vy 1e999\n"),
            "s.txt:1: key 'driven_vy' needs a number, got '1e999'");
  EXPECT_EQ(scene_error("driven 4\ndriven 5\n"),
            "s.txt:2: key 'driven' given twice (line 1 sets it already)");
  EXPECT_EQ(scene_error("driven 4\ndriven_vx 1\ndriven_vx 2\n"),
            "s.txt:3: key 'driven_vx' given twice (line 2 sets it already)");
  EXPECT_EQ(scene_error("driven_shell -1\n"),
            "s.txt:1: key 'driven_shell' must not be negative, got -1");
  // consistency, at the setup
  const DataFile d = bed_with_disk(12, 8, 2.5, 7.2, 4.5, 5);
  auto setup_error = [&](Scene sc) {
    return error_of([&] {
      Engine e(sc, d);
    });
  };
  Scene only_v = lid_bed_scene(0.3);
  only_v.set("driven_vx", "0.1");
  EXPECT_EQ(setup_error(only_v),
            "scene: driven_vx is set but no 'driven ID' (the driven disk's atom ID)");
  EXPECT_EQ(setup_error(driven_scene(lid_bed_scene(0.3), 999, 0.1, 0.0)),
            "driven: atom ID 999 is not in the data file");
  Scene both = with_swimmer(driven_scene(lid_bed_scene(0.3), 1000, 0.1, 0.0), 4.0, 1.0);
  EXPECT_EQ(setup_error(both),
            "scene: driven 1000: a scene has a driven disk or a swimmer, not both");
  // driven into the floor: refused when it gets there (t = 2), not before
  Scene fall;
  fall.gravity = 1.0;
  const DataFile two = disks(20.0, 20.0, {{3.0, 12.0, 1.0, 0.1, 0.0}, {12.0, 5.0, 2.0, 0.0, 0.0}});
  Engine down(driven_scene(fall, 2, 0.3, -2.0), two);
  down.run_until(1.999);
  const std::string why = error_of([&] {
    down.run_until(5.0);
  });
  EXPECT_EQ(why,
            "driven: the driven disk (atom 2, diameter 2) at y = 1 reaches the floor at y = 0 at "
            "t = 2; it has no floor or lid collisions: keep it inside the bed (driven_vy, its "
            "start height)");
  // a driven disk that starts in the floor or the lid is refused by the setup
  const DataFile low = disks(20.0, 20.0, {{3.0, 12.0, 1.0, 0.1, 0.0}, {12.0, 0.5, 2.0, 0.0, 0.0}});
  EXPECT_NE(error_of([&] {
              Engine e(driven_scene(fall, 2, 0.3, 0.0), low);
            }).find("reaches below the floor"),
            std::string::npos);
}
