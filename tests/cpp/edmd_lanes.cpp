// Prints, for a set of scenes, a hash of the final state (positions,
// velocities, radii, event counters).  Built twice: against the engine and
// against its SANDSWIM_EDMD_SCALAR variant (the pair-prediction loop
// without its SSE2 two-lane part); ctest EdmdLanes.ScalarLoopTakesTheSame
// Trajectories requires the two outputs to be identical, line by line.

#include "builders.h"
#include "edmd.h"

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

using namespace sandswim::edmd;

namespace {

struct Hash {
  uint64_t h = 1469598103934665603ull;    // FNV-1a over the bytes
  void add(const void *p, std::size_t n)
  {
    const unsigned char *c = static_cast<const unsigned char *>(p);
    for (std::size_t k = 0; k < n; ++k) {
      h ^= c[k];
      h *= 1099511628211ull;
    }
  }
  void add(const std::vector<double> &v) { add(v.data(), v.size() * sizeof(double)); }
  void add(uint64_t v) { add(&v, sizeof v); }
};

void report(const char *name, Engine e, double t)
{
  e.run_until(t);
  Hash h;
  h.add(e.positions());
  h.add(e.velocities());
  h.add(e.radii());
  const Counters c = e.counters();
  for (uint64_t v : {c.events, c.collisions, c.wall, c.lid, c.rebuilds, c.stale, c.tc_elastic})
    h.add(v);
  std::printf("%-28s %-36s %10llu collisions  %016llx\n", name, e.kernel().c_str(),
              static_cast<unsigned long long>(c.collisions), static_cast<unsigned long long>(h.h));
}

}    // namespace

int main()
{
  report("mono gas phi 0.70", Engine(gas_scene(1.0, 3), hex_lattice(40, 40, 0.70, 0.0, 5)), 5.0);
  report("polydisperse gas", Engine(gas_scene(1.0, 4), hex_lattice(40, 40, 0.65, 0.15, 6)), 5.0);
  Scene cool = gas_scene(1.0, 5);
  cool.restitution_grain = 0.8;
  report("inelastic gas with TC", Engine(cool, hex_lattice(30, 30, 0.5, 0.15, 7)), 5.0);
  BedSpec bed;
  bed.columns = 30;
  bed.layers = 16;
  bed.seed = 8;
  report("TC bed under a lid", Engine(lid_bed_scene(0.3), lattice_bed(bed)), 4.0);
  report("swimmer in a TC bed",
         Engine(with_swimmer(lid_bed_scene(0.3), 5.0, 1.0), swimmer_bed(30, 16, 5.0, 9)), 3.0);
  Scene floor;    // a floor and a lid, no gravity, a swimmer
  floor.lid = true;
  floor.temperature = 1.0;
  report("swimmer, floor, no gravity",
         Engine(with_swimmer(floor, 5.0, 1.0), swimmer_bed(30, 16, 5.0, 10)), 3.0);
  return 0;
}
