/* ----------------------------------------------------------------------
   sandswim - unit tests of src/model/stroke_file.h, the stroke-file writer
   of both engines.  References: the format written out in stroke_file.h's
   header comment (magic, engine, parameters, columns, one row per stroke),
   and its resume contract: cut a torn last line, cut every row of a stroke
   after K and what follows it, then write "# restart after stroke K";
   refuse (and leave untouched) a file that is not a stroke file; start a
   missing or empty file fresh.
------------------------------------------------------------------------- */

#include "stroke_file.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include <unistd.h>

using sandswim::StrokeFileWriter;
using sandswim::StrokeParams;
using sandswim::StrokeRecord;

namespace {

// the header of stroke_file.h's comment, for D+ 8, T 16 (paper proportions)
const std::string HEADER = "# sandswim strokes v1\n"
                           "# engine edmd\n"
                           "# dplus 8 dminus 4 lminus 10 lplus 20 period 16 deflate 1\n"
                           "# columns: stroke time dx W V E F WA_A WA_B WA_C WA_D WP_A WP_B "
                           "WP_C WP_D W_actuator\n";

// a row written out by hand: stroke k at time 64 k, dx = 2, every phase
// work 0.5 (W = 4), W_actuator 3.  V = dx / 4T = 2/64, F = D+/4T = 0.125,
// E = S dx / W with S = pi 8^2 / 4 = 16 pi: 8 pi
std::string row(long k)
{
  char e[64];
  std::snprintf(e, sizeof(e), "%.17g", 8.0 * M_PI);
  return std::to_string(k) + " " + std::to_string(64 * k) + " 2 4 0.03125 " + e +
      " 0.125 0.5 0.5 0.5 0.5 0.5 0.5 0.5 0.5 3\n";
}

StrokeRecord record(long k)
{
  StrokeRecord r;
  r.stroke = k;
  r.time = 64.0 * k;
  r.dx = 2.0;
  for (auto &disk : r.work_disk)
    for (double &w : disk) w = 0.5;
  r.work_actuator = 3.0;
  return r;
}

class ModelStrokeFile : public ::testing::Test {
 protected:
  StrokeParams p = StrokeParams::paper(8.0, 16.0);
  std::string path;

  void SetUp() override
  {
    char tmpl[] = "/tmp/sandswim_stroke_file_XXXXXX";
    const int fd = mkstemp(tmpl);
    ASSERT_GE(fd, 0);
    ::close(fd);
    path = tmpl;
  }
  void TearDown() override { std::remove(path.c_str()); }

  void put(const std::string &text)
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << text;
  }
  std::string get() const
  {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
};

}    // namespace

/* ---------------------------------------------------------------------- */

TEST_F(ModelStrokeFile, OpenWritesTheHeaderAndRows)
{
  StrokeFileWriter w;
  ASSERT_EQ(w.open(path, "edmd", p), "");
  ASSERT_EQ(w.write(record(1)), "");
  ASSERT_EQ(w.close(), "");
  EXPECT_EQ(get(), HEADER + row(1));
}

TEST_F(ModelStrokeFile, ResumeCutsATornLastLine)
{
  // a run killed while writing stroke 3's row, restarted after stroke 2
  put(HEADER + row(1) + row(2) + "3 192 2 4 0.031");
  StrokeFileWriter w;
  ASSERT_EQ(w.resume(path, "edmd", p, 2), "");
  ASSERT_EQ(w.write(record(3)), "");
  w.close();
  EXPECT_EQ(get(), HEADER + row(1) + row(2) + "# restart after stroke 2\n" + row(3));
}

TEST_F(ModelStrokeFile, ResumeDropsRowsAfterTheRestartPoint)
{
  // the run went on to stroke 4; its restart file was written after stroke 2
  put(HEADER + row(1) + row(2) + row(3) + row(4));
  StrokeFileWriter w;
  ASSERT_EQ(w.resume(path, "edmd", p, 2), "");
  w.close();
  EXPECT_EQ(get(), HEADER + row(1) + row(2) + "# restart after stroke 2\n");
}

TEST_F(ModelStrokeFile, ResumeCutsFromTheFirstLaterRowOldMarkersIncluded)
{
  // an older writer appended: stroke 3 twice around a marker; resumed after
  // 2 again, everything from the first row of stroke 3 on goes, old marker too
  put(HEADER + row(1) + row(2) + row(3) + "# restart after stroke 2\n" + row(3));
  StrokeFileWriter w;
  ASSERT_EQ(w.resume(path, "edmd", p, 2), "");
  w.close();
  EXPECT_EQ(get(), HEADER + row(1) + row(2) + "# restart after stroke 2\n");
}

TEST_F(ModelStrokeFile, ResumeAtTheEndKeepsEveryRow)
{
  put(HEADER + row(1) + row(2));
  StrokeFileWriter w;
  ASSERT_EQ(w.resume(path, "edmd", p, 2), "");
  w.close();
  EXPECT_EQ(get(), HEADER + row(1) + row(2) + "# restart after stroke 2\n");
}

TEST_F(ModelStrokeFile, ResumeRefusesAFileThatIsNotAStrokeFile)
{
  put("step temp\n1 2\n");
  StrokeFileWriter w;
  const std::string why = w.resume(path, "edmd", p, 1);
  EXPECT_NE(why.find("stroke file " + path + " is not a sandswim stroke file"), std::string::npos)
      << why;
  EXPECT_FALSE(w.is_open());
  EXPECT_EQ(get(), "step temp\n1 2\n");    // not overwritten
  // a torn first line that is not the magic's beginning: refused too
  put("hello");
  EXPECT_NE(w.resume(path, "edmd", p, 1), "");
  EXPECT_EQ(get(), "hello");
}

TEST_F(ModelStrokeFile, ResumeStartsAMissingOrEmptyFileFresh)
{
  StrokeFileWriter w;
  std::remove(path.c_str());
  ASSERT_EQ(w.resume(path, "edmd", p, 5), "");
  w.close();
  EXPECT_EQ(get(), HEADER);    // a header, no marker: nothing was continued
  put("");
  ASSERT_EQ(w.resume(path, "edmd", p, 5), "");
  w.close();
  EXPECT_EQ(get(), HEADER);
  // a torn magic line (killed while writing the header) is empty too
  put("# sandswim str");
  ASSERT_EQ(w.resume(path, "edmd", p, 5), "");
  w.close();
  EXPECT_EQ(get(), HEADER);
}

TEST_F(ModelStrokeFile, ErrorsNameTheFile)
{
  StrokeFileWriter w;
  const std::string bad = "/nonexistent_sandswim_dir/strokes.txt";
  EXPECT_EQ(w.open(bad, "edmd", p),
            "cannot open stroke file " + bad + ": No such file or directory");
  EXPECT_FALSE(w.is_open());
}
