/* ----------------------------------------------------------------------
   sandswim - benchmark of the event-driven engine (issue 4)

   build/bench_edmd [--quick] [--case N]

   Collisions per second on one core, printed as a table:
   1. main case: N = 1e4 elastic monodisperse disks at phi = 0.70, periodic,
      equilibrated first; the engine as it runs (the kernel of the scene's
      effects: none) against the general kernel (walls, swimmer and
      dissipation compiled into the loop and switched off at run time) and
      against the gravity kernel run with g = 0 (what parabolic-flight
      arithmetic would cost), measured side by side in interleaved rounds,
      median of each;
   2. the same with the paper's polydispersity 1.0 +- 0.15;
   3. the dense lid-loaded TC-limited bed of the swimmer scenes (g = 1,
      e = 0.7, t_c = 1e-3, lid line density 100), with and without the
      swimmer: events/s and wall-clock seconds per simulated time unit;
   4. a larger such bed (200 x 60) without a swimmer and with one of
      D+ = 10, 20, 40: events/s must not fall with the size ratio.
   Times are CPU seconds of this process (std::clock), so other jobs on
   the machine shift them less than wall-clock would; the rounds are
   interleaved so drifts hit every variant alike.
------------------------------------------------------------------------- */

#include "builders.h"
#include "edmd.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

using namespace sandswim::edmd;

namespace {

double cpu()
{
  return static_cast<double>(std::clock()) / CLOCKS_PER_SEC;
}

double median(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Rate {
  double collisions = 0.0, events = 0.0;
};

// advance by dt; collisions and events per CPU second
Rate measure(Engine &e, double dt)
{
  const Counters a = e.counters();
  const double t0 = cpu();
  e.run_until(e.time() + dt);
  const double w = cpu() - t0;
  const Counters b = e.counters();
  Rate r;
  r.collisions = (b.collisions - a.collisions) / w;
  r.events = (b.events - a.events) / w;
  return r;
}

void print_row(const char *name, const std::string &value, const std::string &note)
{
  std::printf("| %-58s | %14s | %-40s |\n", name, value.c_str(), note.c_str());
}

std::string fmt(const char *f, double v)
{
  char buf[64];
  std::snprintf(buf, sizeof(buf), f, v);
  return buf;
}

}    // namespace

int main(int argc, char **argv)
{
  bool quick = false;
  int only = 0;    // --case N: that case alone
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--quick"))
      quick = true;
    else if (!std::strcmp(argv[a], "--case") && a + 1 < argc)
      only = std::atoi(argv[++a]);
    else {
      std::fprintf(stderr, "usage: bench_edmd [--quick] [--case 1|2|3|4]\n");
      return 1;
    }
  }
  auto run_case = [&](int k) {
    return only == 0 || only == k;
  };
  const int rounds = quick ? 3 : 5;
  const double seg = quick ? 2.0 : 4.0;

  std::printf("| %-58s | %14s | %-40s |\n", "case", "value", "note");
  std::printf("|%s|%s|%s|\n", std::string(60, '-').c_str(), std::string(16, '-').c_str(),
              std::string(42, '-').c_str());

  // 1. main case
  if (run_case(1)) {
    Engine e(gas_scene(1.0, 1), hex_lattice(100, 100, 0.70, 0.0, 7));
    const double t0 = cpu();
    e.run_until(quick ? 10.0 : 20.0);    // melt the lattice, equilibrate
    const double eq_coll = static_cast<double>(e.counters().collisions);
    const double eq_cpu = cpu() - t0;
    const std::string chosen = e.kernel();
    std::vector<double> engine, general, gravity;
    for (int r = 0; r < rounds; ++r) {
      engine.push_back(measure(e, seg).collisions);
      e.use_general_kernel(true);
      general.push_back(measure(e, seg).collisions);
      e.use_general_kernel(false);
      e.use_gravity_kernel(true);
      gravity.push_back(measure(e, seg).collisions);
      e.use_gravity_kernel(false);
    }
    const double f = median(engine), m = median(general), g = median(gravity);
    print_row("mono phi=0.70 N=1e4: the engine, features off [coll/s]", fmt("%.3e", f),
              "median of " + std::to_string(rounds) + " rounds, kernel \"" + chosen + "\"");
    print_row("mono phi=0.70 N=1e4: general kernel [coll/s]", fmt("%.3e", m),
              "walls/swimmer/dissipation tested, all off");
    print_row("  saved by running the scene's own kernel", fmt("%+.1f%%", 100.0 * (f / m - 1.0)),
              "engine/general - 1");
    print_row("mono phi=0.70 N=1e4: gravity kernel with g = 0 [coll/s]", fmt("%.3e", g),
              "what parabolic flights cost");
    print_row("  saved by the straight-flight kernel", fmt("%+.1f%%", 100.0 * (f / g - 1.0)),
              "engine/gravity - 1");
    print_row("  equilibration", fmt("%.3e", eq_coll / eq_cpu),
              fmt("coll/s over %.0f coll", eq_coll));
    print_row("  pressure Z = PA/NkT", fmt("%.4f", e.compressibility()),
              "collision virial, whole run");
  }

  // 2. polydisperse
  if (run_case(2)) {
    Engine e(gas_scene(1.0, 1), hex_lattice(100, 100, 0.70, 0.15, 7));
    e.run_until(quick ? 10.0 : 20.0);
    std::vector<double> full;
    for (int r = 0; r < rounds; ++r) full.push_back(measure(e, seg).collisions);
    print_row("poly 1+-0.15 phi=0.70 N=1e4: the engine [coll/s]", fmt("%.3e", median(full)),
              "the paper's grain sizes");
  }

  // 3. the swimmer scenes' bed
  for (int swimmer = 1; run_case(3) && swimmer >= 0; --swimmer) {
    DataFile d = swimmer_bed(100, 50, 10.0, 3);
    if (!swimmer) {
      // the same bed with the two swimmer atoms removed
      DataFile g = d;
      auto keep = [&](std::vector<double> &v) {
        v.erase(v.begin(), v.begin() + 2);
      };
      keep(g.diameter);
      keep(g.density);
      keep(g.x);
      keep(g.y);
      keep(g.vx);
      keep(g.vy);
      g.id.erase(g.id.begin(), g.id.begin() + 2);
      g.type.erase(g.type.begin(), g.type.begin() + 2);
      g.ix.erase(g.ix.begin(), g.ix.begin() + 2);
      g.iy.erase(g.iy.begin(), g.iy.begin() + 2);
      d = g;
    }
    const Scene bed = lid_bed_scene(0.2);
    Engine e(swimmer ? with_swimmer(bed, 10.0, 2.0) : bed, d);
    e.run_until(quick ? 10.0 : 12.0);    // the lid compacts the bed: TC-limited from t ~ 10
    const Counters a = e.counters();
    const double t0 = cpu();
    const double span = quick ? 1.0 : 2.0;
    e.run_until(e.time() + span);
    const double w = cpu() - t0;
    const Counters c = e.counters();
    const double ev = (c.events - a.events) / w;
    const std::string name = std::string("TC-limited lid bed, ") + std::to_string(e.size()) +
        (swimmer ? " disks, swimmer D+=10" : " grains, no swimmer");
    print_row((name + " [events/s]").c_str(), fmt("%.3e", ev),
              fmt("%.0f%% TC-elastic collisions",
                  100.0 * (c.tc_elastic - a.tc_elastic) / double(c.collisions - a.collisions)));
    print_row("  wall-clock per simulated time unit [s]", fmt("%.3f", w / span),
              fmt("%.3e events per time unit", (c.events - a.events) / span));
  }

  // 4. the swimmer's size: the same kind of bed (200 x 60 grains of
  // diameter ~1, TC-limited, under the lid) without a swimmer and with one
  // of D+ = 10, 20, 40 (size ratios up to 40): the special bodies keep the
  // cell grid the grains', so the event rate must not fall with D+
  for (double dplus : {0.0, 10.0, 20.0, 40.0}) {
    if (!run_case(4)) break;
    BedSpec b;
    b.columns = 200;
    b.layers = 60;
    b.seed = 3;
    b.swimmer = dplus > 0.0;
    b.dplus = dplus > 0.0 ? dplus : b.dplus;
    const Scene bed = lid_bed_scene(0.2);
    // F = D+/4T = 0.125
    Engine e(dplus > 0.0 ? with_swimmer(bed, dplus, 2.0 * dplus) : bed, lattice_bed(b));
    e.run_until(4.0);
    const Counters a = e.counters();
    const double t0 = cpu();
    e.run_until(quick ? 4.5 : 5.0);
    const double w = cpu() - t0;
    const Counters c = e.counters();
    const std::string name = dplus > 0.0
        ? "size ratio: " + std::to_string(e.size()) +
            " disks, swimmer D+=" + std::to_string(int(dplus))
        : "size ratio: " + std::to_string(e.size()) + " grains, no swimmer";
    print_row((name + " [events/s]").c_str(), fmt("%.3e", (c.events - a.events) / w),
              fmt("%.2f%% of events at the swimmer",
                  100.0 * (c.swimmer - a.swimmer) / double(c.events - a.events)));
  }
  return 0;
}
