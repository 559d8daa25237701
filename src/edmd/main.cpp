/* ----------------------------------------------------------------------
   sandswim-edmd: run a scene with the event-driven engine

   sandswim-edmd SCENE [--set key=value ...] [--resume CHECKPOINT]
                 [--run-time T] [--quiet]

   Exit status: 0 done, 1 bad input or an output file that could not be
   written (the message names it), 2 the collapse watchdog stopped the
   run, 3 any other failure.  docs/edmd.md lists the scene keys.
------------------------------------------------------------------------- */

#include "edmd.h"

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
               "  --set k=v    override one scene key (repeatable); ignored with --resume\n"
               "  --resume F   continue from checkpoint F, which holds the scene (a scene\n"
               "               file is then optional and --set is ignored; --run-time applies)\n"
               "  --run-time T absolute time to run to, finite (default: the scene's run_time)\n"
               "  --quiet      no summary line\n");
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
    Engine engine = [&]() {
      if (!resume.empty()) return Engine::load_checkpoint(resume);
      Scene sc = Scene::from_file(scene_path);
      for (const auto &kv : sets) sc.set(kv.first, kv.second);
      if (sc.data_file.empty()) throw InputError(scene_path + ": no data file: set 'data FILE'");
      return Engine(sc, DataFile::read(sc.resolve(sc.data_file)));
    }();
    if (!resume.empty() && !sets.empty())
      std::fprintf(stderr,
                   "note: --set is ignored with --resume (the checkpoint holds the scene)\n");
    if (!engine.log().empty()) std::fputs(engine.log().c_str(), stderr);
    const uint64_t ev0 = engine.counters().events;
    const double tend = run_time >= 0.0 ? run_time : engine.scene().run_time;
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
