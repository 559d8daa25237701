/* ----------------------------------------------------------------------
   sandswim - the EDMD benchmark's main case alone, for comparing builds

   build/bench_edmd_main [--duration D] [--rounds R] [--equilibrate T]

   N = 1e4 elastic monodisperse disks at phi = 0.70, periodic, melted and
   equilibrated to t = T (default 10), then R rounds (default 5) of D time
   units (default 2); prints the median collisions per CPU second, the
   collisions measured and the kernel.  Built twice: against the engine
   (bench_edmd_main) and against its SANDSWIM_EDMD_FLAT_ONLY reference
   build, in which only the kernel without effects exists
   (bench_edmd_main_flat_only); bench/features_off.sh runs the two side by
   side.  --rounds 0 stops after the equilibration (for instruction counts,
   whose difference isolates the measured part).
------------------------------------------------------------------------- */

#include "builders.h"
#include "edmd.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <vector>

using namespace sandswim::edmd;

int main(int argc, char **argv)
{
  double duration = 2.0, equilibrate = 10.0;
  int rounds = 5;
  for (int a = 1; a + 1 < argc; a += 2) {
    if (!std::strcmp(argv[a], "--duration"))
      duration = std::atof(argv[a + 1]);
    else if (!std::strcmp(argv[a], "--rounds"))
      rounds = std::atoi(argv[a + 1]);
    else if (!std::strcmp(argv[a], "--equilibrate"))
      equilibrate = std::atof(argv[a + 1]);
    else {
      std::fprintf(stderr, "bench_edmd_main: unknown option '%s'\n", argv[a]);
      return 1;
    }
  }
  Engine e(gas_scene(1.0, 1), hex_lattice(100, 100, 0.70, 0.0, 7));
  e.run_until(equilibrate);
  std::vector<double> rate;
  uint64_t measured = 0;
  for (int r = 0; r < rounds; ++r) {
    const uint64_t c0 = e.counters().collisions;
    const double t0 = static_cast<double>(std::clock()) / CLOCKS_PER_SEC;
    e.run_until(e.time() + duration);
    const double w = static_cast<double>(std::clock()) / CLOCKS_PER_SEC - t0;
    const uint64_t n = e.counters().collisions - c0;
    measured += n;
    rate.push_back(static_cast<double>(n) / w);
  }
  std::sort(rate.begin(), rate.end());
  const double median = rate.empty() ? 0.0 : rate[rate.size() / 2];
  std::printf("coll/s %.4e collisions %llu kernel %s\n", median,
              static_cast<unsigned long long>(measured), e.kernel().c_str());
  return 0;
}
