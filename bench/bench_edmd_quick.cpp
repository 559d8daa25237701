// scratch: quick rate probe (to be replaced by bench_edmd.cpp)
#include "builders.h"
#include "edmd.h"
#include <chrono>
#include <cstdio>
#include <cstdlib>
using namespace sandswim::edmd;
int main(int argc, char **argv)
{
  const int nside = argc > 1 ? std::atoi(argv[1]) : 100;
  const double phi = argc > 2 ? std::atof(argv[2]) : 0.70;
  const double shell = argc > 3 ? std::atof(argv[3]) : 0.0;
  const double poly = argc > 4 ? std::atof(argv[4]) : 0.0;
  DataFile d = hex_lattice(nside, nside, phi, poly, 7);
  Scene sc;
  sc.periodic_y = true;
  sc.restitution_grain = 1.0;
  sc.temperature = 1.0;
  sc.shell = shell;
  Engine e(sc, d);
  auto t0 = std::chrono::steady_clock::now();
  e.run_until(20.0);
  auto t1 = std::chrono::steady_clock::now();
  auto c0 = e.counters();
  double w = std::chrono::duration<double>(t1 - t0).count();
  std::printf("equil: %llu coll in %.2fs = %.3g/s\n", (unsigned long long) c0.collisions, w, c0.collisions / w);
  for (int minimal = 0; minimal < 2; ++minimal) {
    e.use_minimal_kernel(minimal);
    auto c1 = e.counters();
    auto a = std::chrono::steady_clock::now();
    e.run_until(e.time() + 20.0);
    auto b = std::chrono::steady_clock::now();
    auto c2 = e.counters();
    double ww = std::chrono::duration<double>(b - a).count();
    std::printf("%s: coll %.3g/s events %.3g/s stale %.2f rebuild %.3f per coll, Z=%.4f\n",
                minimal ? "minimal" : "full", (c2.collisions - c1.collisions) / ww,
                (c2.events - c1.events) / ww, double(c2.stale - c1.stale) / (c2.collisions - c1.collisions),
                double(c2.rebuilds - c1.rebuilds) / (c2.collisions - c1.collisions), e.compressibility());
  }
  std::printf("residual %.3e overlap %.3e inv '%s'\n", e.energy().residual, e.check_overlaps().worst, e.check_invariants().c_str());
}
