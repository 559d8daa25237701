/* ----------------------------------------------------------------------
   sandswim - event-driven engine: the scene's intervals against the run
------------------------------------------------------------------------- */

#include "intervals.h"

#include "output_bounds.h"
#include "scene.h"
#include "text.h"

#include <string>

namespace sandswim {
namespace edmd {

  void check_run_intervals(const State &s, double tend, bool outputs)
  {
    const Scene &sc = s.scene;
    const double span = tend - s.now;
    if (!(span > 0.0)) return;
    const std::string run =
        "the run from t = " + number_text(s.now) + " to t = " + number_text(tend);
    struct Interval {
      const char *key;
      double every;
      bool on;
      OutputKind kind;
      const char *what;
    };
    const Interval all[] = {
        {"dump_every", sc.dump_every, !sc.dump_file.empty(), OutputKind::RECORDS, "dump frames"},
        {"thermo_every", sc.thermo_every, true, OutputKind::RECORDS, "thermo lines"},
        {"checkpoint_every", sc.checkpoint_every, !sc.checkpoint_file.empty(), OutputKind::FILES,
         "checkpoints (the whole state each)"},
        {"momentum_every", sc.momentum_every, outputs, OutputKind::EVENTS, "momentum removals"},
        {"bond_dt", s.sw.h, s.sw.on, OutputKind::EVENTS, "bond kicks"},
    };
    for (const Interval &i : all) {
      if (!i.on || !(i.every > 0.0)) continue;
      if (!outputs && i.kind != OutputKind::EVENTS) continue;
      const std::string why = output_interval_problem(i.key, number_text(i.every), i.every, span,
                                                      i.kind, i.what, run);
      if (!why.empty()) throw InputError(why);
    }
  }

  void output_clock_stalled(const State &s, double tnext)
  {
    const Scene &sc = s.scene;
    std::string keys;
    const std::pair<const char *, double> all[] = {{"dump_every", sc.dump_every},
                                                   {"thermo_every", sc.thermo_every},
                                                   {"checkpoint_every", sc.checkpoint_every},
                                                   {"momentum_every", sc.momentum_every}};
    for (const auto &kv : all)
      if (kv.second > 0.0)
        keys += (keys.empty() ? "" : ", ") + std::string(kv.first) + " " + number_text(kv.second);
    throw WatchdogError("watchdog: the run's output clock stands still at t = " +
                        number_text(tnext) + " (an interval below the resolution of the time " +
                        "there; " + keys + "): give a larger interval");
  }

}    // namespace edmd
}    // namespace sandswim
