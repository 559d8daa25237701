/* ----------------------------------------------------------------------
   sandswim - the one home of the bounds on what a run may write or count

   An output or event interval that is a typo (dump_every 1e-7 for 1e-1,
   restart_every 0.0001 strokes) makes a run that fills the disk or never
   progresses.  Every interval key of both engines is checked against the
   run it belongs to: more outputs than the bound of its kind is refused,
   and the message says how many it would make, the bound and the smallest
   interval the bound allows.

     RECORDS   frames of a dump, lines of a thermo file (appended to one
               file each): at most MAX_RECORDS per run
     FILES     files written apart or whole each time: LAMMPS restart files
               STEM.<step> (none is overwritten), PNG pictures, EDMD
               checkpoints (the whole state each time): at most MAX_FILES
     EVENTS    clock events that write nothing but cost work each: EDMD's
               bond kicks and momentum removals: at most MAX_CLOCK_EVENTS

   Used by the EDMD engine (Engine::run, every interval key and the driven
   disk's momentum_every), the scene tool (sandswim.scene, through
   sandswim._model) and the LAMMPS decks it writes (the bound typed into
   the deck's checks of -var restart_every, frames, thermo_every, image).
------------------------------------------------------------------------- */

#ifndef SANDSWIM_MODEL_OUTPUT_BOUNDS_H
#define SANDSWIM_MODEL_OUTPUT_BOUNDS_H

#include "text.h"

#include <cmath>
#include <cstdio>
#include <string>

namespace sandswim {

enum class OutputKind { RECORDS, FILES, EVENTS };

static constexpr double MAX_RECORDS = 1.0e5;         // dump frames, thermo lines
static constexpr double MAX_FILES = 1.0e3;           // restart files, pictures, checkpoints
static constexpr double MAX_CLOCK_EVENTS = 1.0e9;    // bond kicks, momentum removals

inline double output_bound(OutputKind kind)
{
  switch (kind) {
    case OutputKind::RECORDS:
      return MAX_RECORDS;
    case OutputKind::FILES:
      return MAX_FILES;
    default:
      return MAX_CLOCK_EVENTS;
  }
}

inline const char *output_kind_name(OutputKind kind)
{
  switch (kind) {
    case OutputKind::RECORDS:
      return "records";
    case OutputKind::FILES:
      return "files";
    default:
      return "events";
  }
}

// how many outputs an interval makes over a span (both in time units, or
// both in steps): one at each whole multiple
inline double output_count(double interval, double span)
{
  if (!(interval > 0.0) || !(span > 0.0)) return 0.0;
  return std::floor(span / interval);
}

/* ----------------------------------------------------------------------
   "" if an interval's count over a run is within its kind's bound, else
     KEY VALUE would write COUNT WHAT over SPAN, more than the bound of
     MAX (src/model/output_bounds.h): use KEY of at least LEAST
   key: the interval as the user set it ("dump_every", "-var restart_every");
   value: its text as given; what: "dump frames", "restart files", ...;
   span_text: the run ("the run's 1 time units", "3 strokes");
   scale: the factor from the interval's unit to the span's (1 when both are
   times; the least interval is given in the key's unit)
------------------------------------------------------------------------- */

// a count in a message: whole up to 1e15, else three digits
inline std::string output_count_text(double count)
{
  char buf[32];
  std::snprintf(buf, sizeof(buf), count < 1.0e15 ? "%.0f" : "%.3g", count);
  return buf;
}

inline std::string output_interval_problem(const std::string &key, const std::string &value,
                                           double interval, double span, OutputKind kind,
                                           const std::string &what, const std::string &span_text,
                                           double scale = 1.0)
{
  const double count = output_count(interval * scale, span);
  const double bound = output_bound(kind);
  if (count <= bound) return {};
  const std::string verb = kind == OutputKind::EVENTS ? " would make " : " would write ";
  return key + " " + value + verb + output_count_text(count) + " " + what + " over " + span_text +
      ", more than the bound of " + number_text(bound) + " " + output_kind_name(kind) +
      " a run (src/model/output_bounds.h): use " + key + " of at least " +
      number_text(span / bound / scale);
}

}    // namespace sandswim

#endif
