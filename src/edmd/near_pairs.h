/* ----------------------------------------------------------------------
   sandswim - event-driven engine (internal): every pair of disks that
   may touch, by a cell grid of its own (the setup's overlap checks and
   relaxation, and Engine::check_overlaps)
------------------------------------------------------------------------- */

#ifndef SANDSWIM_EDMD_NEAR_PAIRS_H
#define SANDSWIM_EDMD_NEAR_PAIRS_H

#include "state.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace sandswim {
namespace edmd {

  /* ----------------------------------------------------------------------
   every pair of disks that may touch at the current stored positions, and
   at least every pair of grains closer than `reach` (default 2 rmax): grains
   through a cell grid of cells no smaller than that, swimmer disks against
   all; f(i, j, distance)
------------------------------------------------------------------------- */

  template <class Fn> void for_each_near_pair(const State &s, Fn f, double reach = 0.0)
  {
    const int n = s.n;
    std::vector<double> x(n), y(n);
    for (int i = 0; i < n; ++i) {
      double vx, vy;
      s.body_at(i, s.now, x[i], y[i], vx, vy);
      if (x[i] >= s.Lx) x[i] -= s.Lx;
      if (x[i] < 0.0) x[i] += s.Lx;
      if (s.periodic_y) {
        if (y[i] >= s.Ly) y[i] -= s.Ly;
        if (y[i] < 0.0) y[i] += s.Ly;
      }
    }
    auto dist = [&](int i, int j) {
      const double dx = s.min_image_x(x[j] - x[i]), dy = s.min_image_y(y[j] - y[i]);
      return std::sqrt(dx * dx + dy * dy);
    };
    const double cmin = std::max(std::max(2.0 * s.rmax, reach), 1e-300);
    const int ncx = std::max(1, static_cast<int>(s.Lx / cmin));
    double ymin = 0.0, ymax = 0.0;
    for (int i = 0; i < n; ++i) {
      ymin = std::min(ymin, y[i]);
      ymax = std::max(ymax, y[i]);
    }
    const double H = s.periodic_y ? s.Ly : ymax - ymin + cmin;
    const double y0 = s.periodic_y ? 0.0 : ymin;
    const int ncy = std::max(1, std::min(static_cast<int>(H / cmin), 1 << 20));
    std::vector<std::vector<int>> cells(static_cast<std::size_t>(ncx) * ncy);
    for (int i = 0; i < n; ++i) {
      if (s.aux[i].kind != GRAIN) continue;
      const int cx = std::min(ncx - 1, std::max(0, static_cast<int>(x[i] / (s.Lx / ncx))));
      const int cy = std::min(ncy - 1, std::max(0, static_cast<int>((y[i] - y0) / (H / ncy))));
      cells[static_cast<std::size_t>(cy) * ncx + cx].push_back(i);
    }
    for (int cy = 0; cy < ncy; ++cy)
      for (int cx = 0; cx < ncx; ++cx) {
        int near[9], m = 0;
        for (int oy = -1; oy <= 1; ++oy)
          for (int ox = -1; ox <= 1; ++ox) {
            int ry = cy + oy;
            if (s.periodic_y) ry = (ry % ncy + ncy) % ncy;
            if (ry < 0 || ry >= ncy) continue;
            const int c = ry * ncx + ((cx + ox) % ncx + ncx) % ncx;
            if (std::find(near, near + m, c) == near + m) near[m++] = c;
          }
        for (int i : cells[static_cast<std::size_t>(cy) * ncx + cx])
          for (int a = 0; a < m; ++a)
            for (int j : cells[near[a]])
              if (j > i) f(i, j, dist(i, j));
      }
    for (int i = 0; i < n; ++i)
      if (s.aux[i].kind != GRAIN)
        for (int j = 0; j < n; ++j)
          if (j != i && (s.aux[j].kind == GRAIN || j > i)) f(i, j, dist(i, j));
  }

}    // namespace edmd
}    // namespace sandswim

#endif
