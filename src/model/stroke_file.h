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

   A run continued from a restart or checkpoint appends to the same file,
   first a line "# restart after stroke K" (K = strokes completed at the
   restart point): readers drop the rows of strokes after K that stand
   before it (written by a run that went on past the restart point).
------------------------------------------------------------------------- */

#ifndef SANDSWIM_MODEL_STROKE_FILE_H
#define SANDSWIM_MODEL_STROKE_FILE_H

#include "stroke.h"

#include <cstdio>
#include <string>

namespace sandswim {

static constexpr const char *STROKE_FILE_MAGIC = "# sandswim strokes v1";
static constexpr const char *STROKE_FILE_COLUMNS =
    "stroke time dx W V E F WA_A WA_B WA_C WA_D WP_A WP_B WP_C WP_D W_actuator";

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
                p.deflate, STROKE_FILE_COLUMNS);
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

}    // namespace sandswim

#endif
