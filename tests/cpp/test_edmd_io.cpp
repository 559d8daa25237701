// Input, output and bad situations of the EDMD engine: data files, scenes,
// dumps, checkpoints (a resumed run equals an uninterrupted one, bit for
// bit), every bad-input message, and the collapse watchdog.

#include "builders.h"
#include "edmd.h"
#include "edmd_test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>
#include <string>

using namespace sandswim::edmd;

using sandswim::edmd::test::error_of;
using sandswim::edmd::test::slurp;

namespace {

std::string tmp_path(const std::string &name)
{
  return std::string(SANDSWIM_BUILD_DIR) + "/edmd_test_" + name;
}

const char *GOOD_DATA = R"(LAMMPS data file for a test

3 atoms
2 atom types

0 10 xlo xhi
0 10 ylo yhi
-0.5 0.5 zlo zhi

Atoms # sphere

1 1 1.0 1.0 2.0 2.0 0.0
2 1 1.0 1.0 4.0 2.0 0.0 0 0 0
3 2 1.2 1.0 6.0 6.0 0.0

Velocities

1 0.5 0.0 0.0 0 0 0
2 -0.5 0.0 0.0
3 0.0 -1.0 0.0 0 0 0
)";

Scene bed_scene()
{
  return with_swimmer(lid_bed_scene(0.3), 6.0, 1.0);
}

DataFile bed_data()
{
  return swimmer_bed(24, 14, 6.0, 12);
}

}    // namespace

/* ---------------------------------------------------------------------- */

TEST(EdmdData, ParsesAtomsAndVelocities)
{
  const DataFile d = DataFile::parse(GOOD_DATA, "data.test");
  ASSERT_EQ(d.size(), 3u);
  EXPECT_EQ(d.id[2], 3);
  EXPECT_EQ(d.type[2], 2);
  EXPECT_DOUBLE_EQ(d.diameter[2], 1.2);
  EXPECT_DOUBLE_EQ(d.x[1], 4.0);
  EXPECT_DOUBLE_EQ(d.vx[1], -0.5);
  EXPECT_DOUBLE_EQ(d.vy[2], -1.0);
  EXPECT_TRUE(d.has_velocities);
  // written and read back: the same disks
  const std::string path = tmp_path("roundtrip.data");
  d.write(path, "round trip");
  const DataFile e = DataFile::read(path);
  EXPECT_EQ(e.x, d.x);
  EXPECT_EQ(e.vy, d.vy);
  EXPECT_EQ(e.diameter, d.diameter);
}

/* ----------------------------------------------------------------------
   one data file, one set of masses: the bed tool (beds.py) writes the
   density column 1.5 rho/d so that LAMMPS' read_data (m = density pi d^3/6,
   its sphere rule even in 2D) gives the disk mass rho pi d^2/4 (header of
   examples/bulk/data.bulk); the default mass_rule volume reads the same
------------------------------------------------------------------------- */

TEST(EdmdData, CommittedBedGivesLammpsMasses)
{
  const std::string dir = std::string(SANDSWIM_SOURCE_DIR) + "/examples/bulk/";
  const DataFile d = DataFile::read(dir + "data.bulk");
  // the swimmer disks' IDs from the bed's variables file
  long anterior = -1, posterior = -1;
  std::ifstream lmp(dir + "data.bulk.lmp");
  std::string line;
  while (std::getline(lmp, line)) {
    std::istringstream in(line);
    std::string word, name, style;
    double value = 0.0;
    if (!(in >> word >> name >> style >> value) || word != "variable") continue;
    if (name == "swimmer_anterior") anterior = static_cast<long>(value);
    if (name == "swimmer_posterior") posterior = static_cast<long>(value);
  }
  ASSERT_GT(anterior, 0);
  ASSERT_GT(posterior, 0);
  // a settled soft-disk bed overlaps by up to 3.5%: accept it as is, masses only
  Scene sc;
  EXPECT_EQ(sc.mass_rule, sandswim::DataDensity::VOLUME);
  sc.overlap_tolerance = 0.05;
  sc.wall_bottom = -1.0;
  sc.wall_bottom_set = true;
  const Engine e(sc, d);
  const std::vector<double> m = e.masses();
  const std::vector<long> ids = e.ids();
  ASSERT_EQ(m.size(), d.size());
  int swimmer_disks = 0;
  for (std::size_t i = 0; i < m.size(); ++i) {
    const bool swimmer = ids[i] == anterior || ids[i] == posterior;
    swimmer_disks += swimmer;
    // what LAMMPS' read_data computes from the same columns (4/3 pi r^3 rho)
    const double r = 0.5 * d.diameter[i];
    const double lammps = 4.0 / 3.0 * M_PI * r * r * r * d.density[i];
    EXPECT_NEAR(m[i], lammps, 1e-14 * lammps) << "atom " << ids[i];
    // and the bed tool's disk mass; the file prints 12 significant digits
    // (relative rounding <= 5e-12 per column, measured worst 3.7e-12), so
    // the round trip through the text holds to 1e-11, not to 1e-12
    const double rho = swimmer ? 0.68 : 1.0;    // area densities: swimmer disks, grains
    const double want = rho * M_PI * d.diameter[i] * d.diameter[i] / 4.0;
    EXPECT_NEAR(m[i], want, 1e-11 * want) << "atom " << ids[i];
  }
  EXPECT_EQ(swimmer_disks, 2);
  // the other rule reads the column as an area density: different masses
  sc.mass_rule = sandswim::DataDensity::AREA;
  const Engine a(sc, d);
  EXPECT_NEAR(a.masses()[0], d.density[0] * M_PI * d.diameter[0] * d.diameter[0] / 4.0, 1e-15);
}

TEST(EdmdData, ErrorsNameFileAndLine)
{
  std::string bad = GOOD_DATA;
  bad.replace(bad.find("1 1 1.0 1.0 2.0"), 15, "1 1 1.0 x.0 2.0");
  EXPECT_EQ(error_of([&] {
              DataFile::parse(bad, "data.bad");
            }),
            "data.bad:12: expected a number, got 'x.0'");
  bad = GOOD_DATA;
  bad.replace(bad.find("3 atoms"), 7, "4 atoms");
  EXPECT_NE(error_of([&] {
              DataFile::parse(bad, "data.bad");
            }).find("data.bad:10: the header says 4 atoms but the Atoms section has 3 lines"),
            std::string::npos);
  bad = GOOD_DATA;
  bad.replace(bad.find("Atoms # sphere"), 14, "Atoms # atomic");
  EXPECT_NE(error_of([&] {
              DataFile::parse(bad, "data.bad");
            }).find("need sphere"),
            std::string::npos);
  bad = GOOD_DATA;
  bad.replace(bad.find("3 2 1.2 1.0 6.0 6.0 0.0"), 23, "3 2 0.0 1.0 6.0 6.0 0.0");
  EXPECT_NE(error_of([&] {
              DataFile::parse(bad, "data.bad");
            }).find("point particles"),
            std::string::npos);
  // a file cut inside its Velocities section (issue 9: the missing atoms
  // ran at rest), or one naming an atom twice, is refused as read_data does
  bad = GOOD_DATA;
  bad.resize(bad.find("3 0.0 -1.0"));
  EXPECT_EQ(error_of([&] {
              DataFile::parse(bad, "data.cut");
            }),
            "data.cut:16: the header says 3 atoms but the Velocities section has 2 lines");
  bad = GOOD_DATA;
  bad.replace(bad.find("3 0.0 -1.0"), 1, "1");
  EXPECT_EQ(error_of([&] {
              DataFile::parse(bad, "data.twice");
            }),
            "data.twice:20: Velocities names atom ID 1 twice");
  EXPECT_NE(error_of([] {
              DataFile::read("/nonexistent/data.x");
            }).find("cannot open data file"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              DataFile::parse("title\n\n2 atoms\n", "d");
            }).find("xlo xhi"),
            std::string::npos);
}

TEST(EdmdScene, KeysAndErrors)
{
  const Scene s = Scene::from_text("gravity 1 # g\nlid on\nboundary_y wall\ntc 0.002\n", "s");
  EXPECT_EQ(s.gravity, 1.0);
  EXPECT_TRUE(s.lid);
  EXPECT_EQ(s.tc, 0.002);
  EXPECT_EQ(error_of([] {
              Scene::from_text("gravity\n", "s.txt");
            }),
            "s.txt:1: key 'gravity' has no value");
  EXPECT_EQ(error_of([] {
              Scene::from_text("\ngravty 1\n", "s.txt");
            }),
            "s.txt:2: unknown key 'gravty' (the keys are listed in docs/edmd.md)");
  EXPECT_EQ(error_of([] {
              Scene::from_text("restitution_grain 1.3\n", "s.txt");
            }),
            "s.txt:1: key 'restitution_grain': restitution_grain 1.3 must be in (0, 1]");
  EXPECT_EQ(error_of([] {
              Scene::from_text("period -2\n", "s.txt");
            }),
            "s.txt:1: key 'period' must be positive, got -2");
  EXPECT_EQ(error_of([] {
              Scene::from_text("lid maybe\n", "s.txt");
            }),
            "s.txt:1: key 'lid' needs on or off, got 'maybe'");
  // the text form reproduces the scene
  Scene t = bed_scene();
  const Scene u = Scene::from_text(t.to_text(), "again");
  EXPECT_EQ(u.to_text(), t.to_text());
}

TEST(EdmdScene, InconsistentScenesAreRejected)
{
  const DataFile d = DataFile::parse(GOOD_DATA, "data.test");
  Scene sc;
  sc.periodic_y = true;
  sc.gravity = 1.0;
  EXPECT_NE(error_of([&] {
              Engine(sc, d);
            }).find("gravity 1 needs boundary_y wall"),
            std::string::npos);
  // a restitution of 0 (which would also stop disks dead on the floor under
  // gravity): refused by the model's range (0, 1], set in the struct too
  sc = Scene();
  sc.gravity = 1.0;
  sc.restitution_wall = 0.0;
  EXPECT_NE(error_of([&] {
              Engine(sc, d);
            }).find("scene: restitution_wall 0 must be in (0, 1]"),
            std::string::npos);
  sc.restitution_wall = 0.1;
  EXPECT_NO_THROW(Engine(sc, d));
  sc = Scene();
  sc.swimmer = true;
  EXPECT_NE(error_of([&] {
              Engine(sc, d);
            }).find("needs 'anterior ID'"),
            std::string::npos);
  sc.anterior = 1;
  sc.posterior = 9;
  sc.stroke.dplus = 2.0;
  sc.stroke.period = 1.0;
  EXPECT_NE(error_of([&] {
              Engine(sc, d);
            }).find("posterior atom ID 9 is not in the data file"),
            std::string::npos);
  sc.posterior = 2;
  // the anterior (atom 1, diameter 1) matches D- = dplus / 2; the posterior does not
  EXPECT_NE(error_of([&] {
              Engine(sc, d);
            })
                .find("swimmer: posterior atom 2 has diameter 1 in the data file, but the "
                      "stroke starts at D+ = 2 (anterior D-, posterior D+)"),
            std::string::npos);
  sc.dminus_set = true;
  sc.stroke.dminus = 3.0;
  EXPECT_NE(error_of([&] {
              Engine(sc, d);
            }).find("stroke: dminus 3 must be smaller than dplus 2"),
            std::string::npos);
  // an unstable bond kick interval
  Engine e0(bed_scene(), bed_data());
  Scene sb = bed_scene();
  sb.bond_dt = 0.1;
  EXPECT_NE(error_of([&] {
              Engine(sb, bed_data());
            }).find("bond_dt 0.1 is unstable"),
            std::string::npos);
}

TEST(EdmdScene, BadStartsAreNamed)
{
  // overlapping disks: the worst pair named
  DataFile d = DataFile::parse(GOOD_DATA, "data.test");
  d.x[1] = 2.9;    // atoms 1 and 2 overlap by 0.1 of their contact distance 1
  d.x[2] = 2.5;
  d.y[2] = 3.0;    // atom 3 overlaps atom 2 by 0.021
  Scene sc;
  const std::string msg = error_of([&] {
    Engine(sc, d);
  });
  EXPECT_NE(msg.find("initial overlap: atoms 1 and 2 overlap by 0.1 of their contact distance"),
            std::string::npos)
      << msg;
  EXPECT_NE(msg.find("2 overlapping pairs"), std::string::npos) << msg;
  // ... or shrunk away on request
  sc.initial_overlap = "shrink";
  Engine shrunk(sc, d);
  EXPECT_NE(shrunk.log().find("grain diameters scaled by"), std::string::npos);
  EXPECT_LE(shrunk.check_overlaps().worst, 0.0);
  // ... or moved apart, radii kept (relax): atoms 1 and 2 (overlap 0.1)
  // end near their contact distance (FIRE overshoots a little), about their
  // midpoint 2.45 (atom 3, overlapping atom 2 by 0.021, pushes a bit too)
  sc.initial_overlap = "relax";
  Engine relaxed(sc, d);
  EXPECT_NE(relaxed.log().find("initial_overlap relax: "), std::string::npos) << relaxed.log();
  EXPECT_NE(relaxed.log().find("-> none"), std::string::npos) << relaxed.log();
  EXPECT_EQ(relaxed.log().find("grain diameters scaled"), std::string::npos) << relaxed.log();
  EXPECT_EQ(relaxed.radii(), Engine(Scene(), DataFile::parse(GOOD_DATA, "data.test")).radii());
  EXPECT_LE(relaxed.check_overlaps().worst, 0.0);
  EXPECT_GT(relaxed.check_overlaps().worst, -0.05);    // near contact, not pushed far
  {
    const std::vector<double> x = relaxed.positions();    // x0 y0 x1 y1 ...
    EXPECT_NEAR(0.5 * (x[0] + x[2]), 0.5 * (2.0 + 2.9), 0.01);
    EXPECT_GT(x[2] - x[0], 0.99);
  }
  // a packing denser than hard disks can be: relax, then a smaller shrink
  {
    DataFile jam = hex_lattice(12, 12, 0.72, 0.15, 3);
    for (double &dia : jam.diameter) dia *= 1.12;
    Scene pj = gas_scene(1.0, 1);
    pj.initial_overlap = "shrink";
    Engine shrunk_only(pj, jam);
    pj.initial_overlap = "relax";
    Engine both(pj, jam);
    EXPECT_NE(both.log().find("the shrink takes it"), std::string::npos) << both.log();
    EXPECT_LE(both.check_overlaps().worst, 0.0);
    EXPECT_GT(both.radii()[0], shrunk_only.radii()[0]);    // less shrunk
  }
  // outside the box, below the floor
  d = DataFile::parse(GOOD_DATA, "data.test");
  d.x[0] = 11.0;
  EXPECT_NE(error_of([&] {
              Engine(Scene(), d);
            }).find("atom 1 at x = 11 is outside the periodic box [0, 10)"),
            std::string::npos);
  d = DataFile::parse(GOOD_DATA, "data.test");
  d.y[0] = 0.2;
  EXPECT_NE(error_of([&] {
              Engine(Scene(), d);
            }).find("atom 1 at y = 0.2 with radius 0.5 reaches below the floor at y = 0"),
            std::string::npos);
  // at rest on the floor under gravity: refused, named, with the way out
  d = DataFile::parse(GOOD_DATA, "data.test");
  d.y[0] = 0.5;
  Scene sg;
  sg.gravity = 1.0;
  EXPECT_NE(error_of([&] {
              Engine(sg, d);
            })
                .find("atom 1 at y = 0.5 with radius 0.5 rests on the floor at y = 0 with "
                      "vertical velocity 0 under gravity"),
            std::string::npos);
  EXPECT_NO_THROW(Engine(Scene(), d));    // without gravity it just sits there
  {
    // a swimmer disk resting on the floor is refused alike
    BedSpec b;
    b.columns = 20;
    b.layers = 6;
    b.swimmer = true;
    b.dplus = 4.0;
    b.swimmer_y = 2.0;    // the posterior (D+ = 4) touches the floor
    Scene sw = with_swimmer(sg, 4.0, 1.0);
    EXPECT_NE(error_of([&] {
                Engine(sw, lattice_bed(b));
              }).find("atom 2 at y = 2 with radius 2 rests on the floor at y = 0"),
              std::string::npos);
  }
  d.vy[0] = 1e-3;    // rising: it bounces, every 2 vy / g
  Engine bouncing(sg, d);
  bouncing.run_until(0.5);
  EXPECT_GE(bouncing.counters().wall, 200u);
  // from a round-off overlap deeper than its rise (vy^2 < 2 g |h0|): it
  // bounces every 2 vy / g too, and does not stay stuck at t = 0
  d.y[0] = 0.5 - 1e-13;
  d.vy[0] = 1e-7;
  Engine deep(sg, d);
  deep.run_until(1e-5);
  EXPECT_GE(deep.counters().wall, 40u);
  EXPECT_LT(deep.counters().events, 1000u);
  // a lid set below the top disk
  Scene sl;
  sl.lid = true;
  sl.lid_height_set = true;
  sl.lid_height = 6.2;
  EXPECT_NE(error_of([&] {
              Engine(sl, DataFile::parse(GOOD_DATA, "data.test"));
            }).find("atom 3 at y = 6 with radius 0.6 reaches above the lid at y = 6.2"),
            std::string::npos);
}

/* ----------------------------------------------------------------------
   dumps in LAMMPS text form
------------------------------------------------------------------------- */

TEST(EdmdOutput, DumpHasLammpsItems)
{
  Engine e(Scene(), DataFile::parse(GOOD_DATA, "data.test"));
  e.run_until(0.5);
  const std::string path = tmp_path("dump.txt");
  e.write_dump(path, false);
  const std::string t = slurp(path);
  EXPECT_EQ(t.rfind("ITEM: TIME\n0.5\nITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n3\n"
                    "ITEM: BOX BOUNDS pp ff pp\n0 10\n0 10\n-0.5 0.5\n"
                    "ITEM: ATOMS id type radius x y z vx vy vz\n",
                    0),
            0u)
      << t;
  // atoms 1 and 2 approach at relative speed 1 from gap 1: not met yet
  EXPECT_NE(t.find("\n1 1 0.5 2.25 2 0 0.5 0 0\n"), std::string::npos) << t;
  // they meet at t = 1 and rebound with the paper's grain restitution 0.7
  // (equal masses: each leaves at 0.7 x 0.5 = 0.35)
  e.run_until(1.5);
  e.write_dump(path, true);
  const std::string t2 = slurp(path);
  EXPECT_NE(t2.find("ITEM: TIME\n1.5\nITEM: TIMESTEP\n1\n"), std::string::npos) << t2;
  EXPECT_NE(t2.find("\n1 1 0.5 2.325 2 0 -0.35 0 0\n"), std::string::npos) << t2;
  // masses by the default mass_rule volume: density 1, d = 1 gives m = pi/6
  EXPECT_NEAR(e.energy().dissipated, 0.5 * (M_PI / 6.0 / 2.0) * (1.0 - 0.49) * 1.0, 1e-15);
  EXPECT_EQ(e.counters().collisions, 1u);
  EXPECT_NE(t.find("\n3 2 0.6 6 5.5 0 0 -1 0\n"), std::string::npos) << t;
}

/* ----------------------------------------------------------------------
   checkpoint and resume: bit for bit, with every feature on
------------------------------------------------------------------------- */

TEST(EdmdCheckpoint, ResumedRunEqualsUninterrupted)
{
  const double t_half = 2.6, t_end = 5.3;
  Engine straight(bed_scene(), bed_data());
  straight.run_until(t_end);

  Engine first(bed_scene(), bed_data());
  first.run_until(t_half);
  const std::string path = tmp_path("checkpoint.bin");
  first.save_checkpoint(path);
  Engine resumed = Engine::load_checkpoint(path);
  EXPECT_EQ(resumed.time(), first.time());
  resumed.run_until(t_end);

  EXPECT_GT(straight.counters().events, 100000u);
  EXPECT_EQ(resumed.counters().events, straight.counters().events);
  EXPECT_EQ(resumed.positions(), straight.positions());
  EXPECT_EQ(resumed.velocities(), straight.velocities());
  EXPECT_EQ(resumed.radii(), straight.radii());
  EXPECT_EQ(resumed.energy().residual, straight.energy().residual);
  EXPECT_EQ(resumed.lid_height(), straight.lid_height());
  ASSERT_EQ(resumed.strokes().size(), straight.strokes().size());
  ASSERT_GE(straight.strokes().size(), 1u);
  EXPECT_EQ(resumed.strokes().back().work(), straight.strokes().back().work());
  EXPECT_EQ(resumed.strokes().back().dx, straight.strokes().back().dx);
  // a file that is not a checkpoint
  const std::string junk = tmp_path("junk.bin");
  std::ofstream(junk) << "hello";
  EXPECT_NE(error_of([&] {
              Engine::load_checkpoint(junk);
            }).find("truncated or unreadable"),
            std::string::npos);

  // an unknown version is refused by name
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const std::string v6 = "sandswim-edmd-checkpoint v6";
  const std::size_t at = bytes.find(v6);
  ASSERT_EQ(at, 8u);    // after its 8-byte length
  bytes[at + v6.size() - 1] = '1';
  const std::string v1path = tmp_path("checkpoint_v1.bin");
  std::ofstream(v1path, std::ios::binary) << bytes;
  EXPECT_NE(error_of([&] {
              Engine::load_checkpoint(v1path);
            })
                .find("has format 'sandswim-edmd-checkpoint v1'; this build reads "
                      "'sandswim-edmd-checkpoint v6', v5, v4, v3 and v2 only"),
            std::string::npos);
}

/* ----------------------------------------------------------------------
   a corrupted or truncated checkpoint is refused with a message, never
   loaded (issue 9: one-byte corruptions crashed, hung or loaded): a
   byte changed at 200 seeded offsets, and cuts at 20, is an InputError
------------------------------------------------------------------------- */

TEST(EdmdCheckpoint, CorruptedCheckpointsAreRefused)
{
  Engine e(with_swimmer(lid_bed_scene(0.3), 4.0, 1.0), swimmer_bed(12, 6, 4.0, 3));
  e.run_until(2.5);
  const std::string path = tmp_path("fuzz.bin");
  e.save_checkpoint(path);
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  ASSERT_GT(bytes.size(), 1000u);
  EXPECT_NO_THROW(Engine::load_checkpoint(path));
  std::mt19937_64 rng(20261215);
  const std::string bad = tmp_path("fuzz_bad.bin");
  int refused = 0;
  for (int k = 0; k < 220; ++k) {
    std::string b = bytes;
    const std::size_t at = rng() % b.size();
    if (k < 200)
      b[at] = static_cast<char>(b[at] ^ static_cast<char>(1 + rng() % 255));    // a changed byte
    else
      b.resize(at);    // a cut
    std::ofstream(bad, std::ios::binary | std::ios::trunc) << b;
    const std::string msg = error_of([&] {
      Engine::load_checkpoint(bad);
    });
    EXPECT_FALSE(msg.empty()) << (k < 200 ? "byte " : "cut at ") << at << " loaded";
    if (!msg.empty()) ++refused;
  }
  EXPECT_EQ(refused, 220);
}

/* ----------------------------------------------------------------------
   checkpoints of the layouts before the stroke ledger (v3, and v2: v3
   without the global watchdog's fields at the end) load and resume the
   uninterrupted run, strokes included.  tests/cpp/data/edmd_v3 holds a v3
   checkpoint the previous build wrote at t = 5 (one stroke done) from
   scene.edmd and bed.data there
------------------------------------------------------------------------- */

TEST(EdmdCheckpoint, LegacyV3AndV2Resume)
{
  const std::string dir = std::string(SANDSWIM_SOURCE_DIR) + "/tests/cpp/data/edmd_v3";
  const double t_end = 9.5;    // two strokes of 4 T = 4
  Engine straight = Engine::from_scene_file(dir + "/scene.edmd");
  straight.run_until(t_end);
  ASSERT_EQ(straight.strokes().size(), 2u);

  std::string bytes;
  {
    std::ifstream in(dir + "/checkpoint_v3.bin", std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  const std::string v3 = "sandswim-edmd-checkpoint v3";
  const std::size_t at = bytes.find(v3);
  ASSERT_EQ(at, 8u);
  const std::size_t tail = 8 + 8 + 8 + 8 + 4 + 256 * 4;    // the v3 watchdog fields
  std::string v2 = bytes.substr(0, bytes.size() - tail);
  v2[at + v3.size() - 1] = '2';
  const std::string v2path = tmp_path("checkpoint_v2.bin");
  std::ofstream(v2path, std::ios::binary) << v2;

  for (const std::string &file : {dir + "/checkpoint_v3.bin", v2path}) {
    Engine old = Engine::load_checkpoint(file);
    EXPECT_EQ(old.time(), 5.0) << file;
    EXPECT_EQ(old.swimmer().strokes, 1) << file;
    old.run_until(t_end);
    EXPECT_EQ(old.positions(), straight.positions()) << file;
    EXPECT_EQ(old.counters().events, straight.counters().events) << file;
    ASSERT_EQ(old.strokes().size(), 2u) << file;
    for (std::size_t k = 0; k < 2; ++k) {
      const sandswim::StrokeRecord &a = old.strokes()[k], &b = straight.strokes()[k];
      EXPECT_EQ(a.stroke, b.stroke);
      EXPECT_EQ(a.time, b.time);
      EXPECT_EQ(a.dx, b.dx) << file << " stroke " << k + 1;
      EXPECT_EQ(a.work(), b.work()) << file << " stroke " << k + 1;
      EXPECT_EQ(a.work_actuator, b.work_actuator) << file << " stroke " << k + 1;
    }
    // the ledger's totals: the closed strokes' rows plus the open stroke's
    for (int disk = 0; disk < 2; ++disk)
      for (int ph = 0; ph < 4; ++ph)
        EXPECT_NEAR(old.swimmer().work_phase[disk][ph], straight.swimmer().work_phase[disk][ph],
                    1e-12 * (1.0 + std::fabs(straight.swimmer().work_phase[disk][ph])));
  }
}

/* ----------------------------------------------------------------------
   the collapse watchdog: an inelastic bed without TC collapses; the
   engine stops with a message naming a particle and the time
------------------------------------------------------------------------- */

TEST(EdmdWatchdog, InelasticCollapseWithoutTcStops)
{
  const BedSpec b = sandswim::edmd::test::inelastic_bed();
  Scene sc = sandswim::edmd::test::inelastic_scene();
  Engine e(sc, lattice_bed(b));
  std::string msg;
  try {
    e.run_until(200.0);
  } catch (const WatchdogError &err) {
    msg = err.what();
  }
  EXPECT_NE(msg.find("collapse watchdog: atom "), std::string::npos) << msg;
  EXPECT_NE(msg.find("events within 1e-06 time units, at t = "), std::string::npos) << msg;
  EXPECT_NE(msg.find("TC model is off"), std::string::npos) << msg;
  // with the TC model on, the same bed settles without a watchdog stop
  sc.tc = 1e-3;
  Engine f(sc, lattice_bed(b));
  EXPECT_NO_THROW(f.run_until(5.0));
  EXPECT_GT(f.counters().tc_elastic, 0u);
}

/* ----------------------------------------------------------------------
   the global runaway watchdog: a squeezing scene (a swimmer inflating its
   disks in a bed of inelastic grains without TC under a lid 1e6 times
   heavier than a grain row) collapses onto the floor at t ~ 0.43.  The
   per-disk watchdog stops it; with the per-disk watchdog out of reach the
   global one must, within one block of events: the engine never hangs
------------------------------------------------------------------------- */

namespace {

Scene squeeze_scene()
{
  Scene sc = with_swimmer(lid_bed_scene(0.2), 4.0, 0.5);
  sc.lid_density = 1e6;
  sc.restitution_grain = 0.5;
  sc.restitution_wall = 0.5;
  sc.tc = 0.0;
  return sc;
}

DataFile squeeze_bed()
{
  return swimmer_bed(20, 8, 4.0, 3);
}

// a healthy bed settling under the lid, with a bound of 1.2 on the rate
// relative to the running average: its rising event rate trips the bound
Scene rate_jump_scene()
{
  Scene sc = squeeze_scene();
  sc.tc = 1e-3;
  sc.watchdog_block = 1000;
  sc.watchdog_rate = 1.2;
  return sc;
}

std::string watchdog_stop(Engine &e, double t)
{
  try {
    e.run_until(t);
  } catch (const WatchdogError &err) {
    return err.what();
  }
  return "";
}

}    // namespace

TEST(EdmdWatchdog, SqueezeStopsWithPerDiskWatchdog)
{
  Engine e(squeeze_scene(), squeeze_bed());
  const std::string msg = watchdog_stop(e, 50.0);
  EXPECT_NE(msg.find("collapse watchdog: atom "), std::string::npos) << msg;
  EXPECT_LT(e.time(), 1.0);
}

TEST(EdmdWatchdog, GlobalWatchdogStopsAStall)
{
  Scene sc = squeeze_scene();
  sc.watchdog_events = 1000000000;    // the per-disk watchdog out of reach
  Engine e(sc, squeeze_bed());
  const std::string msg = watchdog_stop(e, 50.0);
  EXPECT_EQ(msg.rfind("runaway watchdog: 100000 events from t = ", 0), 0u) << msg;
  EXPECT_NE(msg.find("the time advanced by only "), std::string::npos) << msg;
  // names the disk that had the events, where it is, and the time
  EXPECT_NE(msg.find("Of the last 256 events, atom "), std::string::npos) << msg;
  EXPECT_NE(msg.find("(grain, at x = "), std::string::npos) << msg;
  EXPECT_NE(msg.find(" to t = 0.43"), std::string::npos) << msg;
  // stopped within two blocks of the automatic size (1e5 events here)
  EXPECT_LE(e.counters().events, 200000u);
}

TEST(EdmdWatchdog, GlobalWatchdogStopsARateJump)
{
  Scene sc = rate_jump_scene();
  Engine e(sc, squeeze_bed());
  const std::string msg = watchdog_stop(e, 20.0);
  EXPECT_EQ(msg.rfind("runaway watchdog: 1000 events from t = ", 0), 0u) << msg;
  EXPECT_NE(msg.find("times the running average"), std::string::npos) << msg;
  EXPECT_NE(msg.find("(watchdog_rate 1.2)"), std::string::npos) << msg;
  // with the default bound the same bed runs on
  sc.watchdog_rate = 1e4;
  Engine f(sc, squeeze_bed());
  EXPECT_EQ(watchdog_stop(f, 5.0), "");
}

/* ----------------------------------------------------------------------
   a resumed run's global watchdog trips exactly where the uninterrupted
   run's does: its running average travels in the checkpoint (v3)
------------------------------------------------------------------------- */

TEST(EdmdWatchdog, GlobalWatchdogResumesFromACheckpoint)
{
  const Scene sc = rate_jump_scene();
  Engine a(sc, squeeze_bed());
  const std::string trip = watchdog_stop(a, 20.0);
  ASSERT_EQ(trip.rfind("runaway watchdog: 1000 events from t = ", 0), 0u) << trip;
  const uint64_t events = a.counters().events;
  ASSERT_GE(events, 4000u);    // blocks of history before the trip

  // the same run, checkpointed after half of those events and resumed
  Engine b(sc, squeeze_bed());
  while (b.counters().events < events / 2) b.run_until(b.time() + 1e-3);
  const std::string path = ::testing::TempDir() + "edmd_watchdog_resume.chk";
  b.save_checkpoint(path);
  Engine c = Engine::load_checkpoint(path);
  EXPECT_EQ(watchdog_stop(c, 20.0), trip);
  EXPECT_EQ(c.counters().events, events);
  std::remove(path.c_str());
}
