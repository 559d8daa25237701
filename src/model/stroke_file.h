/* ----------------------------------------------------------------------
   sandswim - the per-stroke file format, one for both engines

   # sandswim strokes v1
   # engine lammps        (or edmd)
   # dplus 8 dminus 4 lminus 10 lplus 20 period 16 deflate 1
   # columns: stroke time dx W V E F WA_A WA_B WA_C WA_D WP_A WP_B WP_C WP_D W_actuator
   1 64 ... (one row per completed stroke, flushed as it is written)

   W is the net work the two disks do on their surroundings over the
   stroke (the sum of the eight WX_Y columns: disk X in phase Y).
   W_actuator is what the stroke actuators spend: inflation work plus the
   work of changing the bond's natural length; it differs from W by the
   change of the swimmer's own kinetic and bond energy over the stroke.
   A row is written with a single call and flushed, so a killed run
   leaves only complete rows; readers ignore a last line with no newline.

   A run continued from a restart or checkpoint continues the same file
   (StrokeFileWriter::resume): rows of strokes after K (K = strokes
   completed at the restart point, written by a run that went on past it)
   are cut, then a line "# restart after stroke K" follows.  Readers also
   drop rows of strokes after K that stand before such a line, so files of
   older versions, which only appended, read as one history too.
------------------------------------------------------------------------- */

#ifndef SANDSWIM_MODEL_STROKE_FILE_H
#define SANDSWIM_MODEL_STROKE_FILE_H

#include "stroke.h"

#include "outputs.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include <unistd.h>

namespace sandswim {

static constexpr const char *STROKE_FILE_MAGIC = "# sandswim strokes v1";
// the "# columns:" line: STROKE_COLUMNS of outputs.h, space separated
inline std::string stroke_file_columns()
{
  std::string line;
  for (const char *name : STROKE_COLUMNS) line += (line.empty() ? "" : " ") + std::string(name);
  return line;
}

struct StrokeRecord {
  long stroke = 0;                     // 1-based index of the completed stroke
  double time = 0.0;                   // time at the end of the stroke
  double dx = 0.0;                     // midpoint displacement along the swimming direction
  double work_disk[2][4] = {{0.0}};    // [anterior, posterior][phase A..D]
  double work_actuator = 0.0;

  double work() const
  {
    double w = 0.0;
    for (const auto &disk : work_disk)
      for (double v : disk) w += v;
    return w;
  }
};

/* ----------------------------------------------------------------------
   header text (without trailing newline handling left to the caller)
------------------------------------------------------------------------- */

inline std::string stroke_file_header(const char *engine, const StrokeParams &p)
{
  char buf[512];
  std::snprintf(buf, sizeof(buf),
                "%s\n# engine %s\n# dplus %.17g dminus %.17g lminus %.17g lplus %.17g "
                "period %.17g deflate %.17g\n# columns: %s\n",
                STROKE_FILE_MAGIC, engine, p.dplus, p.dminus, p.lminus, p.lplus, p.period,
                p.deflate, stroke_file_columns().c_str());
  return buf;
}

inline std::string stroke_file_row(const StrokeParams &p, const StrokeRecord &r)
{
  const StrokeObservables o = stroke_observables(p, r.dx, r.work());
  char buf[1024];
  std::snprintf(buf, sizeof(buf),
                "%ld %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g "
                "%.17g %.17g %.17g\n",
                r.stroke, r.time, o.dx, o.work, o.velocity, o.efficiency, o.frequency,
                r.work_disk[0][0], r.work_disk[0][1], r.work_disk[0][2], r.work_disk[0][3],
                r.work_disk[1][0], r.work_disk[1][1], r.work_disk[1][2], r.work_disk[1][3],
                r.work_actuator);
  return buf;
}

inline std::string stroke_file_restart_marker(long strokes_completed)
{
  return "# restart after stroke " + std::to_string(strokes_completed) + "\n";
}

/* ----------------------------------------------------------------------
   append one complete row and flush it
------------------------------------------------------------------------- */

inline bool stroke_file_write(std::FILE *fp, const std::string &text)
{
  if (!fp) return false;
  const bool ok = std::fputs(text.c_str(), fp) >= 0;
  return std::fflush(fp) == 0 && ok;
}

/* ----------------------------------------------------------------------
   the stroke-file writer both engines use.  open() starts a fresh file;
   resume() continues the file of a run restarted after `completed`
   strokes: it cuts a torn last line (a killed run), cuts every row of a
   stroke after `completed` and whatever follows it (written by the run
   after its restart point), then writes "# restart after stroke K".  So a
   resumed file never holds a row twice, and reads as one history even
   without the reader's marker rule.  Every write is checked and flushed;
   each call returns an empty string, or a message naming the file.
------------------------------------------------------------------------- */

class StrokeFileWriter {
 public:
  StrokeFileWriter() = default;
  StrokeFileWriter(const StrokeFileWriter &) = delete;
  StrokeFileWriter &operator=(const StrokeFileWriter &) = delete;
  ~StrokeFileWriter() { close(); }

  bool is_open() const { return fp_ != nullptr; }
  const std::string &path() const { return path_; }

  std::string open(const std::string &path, const char *engine, const StrokeParams &p)
  {
    close();
    path_ = path;
    params_ = p;
    fp_ = std::fopen(path.c_str(), "w");
    if (!fp_) return "cannot open stroke file " + path + ": " + std::strerror(errno);
    return put(stroke_file_header(engine, p));
  }

  std::string resume(const std::string &path, const char *engine, const StrokeParams &p,
                     long completed)
  {
    close();
    path_ = path;
    params_ = p;
    std::string text;
    if (std::FILE *in = std::fopen(path.c_str(), "rb")) {
      char buf[65536];
      size_t n;
      while ((n = std::fread(buf, 1, sizeof(buf), in)) > 0) text.append(buf, n);
      const bool bad = std::ferror(in) != 0;
      std::fclose(in);
      if (bad) return "cannot read stroke file " + path + ": " + std::strerror(errno);
    } else if (errno != ENOENT) {
      return "cannot read stroke file " + path + ": " + std::strerror(errno);
    }
    const size_t keep = resume_keep(text, completed);
    if (keep == std::string::npos)
      return "stroke file " + path + " is not a sandswim stroke file (its first line is not '" +
          STROKE_FILE_MAGIC + "'): not continued, not overwritten";
    if (keep == 0) return open(path, engine, p);    // nothing complete to continue
    if (keep < text.size() && ::truncate(path.c_str(), static_cast<off_t>(keep)) != 0)
      return "cannot cut stroke file " + path + ": " + std::strerror(errno);
    fp_ = std::fopen(path.c_str(), "a");
    if (!fp_) return "cannot open stroke file " + path + ": " + std::strerror(errno);
    return put(stroke_file_restart_marker(completed));
  }

  std::string write(const StrokeRecord &r) { return put(stroke_file_row(params_, r)); }

  std::string close()
  {
    if (!fp_) return {};
    const int rc = std::fclose(fp_);
    fp_ = nullptr;
    if (rc != 0) return "cannot close stroke file " + path_ + ": " + std::strerror(errno);
    return {};
  }

  /* --------------------------------------------------------------------
     bytes of `text` a resume after `completed` strokes keeps: up to the
     first complete row of a later stroke, without a torn last line;
     0 if not even the first line is complete; npos if the text is not a
     stroke file
  -------------------------------------------------------------------- */

  static size_t resume_keep(const std::string &text, long completed)
  {
    const size_t first_nl = text.find('\n');
    if (first_nl == std::string::npos)    // empty, or a torn first line
      return std::string(STROKE_FILE_MAGIC).compare(0, text.size(), text) == 0 ? 0
                                                                               : std::string::npos;
    if (text.compare(0, first_nl, STROKE_FILE_MAGIC) != 0) return std::string::npos;
    size_t pos = first_nl + 1;
    while (pos < text.size()) {
      const size_t nl = text.find('\n', pos);
      if (nl == std::string::npos) return pos;    // torn last line
      if (text[pos] != '#') {
        const long stroke = std::strtol(text.c_str() + pos, nullptr, 10);
        if (stroke > completed) return pos;
      }
      pos = nl + 1;
    }
    return pos;
  }

 private:
  std::FILE *fp_ = nullptr;
  std::string path_;
  StrokeParams params_;

  std::string put(const std::string &text)
  {
    if (!stroke_file_write(fp_, text))
      return "cannot write stroke file " + path_ + ": " + std::strerror(errno);
    return {};
  }
};

}    // namespace sandswim

#endif
