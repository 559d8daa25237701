// The event-driven engine follows the model's rules (src/model/), one test
// per item of issue 8's drift list: the swimming direction is taken when
// the stroke clock starts, phases are numbered 1..4 (0 before the start),
// a start before the setup is refused, every restitution is in (0, 1], a
// key twice in one scene file is refused, bed_info supplies the bed's
// numbers, the FIXED mass rule is the model's, and a resumed run writes the
// stroke file of the uninterrupted one (marker aside) after a torn line and
// rows written past the checkpoint.

#include "builders.h"
#include "edmd.h"
#include "edmd_test_support.h"
#include "outputs.h"
#include "stroke.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/wait.h>

using namespace sandswim;
using namespace sandswim::edmd;

using sandswim::edmd::test::error_of;
using sandswim::edmd::test::slurp;

namespace {

std::string tmp_path(const std::string &name)
{
  return std::string(SANDSWIM_BUILD_DIR) + "/edmd_rules_" + name;
}

Scene lone_scene(double dplus, double period)
{
  Scene sc = with_swimmer(Scene(), dplus, period);
  sc.periodic_y = true;
  return sc;
}

// unwrapped positions of the anterior (0) and posterior (1)
std::array<double, 4> swimmer_xy(const Engine &e)
{
  const std::vector<double> u = e.unwrapped();
  return {u[0], u[1], u[2], u[3]};
}

}    // namespace

/* ----------------------------------------------------------------------
   the direction (posterior -> anterior) and the first midpoint are the
   swimmer's at the clock's start, not at t = 0: a swimmer spinning before
   a start at t = 2 (about 1 rad by then) projects its first stroke's
   midpoint displacement onto its axis at t = 2.  Tolerance 1e-12 relative:
   the same positions, differenced the same way up to the order of sums
------------------------------------------------------------------------- */

TEST(EdmdModelRules, DirectionTakenWhenTheClockStarts)
{
  const double dplus = 4.0, period = 1.0, start = 2.0;
  DataFile d = lone_swimmer(dplus, 20.0);
  const StrokeParams p = StrokeParams::paper(dplus, period);
  const double ma = disk_mass(0.68, p.dminus, 2), mp = disk_mass(0.68, p.dplus, 2);
  d.vy = {2.0, -2.0 * ma / mp};    // no net momentum: the pair spins
  Scene sc = lone_scene(dplus, period);
  sc.swimmer_mass = SwimmerMass::FIXED;
  sc.start = start;
  Engine e(sc, d);
  e.run_until(start);    // the clock's first event at t = start included
  EXPECT_EQ(e.swimmer().phase, 1);
  const auto s0 = swimmer_xy(e);
  e.run_until(start + p.stroke_time());    // the first stroke closes here
  ASSERT_EQ(e.strokes().size(), 1u);
  const auto s1 = swimmer_xy(e);
  const double ax = s0[0] - s0[2], ay = s0[1] - s0[3], len = std::hypot(ax, ay);
  const double angle = std::atan2(ay, ax);
  EXPECT_GT(std::fabs(angle), 0.5) << "the swimmer should have turned before its start";
  const double mx = 0.5 * (s1[0] + s1[2]) - 0.5 * (s0[0] + s0[2]);
  const double my = 0.5 * (s1[1] + s1[3]) - 0.5 * (s0[1] + s0[3]);
  const double dx_start = (mx * ax + my * ay) / len;    // onto the axis at the start
  const double dx_zero = mx;                            // onto the axis at t = 0 (+x)
  const double dx = e.strokes()[0].dx;
  EXPECT_NEAR(dx, dx_start, 1e-12 * std::hypot(mx, my));
  EXPECT_GT(std::fabs(dx_start - dx_zero), 1e-3 * std::hypot(mx, my));
  EXPECT_EQ(e.strokes()[0].time, start + p.stroke_time());    // simulation time
}

/* ----------------------------------------------------------------------
   phase numbers (outputs.h): 0 before the clock starts, then 1..4 = A..D
------------------------------------------------------------------------- */

TEST(EdmdModelRules, PhaseNumbersZeroThenOneToFour)
{
  Scene sc = lone_scene(4.0, 1.0);
  sc.start = 1.5;
  Engine e(sc, lone_swimmer(4.0, 20.0));
  e.run_until(1.0);
  EXPECT_EQ(e.swimmer().phase, PHASE_BEFORE_START);
  EXPECT_EQ(e.swimmer().phase, 0);
  const int want[] = {1, 2, 3, 4, 1};
  for (int k = 0; k < 5; ++k) {
    e.run_until(1.5 + k + 0.5);
    EXPECT_EQ(e.swimmer().phase, want[k]) << "at t = " << e.time();
  }
  EXPECT_EQ(e.swimmer().strokes, 1);
}

/* ----------------------------------------------------------------------
   the start rule (stroke.h): not before the setup's time 0, with the
   model's message; the alias swimmer_start names the same key
------------------------------------------------------------------------- */

TEST(EdmdModelRules, StartBeforeTheSetupIsRefused)
{
  for (const char *key : {"start", "swimmer_start"}) {
    Scene sc = lone_scene(4.0, 1.0);
    sc.set(key, "-1");
    EXPECT_EQ(sc.start, -1.0);
    EXPECT_EQ(error_of([&] {
                Engine(sc, lone_swimmer(4.0, 20.0));
              }),
              "swimmer: start -1 is before the current time 0: the stroke clock cannot start in "
              "the past");
  }
  Scene sc = lone_scene(4.0, 1.0);
  sc.start = 0.0;
  EXPECT_NO_THROW(Engine(sc, lone_swimmer(4.0, 20.0)));
}

/* ----------------------------------------------------------------------
   every restitution in (0, 1] (contact.h): 0 is refused, by the key as given
------------------------------------------------------------------------- */

TEST(EdmdModelRules, RestitutionZeroIsRefused)
{
  for (const char *key : {"restitution_grain", "restitution_swimmer", "restitution_wall",
                          "lid_restitution", "restitution_lid"}) {
    const std::string k = key;
    EXPECT_EQ(error_of([&] {
                Scene::from_text(k + " 0\n", "s.edmd");
              }),
              "s.edmd:1: key '" + k + "': " + k + " 0 must be in (0, 1]");
    EXPECT_EQ(error_of([&] {
                Scene::from_text(k + " 1.0000001\n", "s.edmd");
              }),
              "s.edmd:1: key '" + k + "': " + k + " 1.0000001 must be in (0, 1]");
    EXPECT_EQ(error_of([&] {
                Scene::from_text(k + " 1\n", "s.edmd");
              }),
              "");
  }
  Scene sc = Scene::from_text("restitution_lid 0.5\n", "s.edmd");
  EXPECT_EQ(sc.lid_restitution, 0.5);
  // set in the struct directly: refused by the engine's scene check
  sc.restitution_swimmer = 0.0;
  EXPECT_EQ(error_of([&] {
              Engine(sc, lone_swimmer(4.0, 20.0));
            }),
            "scene: restitution_swimmer 0 must be in (0, 1]");
}

/* ----------------------------------------------------------------------
   a key twice in one scene file is refused (an alias counts as its key);
   --set and Python override a file's value deliberately
------------------------------------------------------------------------- */

TEST(EdmdModelRules, DuplicateKeyIsRefused)
{
  EXPECT_EQ(error_of([] {
              Scene::from_text("dplus 4\nperiod 1\n\ndplus 5\n", "s.edmd");
            }),
            "s.edmd:4: key 'dplus' given twice (line 1 sets it already)");
  EXPECT_EQ(error_of([] {
              Scene::from_text("start 1   # the clock\nswimmer_start 2\n", "s.edmd");
            }),
            "s.edmd:2: key 'swimmer_start' given twice (line 1 sets it already as 'start')");
  Scene sc = Scene::from_text("dplus 4\n", "s.edmd");
  sc.set("dplus", "5");    // an override, as --set does
  EXPECT_EQ(sc.stroke.dplus, 5.0);
  // the canonical names round-trip through to_text (what checkpoints store)
  sc.set("restitution_lid", "0.25");
  sc.set("swimmer_start", "3");
  const std::string text = sc.to_text();
  EXPECT_NE(text.find("\nlid_restitution 0.25\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\nstart 3\n"), std::string::npos) << text;
  EXPECT_EQ(text.find("swimmer_start"), std::string::npos) << text;
  EXPECT_EQ(Scene::from_text(text, "round trip").lid_restitution, 0.25);
}

/* ----------------------------------------------------------------------
   bed_info: the bed tool's data.X.lmp gives lid_height, lid_density,
   anterior, posterior and dplus unless the scene sets them; resolved
   relative to the scene file; a missing file or a bad line names file:line
------------------------------------------------------------------------- */

TEST(EdmdModelRules, BedInfoIsRead)
{
  const std::string lmp = slurp(std::string(SANDSWIM_SOURCE_DIR) + "/examples/bulk/data.bulk.lmp");
  ASSERT_FALSE(lmp.empty());
  const std::string dir = tmp_path("bedinfo");
  std::system(("mkdir -p '" + dir + "'").c_str());
  std::ofstream(dir + "/data.bulk.lmp") << lmp;
  std::ofstream(dir + "/scene.edmd") << "bed_info data.bulk.lmp\nlid on\nperiod 12\n";
  Scene sc = Scene::from_file(dir + "/scene.edmd");
  sc.apply_bed_info();
  EXPECT_EQ(sc.lid_height, 21.952362228611122);
  EXPECT_TRUE(sc.lid_height_set);
  EXPECT_EQ(sc.lid_density, 100.0);
  EXPECT_EQ(sc.anterior, 1109);
  EXPECT_EQ(sc.posterior, 1110);
  EXPECT_EQ(sc.stroke.dplus, 6.0);
  // what the scene sets wins, wherever it stands in the file
  std::ofstream(dir + "/scene.edmd") << "bed_info data.bulk.lmp\ndplus 4\nlid_density 50\n";
  sc = Scene::from_file(dir + "/scene.edmd");
  sc.apply_bed_info();
  EXPECT_EQ(sc.stroke.dplus, 4.0);
  EXPECT_EQ(sc.lid_density, 50.0);
  EXPECT_EQ(sc.anterior, 1109);
  // the engine applies it: a lone swimmer whose IDs and D+ come from the file
  std::ofstream(dir + "/lone.lmp") << "# a bed\nvariable swimmer_anterior equal 1.0\n"
                                      "variable swimmer_posterior equal 2\n"
                                      "variable bed_preset string medium\n"
                                      "variable swimmer_dplus equal 4.0\n";
  std::ofstream(dir + "/lone.edmd") << "bed_info lone.lmp\nswimmer on\nperiod 1\n"
                                       "boundary_y periodic\n";
  {
    Engine e(Scene::from_file(dir + "/lone.edmd"), lone_swimmer(4.0, 20.0));
    EXPECT_EQ(e.stroke_params().dplus, 4.0);
    EXPECT_EQ(e.scene().anterior, 1);
    EXPECT_EQ(e.scene().posterior, 2);
  }
  // a missing file: the scene's file:line
  std::ofstream(dir + "/scene.edmd") << "swimmer on\nbed_info nowhere.lmp\n";
  sc = Scene::from_file(dir + "/scene.edmd");
  EXPECT_EQ(error_of([&] {
              sc.apply_bed_info();
            }),
            dir + "/scene.edmd:2: bed_info: cannot open bed info file '" + dir + "/nowhere.lmp'");
  // bad lines: the info file's file:line
  std::ofstream(dir + "/scene.edmd") << "bed_info bad.lmp\n";
  const std::pair<std::string, std::string> bad[] = {
      {"# ok\nvariable bed_lid_height equal high\n",
       ":2: variable bed_lid_height needs a number, got 'high'"},
      {"variable swimmer_anterior equal 3.5\n",
       ":1: variable swimmer_anterior is an atom ID, got '3.5'"},
      {"\nvariable x index 1\n", ":2: variable x: style 'index' is not equal or string"},
      {"set x 1\n", ":1: expected 'variable NAME equal VALUE' or 'variable NAME string VALUE'"},
      {"variable bed_lid_density equal -1\n",
       ":1: variable bed_lid_density: key 'lid_density' must be positive, got -1"}};
  for (const auto &b : bad) {
    std::ofstream(dir + "/bad.lmp") << b.first;
    sc = Scene::from_file(dir + "/scene.edmd");
    const std::string msg = error_of([&] {
      sc.apply_bed_info();
    });
    EXPECT_EQ(msg.rfind(dir + "/bad.lmp" + b.second, 0), 0u) << msg;
  }
}

/* ----------------------------------------------------------------------
   swimmer_mass fixed is the model's rule (stroke.h): the swimmer density
   times the disk area at the start shape, not the data file's mass; the
   grains' masses follow the data file's density rule
------------------------------------------------------------------------- */

TEST(EdmdModelRules, FixedMassIsTheModelsRule)
{
  DataFile d = lone_swimmer(4.0, 20.0);
  d.density = {5.0, 7.0};    // not the swimmer's density: the file's masses are ignored
  d.id.push_back(3);
  d.type.push_back(1);
  d.diameter.push_back(1.0);
  d.density.push_back(2.0);
  d.x.push_back(10.0);
  d.y.push_back(10.0);
  d.vx.push_back(0.0);
  d.vy.push_back(0.0);
  const StrokeParams p = StrokeParams::paper(4.0, 1.0);
  for (DataDensity rule : {DataDensity::VOLUME, DataDensity::AREA}) {
    Scene sc = lone_scene(4.0, 1.0);
    sc.swimmer_mass = SwimmerMass::FIXED;
    sc.mass_rule = rule;
    Engine e(sc, d);
    e.run_until(2.5);    // phase C: the anterior at D+, the posterior at D-
    const std::vector<double> m = e.masses();
    EXPECT_EQ(m[0], swimmer_disk_mass(SwimmerMass::FIXED, 0.68, p, 0, 99.0, 2));
    EXPECT_EQ(m[0], disk_mass(0.68, p.dminus, 2));
    EXPECT_EQ(m[1], disk_mass(0.68, p.dplus, 2));
    EXPECT_EQ(m[2], data_file_mass(rule, 2.0, 1.0));
  }
}

/* ----------------------------------------------------------------------
   a run killed after its checkpoint (it went on, wrote a later row, and
   died inside the next one) and resumed writes the uninterrupted run's
   stroke file, byte for byte, but for the "# restart after stroke K" line
------------------------------------------------------------------------- */

TEST(EdmdModelRules, ResumedStrokeFileEqualsUninterrupted)
{
  const DataFile bed = swimmer_bed(16, 8, 4.0, 5);
  Scene sc = with_swimmer(lid_bed_scene(0.3), 4.0, 1.0);
  const std::string straight_file = tmp_path("straight_strokes.txt");
  const std::string resumed_file = tmp_path("resumed_strokes.txt");
  const std::string ck = tmp_path("strokes_checkpoint.bin");
  sc.strokes_file = straight_file;
  {
    Engine straight(sc, bed);
    straight.run(13.0);    // strokes end at 4, 8, 12
    straight.finish();
    ASSERT_EQ(straight.strokes().size(), 3u);
  }
  sc.strokes_file = resumed_file;
  {
    Engine first(sc, bed);
    first.run(6.0);
    first.save_checkpoint(ck);
    first.run(4.0);    // t = 10: the row of stroke 2 is written after the checkpoint
    first.finish();
  }
  {
    std::ofstream torn(resumed_file, std::ios::app);
    torn << "3 12 0.0123";    // killed inside the next row
  }
  const std::string killed = slurp(resumed_file);
  ASSERT_NE(killed.find("\n2 8 "), std::string::npos) << killed;
  {
    Engine resumed = Engine::load_checkpoint(ck);
    EXPECT_EQ(resumed.time(), 6.0);
    resumed.run(7.0);
    resumed.finish();
  }
  const std::string a = slurp(straight_file);
  std::string b = slurp(resumed_file);
  const std::string marker = stroke_file_restart_marker(1);
  const std::size_t at = b.find(marker);
  ASSERT_NE(at, std::string::npos) << b;
  EXPECT_EQ(b.find("# restart", at + 1), std::string::npos) << "one marker only";
  b.erase(at, marker.size());
  EXPECT_EQ(a, b);
  // no stroke is on record twice
  int rows = 0;
  std::istringstream in(b);
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] != '#') ++rows;
  EXPECT_EQ(rows, 3);
}

/* ----------------------------------------------------------------------
   the same kill for the dump and thermo files: the resumed run cuts the
   frames and rows written after the checkpoint and the torn ones, so both
   files are byte for byte the uninterrupted run's (issue 9: they repeated)
------------------------------------------------------------------------- */

TEST(EdmdModelRules, ResumedDumpAndThermoEqualUninterrupted)
{
  const DataFile bed = swimmer_bed(16, 8, 4.0, 5);
  Scene sc = with_swimmer(lid_bed_scene(0.3), 4.0, 1.0);
  sc.dump_every = 1.0;
  sc.thermo_every = 0.5;
  auto outputs = [&](const std::string &tag) {
    sc.dump_file = tmp_path(tag + "_dump.txt");
    sc.thermo_file = tmp_path(tag + "_thermo.txt");
  };
  outputs("straight");
  {
    Engine straight(sc, bed);
    straight.run(13.0);
  }
  outputs("killed");
  const std::string ck = tmp_path("outputs_checkpoint.bin");
  {
    Engine first(sc, bed);
    first.run(6.0);
    first.save_checkpoint(ck);
    first.run(4.0);    // frames 7..10 and rows to t = 10 after the checkpoint
  }
  std::ofstream(sc.dump_file, std::ios::app) << "ITEM: TIME\n11\nITEM: TIMESTEP\n1";
  std::ofstream(sc.thermo_file, std::ios::app) << "10.5 123";
  ASSERT_NE(slurp(sc.thermo_file).find("\n10 "), std::string::npos);
  {
    Engine resumed = Engine::load_checkpoint(ck);
    resumed.run(7.0);
  }
  const std::string dump_a = slurp(tmp_path("straight_dump.txt"));
  const std::string dump_b = slurp(tmp_path("killed_dump.txt"));
  EXPECT_GT(dump_a.size(), 1000u);
  EXPECT_TRUE(dump_a == dump_b) << dump_a.size() << " vs " << dump_b.size() << " bytes";
  std::size_t frames = 0;
  for (std::size_t at = dump_b.find("ITEM: TIME\n"); at != std::string::npos;
       at = dump_b.find("ITEM: TIME\n", at + 1))
    ++frames;
  EXPECT_EQ(frames, 13u);
  const std::string thermo_a = slurp(tmp_path("straight_thermo.txt"));
  EXPECT_TRUE(thermo_a == slurp(tmp_path("killed_thermo.txt")));
  EXPECT_EQ(std::count(thermo_a.begin(), thermo_a.end(), '\n'), 1 + 26);    // header + rows
}

/* ----------------------------------------------------------------------
   an output that cannot be written is an IOError naming the file
   (/dev/full: every write fails with ENOSPC once flushed)
------------------------------------------------------------------------- */

TEST(EdmdModelRules, FullDiskIsAnErrorNamingTheFile)
{
  std::FILE *probe = std::fopen("/dev/full", "w");
  if (!probe) GTEST_SKIP() << "no /dev/full";
  std::fclose(probe);
  Scene sc = lone_scene(4.0, 1.0);
  sc.strokes_file = "/dev/full";
  std::string msg;
  try {
    Engine e(sc, lone_swimmer(4.0, 20.0));
  } catch (const IOError &err) {
    msg = err.what();
  }
  EXPECT_EQ(msg.rfind("cannot write stroke file /dev/full: ", 0), 0u) << msg;
  sc = lone_scene(4.0, 1.0);
  sc.thermo_every = 1.0;
  sc.thermo_file = "/dev/full";
  msg.clear();
  try {
    Engine e(sc, lone_swimmer(4.0, 20.0));
    e.run(2.0);
  } catch (const IOError &err) {
    msg = err.what();
  }
  EXPECT_EQ(msg.rfind("cannot write thermo file '/dev/full': ", 0), 0u) << msg;
}

/* ----------------------------------------------------------------------
   the CLI: --run-time inf and nan refused like the scene key; --help does
   say that --set and a scene file must agree with --resume's checkpoint; a write error exits 1
------------------------------------------------------------------------- */

TEST(EdmdModelRules, CliRefusesNonFiniteRunTime)
{
  const std::string cli = std::string(SANDSWIM_BUILD_DIR) + "/sandswim-edmd";
  if (!std::ifstream(cli)) GTEST_SKIP() << "sandswim-edmd not built";
  auto run = [&](const std::string &args, std::string &out) {
    std::FILE *fp = popen((cli + " " + args + " 2>&1").c_str(), "r");
    out.clear();
    char buf[4096];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof(buf), fp)) > 0) out.append(buf, n);
    const int status = pclose(fp);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  std::string out;
  const std::string scene = tmp_path("cli_scene.edmd");
  std::ofstream(scene) << "data nowhere.data\n";
  for (const char *t : {"inf", "nan", "-inf"}) {
    EXPECT_EQ(run(scene + " --run-time " + t, out), 1) << out;
    EXPECT_NE(out.find(std::string("ERROR: --run-time needs a finite non-negative time, got '") +
                       t + "'"),
              std::string::npos)
        << out;
  }
  EXPECT_EQ(run("--help", out), 0);
  EXPECT_EQ(out.find("--set and --run-time still apply"), std::string::npos) << out;
  EXPECT_NE(out.find("must agree with it"), std::string::npos) << out;
  // a full disk: exit 1 with the file's name
  const std::string dir = tmp_path("cli");
  std::system(("mkdir -p '" + dir + "'").c_str());
  lone_swimmer(4.0, 20.0).write(dir + "/lone.data", "two disks");
  std::ofstream(dir + "/lone.edmd") << "data lone.data\nboundary_y periodic\nswimmer on\n"
                                       "anterior 1\nposterior 2\ndplus 4\nperiod 1\n"
                                       "run_time 1\nstrokes /dev/full\n";
  if (std::ifstream("/dev/full")) {
    EXPECT_EQ(run(dir + "/lone.edmd", out), 1) << out;
    EXPECT_NE(out.find("ERROR: cannot write stroke file /dev/full"), std::string::npos) << out;
  }
}
