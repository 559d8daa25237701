/* ----------------------------------------------------------------------
   sandswim - event-driven engine (internal): neighbour lists: a grain's
   list and its special-body memberships, rebuilt at its shell exit; the
   swimmer disks' and the lid's member lists
   (core.h has the overview of the algorithm)
------------------------------------------------------------------------- */

#ifndef SANDSWIM_EDMD_NEIGHBOUR_LISTS_H
#define SANDSWIM_EDMD_NEIGHBOUR_LISTS_H

#include "driven.h"
#include "next_event.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace sandswim {
namespace edmd {

  /* ----------------------------------------------------------------------
   membership of grain i in the special bodies' lists (at its build position)
------------------------------------------------------------------------- */

  inline void special_membership(State &s, int i)
  {
    const double r = s.disk[i].r;
    if (!s.periodic_y) {
      if (s.aux[i].by - r - s.shell <= s.ywall)
        s.aux[i].flags |= NEAR_WALL;
      else
        s.aux[i].flags &= static_cast<uint8_t>(~NEAR_WALL);
    }
    if (s.lid) {
      if (s.aux[i].by + r + s.shell >= s.lid_Y - s.lid_shell)
        s.lidlist.add(i, s.aux);
      else
        s.lidlist.remove(i, s.aux);
    }
    if (s.sw.on) {
      for (int k = 0; k < 2; ++k) {
        const double dx = s.min_image_x(s.aux[i].bx - s.sw.bx[k]);
        const double dy = s.min_image_y(s.aux[i].by - s.sw.by[k]);
        const double lim = r + s.shell + s.sw.bR[k];
        if (dx * dx + dy * dy < lim * lim)
          s.swimlist[k].add(i, s.aux);
        else
          s.swimlist[k].remove(i, s.aux);
      }
    }
  }

  /* ----------------------------------------------------------------------
   membership of grain i in the driven disk's list (at its build position)
------------------------------------------------------------------------- */

  inline void driven_membership(State &s, int i)
  {
    const double dx = s.min_image_x(s.aux[i].bx - s.drv.bx);
    const double dy = s.min_image_y(s.aux[i].by - s.drv.by);
    const double lim = s.disk[i].r + s.shell + s.drv.bR;
    if (dx * dx + dy * dy < lim * lim)
      s.drvlist.add(i, s.aux);
    else
      s.drvlist.remove(i, s.aux);
  }

  /* ----------------------------------------------------------------------
   new neighbour list for grain i around its current position
------------------------------------------------------------------------- */

  template <class F> void build_list(State &s, int i)
  {
    const int32_t *li = &s.nb[static_cast<std::size_t>(i) * s.cap];
    for (int k = 0; k < s.aux[i].nnb; ++k) s.nb_remove(li[k], i);
    s.aux[i].nnb = 0;

    const double x = s.disk[i].x, y = s.disk[i].y;
    s.aux[i].bx = x;
    s.aux[i].by = y;
    const int col = s.cell_col(x), row = s.cell_row(y);
    const int c = row * s.ncx + col;
    if (c != s.cell[i]) {
      if (s.cell[i] >= 0) s.cell_remove(i);
      s.cell_insert(i, c);
    }
    int cols[3], rows[3];
    const int nc = s.columns_around(col, 1, cols);
    const int nr = s.rows_around(row, 1, rows);
    const double ri = s.disk[i].r + 2.0 * s.shell;
    for (int a = 0; a < nr; ++a)
      for (int b = 0; b < nc; ++b)
        for (int j = s.head[rows[a] * s.ncx + cols[b]]; j >= 0; j = s.aux[j].cnext) {
          if (j == i) continue;
          const double dx = s.min_image_x(s.aux[j].bx - x);
          const double dy = s.min_image_y(s.aux[j].by - y);
          const double lim = ri + static_cast<double>(s.aux[j].rb);
          if (dx * dx + dy * dy < lim * lim) {
            s.nb_add(i, j);
            s.nb_add(j, i);
          }
        }
    if (F::WALLS || F::SWIMMER) special_membership(s, i);
    if (F::DRIVEN) driven_membership(s, i);
  }

  /* ----------------------------------------------------------------------
   the grains whose bounding disks (radius r + shell) meet a special body's
   bounding disk of radius bR centred at (x, y): visit(j) for each, in the
   cells' order (the swimmer disks' and the driven disk's member lists)
------------------------------------------------------------------------- */

  template <class Visit>
  void grains_meeting(const State &s, double x, double y, double bR, Visit visit)
  {
    const double reach = bR + s.rmax + s.shell;
    const int rc = static_cast<int>(std::ceil(reach / s.csx)) + 1;
    const int rr = static_cast<int>(std::ceil(reach / s.csy)) + 1;
    std::vector<int> cols(static_cast<std::size_t>(std::max(s.ncx, 2 * rc + 1)));
    std::vector<int> rows(static_cast<std::size_t>(std::max(s.ncy, 2 * rr + 1)));
    const int nc = s.columns_around(s.cell_col(x), rc, cols.data());
    const int nr = s.rows_around(s.cell_row(y), rr, rows.data());
    for (int a = 0; a < nr; ++a)
      for (int b = 0; b < nc; ++b)
        for (int j = s.head[rows[a] * s.ncx + cols[b]]; j >= 0; j = s.aux[j].cnext) {
          const double dx = s.min_image_x(s.aux[j].bx - x);
          const double dy = s.min_image_y(s.aux[j].by - y);
          const double lim = s.disk[j].r + s.shell + bR;
          if (dx * dx + dy * dy < lim * lim) visit(j);
        }
  }

  template <class F> void rebuild_driven(State &s, int i);

  template <class F> void rebuild(State &s, int i)
  {
    if (F::DRIVEN && s.aux[i].kind == DRIVEN_DISK) {
      rebuild_driven<F>(s, i);
      return;
    }
    advance<F>(s, i);
    ++s.n_rebuild;
    if (F::SWIMMER && s.aux[i].kind != GRAIN) {
      // a swimmer disk: gather the grains whose bounding disks meet its own
      const int k = s.sw_index(i);
      Special &list = s.swimlist[k];
      list.clear(s.aux);
      const Disk &d = s.disk[i];
      s.sw.bx[k] = d.x;
      s.sw.by[k] = d.y;
      s.sw.bR[k] = d.r + s.sw.shell;
      grains_meeting(s, d.x, d.y, s.sw.bR[k], [&](int j) {
        list.add(j, s.aux);
      });
      predict<F>(s, i);
      return;
    }
    build_list<F>(s, i);
    predict<F>(s, i);
  }

  /* ----------------------------------------------------------------------
   the driven disk leaves its shell: to "now" in a straight line, then it
   gathers the grains whose bounding disks meet its own; a grain that was
   not a member yet predicts again (its event did not see the disk), the
   others keep theirs (the disk's trajectory never changes)
------------------------------------------------------------------------- */

  template <class F> void rebuild_driven(State &s, int i)
  {
    ++s.n_rebuild;
    Disk &d = s.disk[i];
    const double dt = s.now - d.t;
    d.x += d.vx * dt;
    d.y += d.vy * dt;
    d.t = s.now;
    s.wrap(d, i);
    if (F::WALLS) driven_check_walls(s);
    DrivenState &w = s.drv;
    w.bx = d.x;
    w.by = d.y;
    w.bR = d.r + w.shell;
    std::vector<uint8_t> keep(static_cast<std::size_t>(s.n), 0);
    std::vector<int32_t> fresh;
    grains_meeting(s, d.x, d.y, w.bR, [&](int j) {
      keep[j] = 1;
      if (!s.drvlist.has(j)) fresh.push_back(j);
    });
    const std::vector<int32_t> old = s.drvlist.members;
    for (int j : old)
      if (!keep[j]) s.drvlist.remove(j, s.aux);
    for (int j : fresh) {
      s.drvlist.add(j, s.aux);
      advance<F>(s, j);
      predict<F>(s, j);
    }
    predict_driven<F>(s, i);
  }

  template <class F> void rebuild_lid(State &s)
  {
    advance_lid<F>(s);
    ++s.n_rebuild;
    s.lidlist.clear(s.aux);
    s.lid_Y = s.lid_y;
    const double low = s.lid_Y - s.lid_shell;
    const int r0 = s.cell_row(low - 2.0 * (s.rmax + s.shell));
    for (int r = r0; r < s.ncy; ++r)
      for (int c = 0; c < s.ncx; ++c)
        for (int j = s.head[r * s.ncx + c]; j >= 0; j = s.aux[j].cnext)
          if (s.aux[j].by + s.disk[j].r + s.shell >= low) s.lidlist.add(j, s.aux);
    predict_lid<F>(s);
  }

}    // namespace edmd
}    // namespace sandswim

#endif
