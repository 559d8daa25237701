/* ----------------------------------------------------------------------
   sandswim - event-driven engine: seeded starting configurations
------------------------------------------------------------------------- */

#include "builders.h"

#include "scene.h"
#include "stroke.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

namespace sandswim {
namespace edmd {

  namespace {

    double uniform(std::mt19937_64 &rng)
    {
      return (static_cast<double>(rng() >> 11) + 0.5) * (1.0 / 9007199254740992.0);
    }

  }    // namespace

  /* ---------------------------------------------------------------------- */

  DataFile hex_lattice(int nx, int ny, double phi, double polydispersity, uint64_t seed,
                       double density)
  {
    if (nx < 4 || ny < 4 || ny % 2 != 0)
      throw InputError("hex_lattice: need nx >= 4 and an even ny >= 4");
    if (!(phi > 0.0 && phi < 0.9069)) throw InputError("hex_lattice: phi must be in (0, 0.9069)");
    if (polydispersity < 0.0 || polydispersity >= 1.0)
      throw InputError("hex_lattice: polydispersity must be in [0, 1)");
    const int n = nx * ny;
    std::mt19937_64 rng(seed);
    std::vector<double> dia(n);
    double area = 0.0;
    for (int i = 0; i < n; ++i) {
      dia[i] = 1.0 + polydispersity * (2.0 * uniform(rng) - 1.0);
      area += M_PI * dia[i] * dia[i] / 4.0;
    }
    // spacing a from phi = area / (nx a * ny a sqrt(3)/2)
    const double a = std::sqrt(area / (phi * nx * ny * std::sqrt(3.0) / 2.0));
    const double h = a * std::sqrt(3.0) / 2.0;
    auto site = [&](int k, double &x, double &y) {
      const int ix = k % nx, iy = k / nx;
      x = (ix + 0.5 * (iy % 2) + 0.25) * a;
      y = (iy + 0.5) * h;
    };
    // the six lattice neighbours of site k
    auto neighbours = [&](int k, int out[6]) {
      const int ix = k % nx, iy = k / nx;
      const int odd = iy % 2;
      const int dxs[2][6][2] = {{{1, 0}, {-1, 0}, {0, 1}, {-1, 1}, {0, -1}, {-1, -1}},
                                {{1, 0}, {-1, 0}, {0, 1}, {1, 1}, {0, -1}, {1, -1}}};
      for (int m = 0; m < 6; ++m) {
        const int jx = ((ix + dxs[odd][m][0]) % nx + nx) % nx;
        const int jy = ((iy + dxs[odd][m][1]) % ny + ny) % ny;
        out[m] = jy * nx + jx;
      }
    };
    const double limit = 2.0 * a * (1.0 - 1e-6);
    for (int sweep = 0; sweep < 1000; ++sweep) {
      bool clean = true;
      for (int k = 0; k < n; ++k) {
        int nb[6];
        neighbours(k, nb);
        for (int m = 0; m < 6; ++m)
          if (dia[k] + dia[nb[m]] > limit) {
            clean = false;
            // trade the larger of the two with a random disk that fits both places
            const int big = dia[k] > dia[nb[m]] ? k : nb[m];
            const int other = std::uniform_int_distribution<int>(0, n - 1)(rng);
            std::swap(dia[big], dia[other]);
          }
      }
      if (clean) break;
      if (sweep == 999)
        throw InputError("hex_lattice: phi " + std::to_string(phi) +
                         " too dense for this "
                         "polydispersity on a lattice");
    }
    DataFile d;
    d.xlo = 0.0;
    d.xhi = nx * a;
    d.ylo = 0.0;
    d.yhi = ny * h;
    for (int k = 0; k < n; ++k) {
      double x, y;
      site(k, x, y);
      d.id.push_back(k + 1);
      d.type.push_back(1);
      d.diameter.push_back(dia[k]);
      d.density.push_back(sphere_density(density, dia[k]));
      d.x.push_back(std::fmod(x, d.xhi));
      d.y.push_back(y);
      d.ix.push_back(0);
      d.iy.push_back(0);
    }
    d.vx.assign(n, 0.0);
    d.vy.assign(n, 0.0);
    return d;
  }

  /* ---------------------------------------------------------------------- */

  DataFile lattice_bed(const BedSpec &spec)
  {
    const double a = spec.spacing;
    const double dmax = 1.0 + spec.polydispersity;
    if (spec.columns < 4 || spec.layers < 1)
      throw InputError("lattice_bed: need columns >= 4, layers >= 1");
    if (!(a >= dmax))
      throw InputError("lattice_bed: spacing must be at least the largest diameter");
    const double h = a * std::sqrt(3.0) / 2.0;
    std::mt19937_64 rng(spec.seed);
    DataFile d;
    d.xlo = 0.0;
    d.xhi = spec.columns * a;
    d.ylo = 0.0;
    d.yhi = dmax + spec.layers * h + 2.0;
    const StrokeParams p = StrokeParams::paper(spec.dplus, 1.0);
    double ax = 0.0, ay = 0.0, px = 0.0, py = 0.0;
    if (spec.swimmer) {
      const double cx = spec.swimmer_x >= 0.0 ? spec.swimmer_x : 0.5 * d.xhi;
      const double cy = spec.swimmer_y >= 0.0 ? spec.swimmer_y : 0.5 * (dmax + spec.layers * h);
      ax = cx + 0.5 * p.lminus;
      px = cx - 0.5 * p.lminus;
      ay = py = cy;
      if (cy - 0.5 * p.dplus < 0.0)
        throw InputError("lattice_bed: the swimmer does not fit above the floor");
      d.id = {1, 2};
      d.type = {2, 2};
      d.diameter = {p.dminus, p.dplus};
      d.density = {sphere_density(PaperDefaults::SWIMMER_DENSITY, p.dminus),
                   sphere_density(PaperDefaults::SWIMMER_DENSITY, p.dplus)};
      d.x = {std::fmod(ax + d.xhi, d.xhi), std::fmod(px + d.xhi, d.xhi)};
      d.y = {ay, py};
    }
    long next = spec.swimmer ? 3 : 1;
    for (int row = 0; row < spec.layers; ++row)
      for (int col = 0; col < spec.columns; ++col) {
        const double x = (col + 0.5 * (row % 2) + 0.25) * a;
        const double y = 0.5 * dmax + row * h;
        const double dia = 1.0 + spec.polydispersity * (2.0 * uniform(rng) - 1.0);
        if (spec.swimmer) {
          bool hit = false;
          const double cxs[2] = {ax, px}, rs[2] = {0.5 * p.dminus, 0.5 * p.dplus};
          for (int k = 0; k < 2; ++k) {
            double dx = x - cxs[k];
            dx -= d.xhi * std::round(dx / d.xhi);
            const double dy = y - ay;
            const double lim = rs[k] + 0.5 * dia + spec.clearance;
            if (dx * dx + dy * dy < lim * lim) hit = true;
          }
          if (hit) continue;
        }
        d.id.push_back(next++);
        d.type.push_back(1);
        d.diameter.push_back(dia);
        d.density.push_back(sphere_density(spec.density, dia));
        d.x.push_back(std::fmod(x, d.xhi));
        d.y.push_back(y);
      }
    d.ix.assign(d.id.size(), 0);
    d.iy.assign(d.id.size(), 0);
    d.vx.assign(d.id.size(), 0.0);
    d.vy.assign(d.id.size(), 0.0);
    return d;
  }

  DataFile swimmer_bed(int columns, int layers, double dplus, uint64_t seed)
  {
    BedSpec b;
    b.columns = columns;
    b.layers = layers;
    b.swimmer = true;
    b.dplus = dplus;
    b.seed = seed;
    return lattice_bed(b);
  }

  Scene gas_scene(double temperature, uint64_t seed)
  {
    Scene sc;
    sc.periodic_y = true;
    sc.restitution_grain = 1.0;
    sc.temperature = temperature;
    sc.seed = seed;
    return sc;
  }

  Scene lid_bed_scene(double temperature)
  {
    Scene sc;
    sc.gravity = 1.0;
    sc.lid = true;
    sc.temperature = temperature;
    return sc;
  }

  Scene with_swimmer(Scene sc, double dplus, double period)
  {
    sc.swimmer = true;
    sc.anterior = 1;
    sc.posterior = 2;
    sc.stroke.dplus = dplus;
    sc.stroke.period = period;
    return sc;
  }

  /* ---------------------------------------------------------------------- */

  DataFile lone_swimmer(double dplus, double height_per_dplus)
  {
    const StrokeParams p = StrokeParams::paper(dplus, 1.0);
    DataFile d;
    d.xlo = 0.0;
    d.xhi = 20.0 * dplus;
    d.ylo = 0.0;
    d.yhi = height_per_dplus * dplus;
    d.id = {1, 2};
    d.type = {2, 2};
    d.diameter = {p.dminus, p.dplus};
    d.density = {sphere_density(PaperDefaults::SWIMMER_DENSITY, p.dminus),
                 sphere_density(PaperDefaults::SWIMMER_DENSITY, p.dplus)};
    d.x = {0.5 * d.xhi + 0.5 * p.lminus, 0.5 * d.xhi - 0.5 * p.lminus};
    d.y = {0.5 * d.yhi, 0.5 * d.yhi};
    d.vx = {0.0, 0.0};
    d.vy = {0.0, 0.0};
    return d;
  }

}    // namespace edmd
}    // namespace sandswim
