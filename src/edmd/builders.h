/* ----------------------------------------------------------------------
   sandswim - event-driven engine: seeded starting configurations

   Hard-disk packings without overlaps, for tests, benchmarks and demos.
   (Settled beds for production come from the bed tool; these are for
   the engine's own checks.)
------------------------------------------------------------------------- */

#ifndef SANDSWIM_EDMD_BUILDERS_H
#define SANDSWIM_EDMD_BUILDERS_H

#include "data_file.h"
#include "scene.h"

#include <cstdint>

namespace sandswim {
namespace edmd {

  /* ----------------------------------------------------------------------
   the data file's density column for a disk of area density rho: LAMMPS'
   read_data takes m = density pi d^3/6 (its sphere rule, even in 2D), so
   the column 1.5 rho/d gives m = rho pi d^2/4 (the bed tool's convention,
   and what the default `mass_rule volume` reads back)
------------------------------------------------------------------------- */

  inline double sphere_density(double area_density, double diameter)
  {
    return data_density_for_area(area_density, diameter);    // src/model/stroke.h
  }

  /* ----------------------------------------------------------------------
   nx x ny triangular lattice (ny even) filling a box periodic in x and y
   at area fraction phi.  Diameters are uniform on 1 +- polydispersity
   (mean 1); where two lattice neighbours would overlap, a large disk
   trades places with a small one elsewhere.  Area density `density`,
   written as the column sphere_density(density, d).
------------------------------------------------------------------------- */

  DataFile hex_lattice(int nx, int ny, double phi, double polydispersity, uint64_t seed,
                       double density = 1.0);

  /* ----------------------------------------------------------------------
   a bed: `layers` rows of a triangular lattice of spacing `spacing`
   (>= largest diameter) on a floor at y = 0, box periodic in x with
   `columns` sites a row; optional swimmer disks (IDs 1 = anterior,
   2 = posterior, type 2) in the initial shape (L0-, D-, D+) along +x
   centred at (x, y), grains overlapping them removed.  Area densities
   (`density`, 0.68 for the swimmer) written as sphere_density() columns.
------------------------------------------------------------------------- */

  struct BedSpec {
    int columns = 40;
    int layers = 20;
    double spacing = 1.2;
    double polydispersity = 0.15;
    double density = 1.0;
    uint64_t seed = 1;
    bool swimmer = false;
    double dplus = 6.0;
    double swimmer_x = -1.0;    // default: the box centre
    double swimmer_y = -1.0;    // default: the bed's half height
    double clearance = 0.05;    // extra gap between the swimmer and the grains
  };

  DataFile lattice_bed(const BedSpec &spec);

  // lattice_bed with a swimmer of diameter dplus (the other fields default)
  DataFile swimmer_bed(int columns, int layers, double dplus, uint64_t seed);

  // the two swimmer disks alone (IDs 1, 2, type 2, density 0.68), at rest in
  // the initial shape along +x at the centre of a box 20 D+ wide and
  // height_per_dplus D+ high
  DataFile lone_swimmer(double dplus, double height_per_dplus = 4.0);

  /* ----------------------------------------------------------------------
   scenes for these configurations (the paper's defaults otherwise)
------------------------------------------------------------------------- */

  // an elastic gas, periodic in x and y, thermalised at `temperature`
  Scene gas_scene(double temperature, uint64_t seed);
  // the swimmer scenes' setting: gravity 1, the heavy lid, grains
  // thermalised at `temperature`
  Scene lid_bed_scene(double temperature);
  // the scene with the swimmer on atoms 1 and 2 (where lattice_bed puts it)
  Scene with_swimmer(Scene sc, double dplus, double period);

}    // namespace edmd
}    // namespace sandswim

#endif
