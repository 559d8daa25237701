/* ----------------------------------------------------------------------
   sandswim-edmd: run a scene with the event-driven engine

   sandswim-edmd SCENE [--set key=value ...] [--resume CHECKPOINT]
                 [--run-time T] [--quiet]

   Exit status: 0 done, 1 bad input or an output file that could not be
   written (the message names it), 2 the collapse watchdog stopped the
   run, 3 any other failure.  docs/edmd.md lists the scene keys.
------------------------------------------------------------------------- */

#include "edmd.h"
#include "text.h"

#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

using namespace sandswim::edmd;

namespace {

void usage(std::FILE *fp)
{
  std::fprintf(fp,
               "usage: sandswim-edmd SCENE [--set key=value ...] [--resume CHECKPOINT]\n"
               "                     [--run-time T] [--quiet]\n"
               "  SCENE        key-value scene file (docs/edmd.md)\n"
               "  --set k=v    override one scene key (repeatable)\n"
               "  --resume F   continue from checkpoint F, which holds the scene: a scene\n"
               "               file and --set are optional and must agree with it, but for\n"
               "               run_time (a longer run extends the resumed one)\n"
               "  --run-time T absolute time to run to, finite (default: the scene's run_time)\n"
               "  --quiet      no summary line\n");
}

/* ----------------------------------------------------------------------
   --resume with a scene file or --set: they must describe the checkpoint's
   own scene (it holds the scene it was written by), all but run_time, the
   one key a resume may change (to extend the run); returns that run_time
------------------------------------------------------------------------- */

double resumed_scene_run_time(const Engine &e, const std::string &resume,
                              const std::string &scene_path,
                              const std::vector<std::pair<std::string, std::string>> &sets)
{
  const Scene &held = e.scene();
  Scene given = scene_path.empty() ? Scene::from_text(held.to_text(), resume + " (scene)")
                                   : Scene::from_file(scene_path);
  if (scene_path.empty()) given.base_dir = held.base_dir;
  for (const auto &kv : sets) given.set(kv.first, kv.second);
  given.apply_bed_info();
  const std::string what = scene_path.empty() ? std::string("--set") : scene_path +
          (sets.empty() ? std::string() : std::string(" with --set"));
  const std::string diff = given.differences(held, "checkpoint", {"run_time"});
  if (!diff.empty())
    throw InputError("--resume " + resume + ": " + what +
                     " differs from the scene the checkpoint was written by: " + diff +
                     "; resume with that run's scene (or none: the checkpoint holds it), and "
                     "change only run_time");
  return given.run_time;
}

}    // namespace

int main(int argc, char **argv)
{
  std::string scene_path, resume;
  std::vector<std::pair<std::string, std::string>> sets;
  double run_time = -1.0;
  bool quiet = false;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    auto need = [&](const char *what) -> std::string {
      if (a + 1 >= argc) {
        std::fprintf(stderr, "ERROR: %s needs %s\n", arg.c_str(), what);
        std::exit(1);
      }
      return argv[++a];
    };
    if (arg == "-h" || arg == "--help") {
      usage(stdout);
      return 0;
    } else if (arg == "--set") {
      const std::string kv = need("key=value");
      const auto eq = kv.find('=');
      if (eq == std::string::npos || eq == 0) {
        std::fprintf(stderr, "ERROR: --set needs key=value, got '%s'\n", kv.c_str());
        return 1;
      }
      for (const auto &kv_old : sets) {
        if (kv_old.first == kv.substr(0, eq)) {   // the last would win without a word
          std::fprintf(stderr, "ERROR: --set %s given twice ('%s', then '%s'): give it once\n",
                       kv_old.first.c_str(), kv_old.second.c_str(), kv.substr(eq + 1).c_str());
          return 1;
        }
      }
      sets.emplace_back(kv.substr(0, eq), kv.substr(eq + 1));
    } else if (arg == "--resume") {
      resume = need("a checkpoint file");
    } else if (arg == "--run-time") {
      const std::string v = need("a time");
      char *end = nullptr;
      run_time = std::strtod(v.c_str(), &end);
      if (end == v.c_str() || *end != '\0' || !(run_time >= 0.0) || !std::isfinite(run_time)) {
        std::fprintf(stderr, "ERROR: --run-time needs a finite non-negative time, got '%s'\n",
                     v.c_str());
        return 1;
      }
    } else if (arg == "--quiet") {
      quiet = true;
    } else if (!arg.empty() && arg[0] == '-') {
      std::fprintf(stderr, "ERROR: unknown option '%s'\n", arg.c_str());
      usage(stderr);
      return 1;
    } else if (scene_path.empty()) {
      scene_path = arg;
    } else {
      std::fprintf(stderr, "ERROR: one scene file only, got also '%s'\n", arg.c_str());
      return 1;
    }
  }
  if (scene_path.empty() && resume.empty()) {
    usage(stderr);
    return 1;
  }

  try {
    const auto wall0 = std::chrono::steady_clock::now();
    double scene_run_time = -1.0;    // with --resume: the scene file's or --set's run_time
    Engine engine = [&]() {
      if (!resume.empty()) {
        Engine e = Engine::load_checkpoint(resume);
        if (!scene_path.empty() || !sets.empty())
          scene_run_time = resumed_scene_run_time(e, resume, scene_path, sets);
        return e;
      }
      Scene sc = Scene::from_file(scene_path);
      for (const auto &kv : sets) sc.set(kv.first, kv.second);
      if (sc.data_file.empty()) throw InputError(scene_path + ": no data file: set 'data FILE'");
      return Engine(sc, DataFile::read(sc.resolve(sc.data_file)));
    }();
    if (!engine.log().empty()) std::fputs(engine.log().c_str(), stderr);
    const uint64_t ev0 = engine.counters().events;
    const double tend = run_time >= 0.0       ? run_time
        : scene_run_time >= 0.0 ? scene_run_time
                                : engine.scene().run_time;
    if (!resume.empty() && tend < engine.time())
      throw InputError("--resume " + resume + ": the checkpoint is at t = " +
                       sandswim::number_text(engine.time()) + ", past the run's end t = " +
                       sandswim::number_text(tend) +
                       (run_time >= 0.0 ? " (--run-time)" : " (run_time)") +
                       ": nothing to run; give a later --run-time");
    if (!resume.empty() && tend == engine.time() && !quiet)
      std::fprintf(stderr, "note: the checkpoint is at t = %s, the run's end: nothing to run\n",
                   sandswim::number_text(tend).c_str());
    if (tend > engine.time()) engine.run(tend - engine.time());
    engine.finish();
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    if (!quiet) {
      const Counters c = engine.counters();
      const EnergyTerms E = engine.energy();
      std::printf("sandswim-edmd: t = %.10g, %" PRIu64 " events (%" PRIu64
                  " collisions), %.3g events/s, energy residual %.3e of %.6g\n",
                  engine.time(), c.events, c.collisions,
                  wall > 0.0 ? static_cast<double>(c.events - ev0) / wall : 0.0, E.residual,
                  E.total() + E.dissipated);
      if (engine.swimmer().on)
        std::printf("sandswim-edmd: %ld strokes completed\n", engine.swimmer().strokes);
    }
    return 0;
  } catch (const InputError &e) {
    std::fprintf(stderr, "ERROR: %s\n", e.what());
    return 1;
  } catch (const IOError &e) {
    std::fprintf(stderr, "ERROR: %s\n", e.what());
    return 1;
  } catch (const WatchdogError &e) {
    std::fprintf(stderr, "ERROR: %s\n", e.what());
    return 2;
  } catch (const std::exception &e) {
    std::fprintf(stderr, "ERROR: %s\n", e.what());
    return 3;
  }
}
