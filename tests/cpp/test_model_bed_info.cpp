/* ----------------------------------------------------------------------
   sandswim - unit tests of src/model/bed_info.h, the one reader of the bed
   tool's info file FILE.lmp (the EDMD scene's bed_info and Python's
   _model.read_bed_info).  References: the format of bed_info.h's header
   comment and sandswim.beds._write_info (variable NAME equal VALUE, with
   repr(float) values; variable NAME string WORD; '#' comments), and the
   example bed's file examples/bulk/data.bulk.lmp; each refusal names
   file:line, the variable and the value.
------------------------------------------------------------------------- */

#include "bed_info.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include <unistd.h>

using sandswim::BedInfo;
using sandswim::BedInfoError;
using sandswim::parse_bed_info;
using sandswim::read_bed_info;

namespace {

BedInfo parse(const std::string &text)
{
  std::istringstream in(text);
  return parse_bed_info(in, "bed.lmp");
}

// the message of parsing text ("" if it parses)
std::string refusal(const std::string &text)
{
  try {
    parse(text);
  } catch (const BedInfoError &e) {
    return e.what();
  }
  return "";
}

}    // namespace

/* ----------------------------------------------------------------------
   the example bed: every variable in the file's order, the numbers exact
   (repr(float) reads back as the same double), the preset a string
------------------------------------------------------------------------- */

TEST(ModelBedInfo, ReadsTheExampleBed)
{
  const std::string path = std::string(SANDSWIM_SOURCE_DIR) + "/examples/bulk/data.bulk.lmp";
  const BedInfo info = read_bed_info(path);
  EXPECT_EQ(info.path, path);
  ASSERT_EQ(info.variables.size(), 19u);
  EXPECT_EQ(info.variables.front().name, "bed_preset");
  EXPECT_EQ(info.variables.back().name, "swimmer_depth");
  const auto numbers = info.numbers();
  const auto strings = info.strings();
  EXPECT_EQ(numbers.size(), 18u);
  ASSERT_EQ(strings.size(), 1u);
  EXPECT_EQ(strings.at("bed_preset"), "medium");
  EXPECT_EQ(numbers.count("bed_preset"), 0u);
  EXPECT_EQ(numbers.at("bed_lid_height"), 21.952362228611122);
  EXPECT_EQ(numbers.at("bed_lid_density"), 100.0);
  EXPECT_EQ(numbers.at("swimmer_anterior"), 1109.0);
  EXPECT_EQ(numbers.at("swimmer_dplus"), 6.0);
  EXPECT_EQ(numbers.at("bed_lid_velocity"), 2.8560941889573308e-06);
  const auto *v = info.find("bed_phi");
  ASSERT_NE(v, nullptr);
  EXPECT_FALSE(v->is_string);
  EXPECT_EQ(v->text, "0.8623513471719492");
  EXPECT_EQ(v->line, 8);
  EXPECT_EQ(info.find("nothing"), nullptr);
}

/* ----------------------------------------------------------------------
   comments (whole lines and trailing), blank lines and spacing are skipped
------------------------------------------------------------------------- */

TEST(ModelBedInfo, SkipsCommentsAndBlankLines)
{
  const BedInfo info = parse("# head\n\n   \nvariable a equal 1.5   # trailing\n"
                             "\tvariable  b   string  word\nvariable c equal -2e-3\n");
  ASSERT_EQ(info.variables.size(), 3u);
  EXPECT_EQ(info.numbers().at("a"), 1.5);
  EXPECT_EQ(info.variables[0].line, 4);
  EXPECT_EQ(info.strings().at("b"), "word");
  EXPECT_EQ(info.variables[1].line, 5);
  EXPECT_EQ(info.numbers().at("c"), -2e-3);
  EXPECT_TRUE(parse("").variables.empty());
  EXPECT_TRUE(parse("# only a comment\n").variables.empty());
}

/* ----------------------------------------------------------------------
   each refusal, its message naming file:line, the variable and the value
------------------------------------------------------------------------- */

TEST(ModelBedInfo, RefusesEachBadLineNamingIt)
{
  // a value that is not a number, or not a finite one
  EXPECT_EQ(refusal("# ok\nvariable bed_lid_height equal high\n"),
            "bed.lmp:2: variable bed_lid_height needs a number, got 'high'");
  EXPECT_EQ(refusal("variable a equal 1.5x\n"), "bed.lmp:1: variable a needs a number, got '1.5x'");
  EXPECT_EQ(refusal("variable a equal inf\n"), "bed.lmp:1: variable a needs a number, got 'inf'");
  EXPECT_EQ(refusal("variable a equal nan\n"), "bed.lmp:1: variable a needs a number, got 'nan'");
  EXPECT_EQ(refusal("variable a equal 1e400\n"),
            "bed.lmp:1: variable a needs a number, got '1e400'");
  // a malformed line: not a variable, too few or too many words
  const std::string expected = "expected 'variable NAME equal VALUE' or 'variable NAME string "
                               "VALUE', got ";
  EXPECT_EQ(refusal("set x 1\n"), "bed.lmp:1: " + expected + "'set x 1'");
  EXPECT_EQ(refusal("\nvariable a equal\n"), "bed.lmp:2: " + expected + "'variable a equal'");
  EXPECT_EQ(refusal("variable a equal 1 2 # c\n"),
            "bed.lmp:1: " + expected + "'variable a equal 1 2 '");
  // a style other than equal or string
  EXPECT_EQ(refusal("\nvariable x index 1\n"),
            "bed.lmp:2: variable x: style 'index' is not equal or string");
  // a name given twice, whatever its styles
  EXPECT_EQ(refusal("variable a equal 1\n# c\nvariable a equal 2\n"),
            "bed.lmp:3: variable a given twice ('2' here, '1' at line 1)");
  EXPECT_EQ(refusal("variable a string x\nvariable a equal 2\n"),
            "bed.lmp:2: variable a given twice ('2' here, 'x' at line 1)");
}

/* ----------------------------------------------------------------------
   a file that cannot be opened or read
------------------------------------------------------------------------- */

TEST(ModelBedInfo, NamesAFileItCannotRead)
{
  const std::string missing = "/nonexistent/sandswim/bed.lmp";
  try {
    read_bed_info(missing);
    FAIL() << "no error";
  } catch (const BedInfoError &e) {
    EXPECT_EQ(std::string(e.what()), "cannot open bed info file '" + missing + "'");
  }
  // a folder opens, but cannot be read
  char dir[] = "/tmp/sandswim_bed_info_XXXXXX";
  ASSERT_NE(mkdtemp(dir), nullptr);
  try {
    read_bed_info(dir);
    FAIL() << "no error";
  } catch (const BedInfoError &e) {
    EXPECT_EQ(std::string(e.what()),
              std::string(dir) + ": cannot read the bed info file (a folder?)");
  }
  rmdir(dir);
}

/* ----------------------------------------------------------------------
   the map to scene keys: each variable once, each scene key once, the two
   atom IDs marked
------------------------------------------------------------------------- */

TEST(ModelBedInfo, SceneKeyMapIsOneToOne)
{
  int atom_ids = 0;
  for (const auto &a : sandswim::BED_INFO_SCENE_KEYS) {
    int same_variable = 0, same_key = 0;
    for (const auto &b : sandswim::BED_INFO_SCENE_KEYS) {
      same_variable += std::string(a.variable) == b.variable;
      same_key += std::string(a.scene_key) == b.scene_key;
    }
    EXPECT_EQ(same_variable, 1) << a.variable;
    EXPECT_EQ(same_key, 1) << a.scene_key;
    atom_ids += a.atom_id;
  }
  EXPECT_EQ(atom_ids, 2);
}
