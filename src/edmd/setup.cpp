/* ----------------------------------------------------------------------
   sandswim - event-driven engine: the setup, from a scene and the disks
   of a data file, in named steps (Engine::setup at the end)

   one concept: the engine's setup, each of its 15 steps a function here
   (placing the disks, the walls, the lid, the swimmer, the driven disk,
   the cells and lists, the first predictions); split across files, a
   step would be read away from the order Engine::setup calls them in.
------------------------------------------------------------------------- */

#include "edmd.h"

#include "core.h"
#include "messages.h"
#include "near_pairs.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace sandswim {
namespace edmd {

  // the general kernels: walls, swimmer and dissipation compiled in, each
  // switched by the scene at run time (the setup's lists and first events)
  using GeneralFlat = Features<false, true, true, true>;
  using GeneralGravity = Features<true, true, true, true>;

  namespace {

    std::string num(double v)
    {
      return message_number(v);
    }

    /* ----------------------------------------------------------------------
   standard normal deviates that do not depend on the C++ library
   (Box-Muller on a 64-bit Mersenne twister)
------------------------------------------------------------------------- */

    struct Normal {
      std::mt19937_64 rng;
      bool have = false;
      double spare = 0.0;
      explicit Normal(uint64_t seed) : rng(seed) {}
      double uniform()
      {
        return (static_cast<double>(rng() >> 11) + 0.5) * (1.0 / 9007199254740992.0);
      }
      double operator()()
      {
        if (have) {
          have = false;
          return spare;
        }
        const double u1 = uniform(), u2 = uniform();
        const double rad = std::sqrt(-2.0 * std::log(u1));
        spare = rad * std::sin(2.0 * M_PI * u2);
        have = true;
        return rad * std::cos(2.0 * M_PI * u2);
      }
    };

    /* ----------------------------------------------------------------------
   initial_overlap relax: move the grains (radii kept; the swimmer disks
   and the floor stay put) down the gradient of the overlap energy
   sum delta^2 / 2, each overlapping pair pushed apart by a quarter of its
   overlap a sweep, until no overlap is left beyond `tolerance` (relative
   to the contact distance) or the largest one stops shrinking.  The lid
   does not push back: the bed may expand upward, and the lid is raised at
   the end to clear the highest disk.  What is left (a periodic packing
   denser than hard disks can be) the uniform shrink after it removes.
   Returns a line for the log.
------------------------------------------------------------------------- */

    std::string relax_overlaps(State &s, double tolerance)
    {
      const int n = s.n;
      // the grains are pushed to contact distances GAP longer than touching and
      // the relaxation ends when every pair is at least GAP/2 apart: no contact
      // starts in overlap, not even by round-off
      constexpr double GAP = 1e-8;
      constexpr int MAX_STEPS = 20000;
      // FIRE (Bitzek et al., PRL 97, 170201 (2006)) on unit masses and unit
      // stiffness: the standard parameters, dt in units of 1/sqrt(k/m)
      constexpr double DT0 = 0.1, DT_MAX = 0.5, ALPHA0 = 0.1, F_INC = 1.1, F_DEC = 0.5,
                       F_ALPHA = 0.99;
      constexpr int N_MIN = 5;
      const double skin = 0.5 * s.rmin;
      // pairs that may come to touch while no grain has moved more than skin / 2
      std::vector<std::pair<int, int>> pairs;
      std::vector<double> x0(n), y0(n);
      auto gather = [&]() {
        pairs.clear();
        for_each_near_pair(
            s,
            [&](int i, int j, double dist) {
              if (s.aux[i].kind != GRAIN && s.aux[j].kind != GRAIN) return;
              if (dist < s.disk[i].r + s.disk[j].r + skin) pairs.emplace_back(i, j);
            },
            2.0 * s.rmax + skin);
        for (int i = 0; i < n; ++i) {
          x0[i] = s.disk[i].x;
          y0[i] = s.disk[i].y;
        }
      };
      gather();
      const std::vector<double> xs = x0, ys = y0;    // the start, for the log
      std::vector<double> fx(n), fy(n), vx(n, 0.0), vy(n, 0.0);
      // forces -grad sum delta^2/2 on the grains (swimmer disks and floor fixed);
      // returns the worst overlap (pairs: of the contact distance; floor: of the
      // radius) and names its disks (worst_j = -1: the floor)
      int worst_i = -1, worst_j = -1;
      auto forces = [&]() {
        std::fill(fx.begin(), fx.end(), 0.0);
        std::fill(fy.begin(), fy.end(), 0.0);
        double worst = 0.0;
        for (const auto &pr : pairs) {
          const int i = pr.first, j = pr.second;
          const Disk &a = s.disk[i], &b = s.disk[j];
          const double rx = s.min_image_x(b.x - a.x), ry = s.min_image_y(b.y - a.y);
          const double dist = std::sqrt(rx * rx + ry * ry);
          const double sig = (a.r + b.r) * (1.0 + GAP);
          const double delta = sig - dist;
          if (!(delta > 0.0)) continue;
          if (delta / sig > worst) {
            worst = delta / sig;
            worst_i = i;
            worst_j = j;
          }
          // concentric disks: apart along y, j up
          const double ux = dist > 0.0 ? delta * rx / dist : 0.0;
          const double uy = dist > 0.0 ? delta * ry / dist : delta;
          fx[i] -= ux;
          fy[i] -= uy;
          fx[j] += ux;
          fy[j] += uy;
        }
        for (int i = 0; i < n; ++i) {
          if (s.aux[i].kind != GRAIN) {
            fx[i] = fy[i] = 0.0;
            continue;
          }
          const Disk &d = s.disk[i];
          const double below = s.periodic_y ? 0.0 : s.ywall - (d.y - d.r * (1.0 + GAP));
          if (below > 0.0) {
            if (below / d.r > worst) {
              worst = below / d.r;
              worst_i = i;
              worst_j = -1;
            }
            fy[i] += below;
          }
        }
        return worst;
      };
      double dt = DT0, alpha = ALPHA0;
      int since_negative = 0, step = 0;
      const double first = forces();
      double worst = first, best_seen = first;
      int since_better = 0;
      for (; step < MAX_STEPS && worst > 0.5 * GAP; ++step) {
        // a jammed remainder (denser than hard disks can be) stops improving
        if (worst < best_seen * (1.0 - 1e-3)) {
          best_seen = worst;
          since_better = 0;
        } else if (++since_better > 1000) {
          break;
        }
        double P = 0.0, vv = 0.0, ff = 0.0;
        for (int i = 0; i < n; ++i) {
          P += fx[i] * vx[i] + fy[i] * vy[i];
          vv += vx[i] * vx[i] + vy[i] * vy[i];
          ff += fx[i] * fx[i] + fy[i] * fy[i];
        }
        if (P > 0.0) {
          const double mix = ff > 0.0 ? alpha * std::sqrt(vv / ff) : 0.0;
          for (int i = 0; i < n; ++i) {
            vx[i] = (1.0 - alpha) * vx[i] + mix * fx[i];
            vy[i] = (1.0 - alpha) * vy[i] + mix * fy[i];
          }
          if (++since_negative > N_MIN) {
            dt = std::min(dt * F_INC, DT_MAX);
            alpha *= F_ALPHA;
          }
        } else {
          std::fill(vx.begin(), vx.end(), 0.0);
          std::fill(vy.begin(), vy.end(), 0.0);
          dt *= F_DEC;
          alpha = ALPHA0;
          since_negative = 0;
        }
        double moved = 0.0;
        for (int i = 0; i < n; ++i) {
          if (s.aux[i].kind != GRAIN) continue;
          vx[i] += dt * fx[i];
          vy[i] += dt * fy[i];
          Disk &d = s.disk[i];
          d.x += dt * vx[i];
          d.y += dt * vy[i];
          s.wrap(d, i);    // as advance() does: unwrapped() stays right
          const double mx = s.min_image_x(d.x - x0[i]), my = s.min_image_y(d.y - y0[i]);
          moved = std::max(moved, mx * mx + my * my);
        }
        if (std::sqrt(moved) > 0.5 * skin) gather();
        worst = forces();
      }
      double max_move = 0.0;
      for (int i = 0; i < n; ++i) {
        const double mx = s.min_image_x(s.disk[i].x - xs[i]),
                     my = s.min_image_y(s.disk[i].y - ys[i]);
        max_move = std::max(max_move, std::sqrt(mx * mx + my * my));
      }
      // the lid rises to clear the highest grain: the bed may expand upward (a
      // swimmer disk above the lid is still refused by the setup's check)
      std::string lid;
      if (s.lid) {
        double top = -1e300;
        for (int i = 0; i < n; ++i)
          if (s.aux[i].kind == GRAIN) top = std::max(top, s.disk[i].y + s.disk[i].r);
        top += GAP * s.rmax;
        if (top > s.lid_y) {
          lid = ", lid raised by " + num(top - s.lid_y);
          s.lid_y = top;
        }
      }
      // what is left beyond the tolerance, with the disks (or floor) it is between
      const double left_overlap = worst - GAP;
      std::string left = "none";
      if (left_overlap > tolerance) {
        left = num(left_overlap) + " between atom " + std::to_string(s.id[worst_i]) +
            (worst_j >= 0 ? " and atom " + std::to_string(s.id[worst_j]) : " and the floor") +
            " (wedged, or a packing denser than hard disks can be: the shrink takes it)";
      }
      return "initial_overlap relax: " + std::to_string(step) + " FIRE steps, worst overlap " +
          num(std::max(0.0, first - GAP)) +
          " (pairs: of the contact distance; floor: of the radius) -> " + left +
          "; grains moved up to " + num(max_move) + lid + "\n";
    }

    template <class F> void init_events(State &s)
    {
      s.calendar.reset(s.nslot, NEVER);
      for (int i = 0; i < s.n; ++i) {
        s.disk[i].type = EV_NONE;
        s.disk[i].partner = -1;
        s.disk[i].pcount = 0u;
      }
      s.sev.assign(2, Event{NEVER, EV_NONE, -1, 0u, 0u});
      for (int i = 0; i < s.n; ++i) predict<F>(s, i);
      if (F::WALLS && s.lid) predict_lid<F>(s);
      if (F::SWIMMER && s.sw.on) predict_clock(s);
    }

    /* ----------------------------------------------------------------------
   the scene's checks, the box, the walls, restitutions and watchdog
   bounds; the per-disk tables sized
------------------------------------------------------------------------- */

    void set_box_and_physics(State &s, const Scene &sc, const DataFile &data)
    {
      const std::string why = sc.problem();
      if (!why.empty()) throw InputError("scene: " + why);
      const int n = static_cast<int>(data.size());
      if (n == 0) throw InputError("the data file has no atoms");
      s.n = n;
      s.LID = n;
      s.CLOCK = n + 1;
      s.nslot = n + 2;
      s.xlo = data.xlo;
      s.ylo = data.ylo;
      s.zlo = data.zlo;
      s.zhi = data.zhi;
      s.Lx = data.xhi - data.xlo;
      s.hLx = 0.5 * s.Lx;
      s.periodic_y = sc.periodic_y;
      s.Ly = data.yhi - data.ylo;
      s.hLy = 0.5 * s.Ly;
      s.ywall = (sc.wall_bottom_set ? sc.wall_bottom : data.ylo) - data.ylo;
      s.g = sc.gravity;
      s.e_gg = sc.restitution_grain;
      s.e_sg = sc.restitution_swimmer;
      s.e_wall = sc.restitution_wall;
      s.e_lid = sc.lid_restitution;
      s.tc = sc.tc;
      s.v_elastic = sc.elastic_below;
      s.wd_window = sc.watchdog_window;
      s.wd_max = static_cast<uint32_t>(sc.watchdog_events);

      s.disk.assign(n, Disk{});
      s.id = data.id;
      s.type.assign(data.type.begin(), data.type.end());
      s.aux.assign(n, Aux{});    // grains (kind 0), no flags
      s.imgx.assign(n, 0);
      s.imgy.assign(n, 0);
      s.cold.assign(n, Cold{0.0, -1.0e300, -1.0e300, 0u, 0u});
      s.sev.assign(2, Event{NEVER, EV_NONE, -1, 0u, 0u});
      s.scount.assign(2, 0u);
    }

    /* ----------------------------------------------------------------------
   the swimmer's atoms, stroke and start rule; its disks must be in the
   stroke's start shape (anterior D-, posterior D+)
------------------------------------------------------------------------- */

    void find_swimmer(State &s, const Scene &sc, const DataFile &data)
    {
      const int n = s.n;
      SwimmerState &w = s.sw;
      w.on = sc.swimmer;
      if (w.on) {
        for (int k = 0; k < 2; ++k) {
          const long want = k == 0 ? sc.anterior : sc.posterior;
          for (int i = 0; i < n; ++i)
            if (s.id[i] == want) w.disk[k] = i;
          if (w.disk[k] < 0)
            throw InputError(std::string("swimmer: ") + (k == 0 ? "anterior" : "posterior") +
                             " atom ID " + std::to_string(want) + " is not in the data file");
          s.aux[w.disk[k]].kind = k == 0 ? ANTERIOR : POSTERIOR;
        }
        w.params = sc.stroke_params();
        // the model's start rule: not before the time of the run that first
        // drives the swimmer (here the setup's, 0)
        const std::string late = stroke_start_problem(sc.start, 0.0);
        if (!late.empty()) throw InputError("swimmer: " + late);
        w.start = sc.start;
        w.K = sc.bond_k;
        w.density = sc.swimmer_density;
        w.mass_area = sc.swimmer_mass == SwimmerMass::AREA;
        const double want_d[2] = {w.params.dminus, w.params.dplus};
        for (int k = 0; k < 2; ++k) {
          const int i = w.disk[k];
          if (std::fabs(data.diameter[i] - want_d[k]) > 1e-9 * want_d[k])
            throw InputError(
                std::string("swimmer: ") + (k == 0 ? "anterior" : "posterior") + " atom " +
                std::to_string(s.id[i]) + " has diameter " + num(data.diameter[i]) +
                " in the data file, but the stroke starts at " + (k == 0 ? "D- = " : "D+ = ") +
                num(want_d[k]) + " (anterior D-, posterior D+)");
        }
      }
    }

    /* ----------------------------------------------------------------------
   the driven disk's atom (scene key driven)
------------------------------------------------------------------------- */

    void find_driven(State &s, const Scene &sc)
    {
      DrivenState &w = s.drv;
      w.on = sc.driven >= 0;
      s.drvlist.init(s.n, NEAR_D);
      if (!w.on) return;
      for (int i = 0; i < s.n; ++i)
        if (s.id[i] == sc.driven) w.disk = i;
      if (w.disk < 0)
        throw InputError("driven: atom ID " + std::to_string(sc.driven) +
                         " is not in the data file");
      s.aux[w.disk].kind = DRIVEN_DISK;
      w.vx = sc.driven_vx;
      w.vy = sc.driven_vy;
    }

    /* ----------------------------------------------------------------------
   positions in the box, radii, and masses: grains by the data file's
   density rule, swimmer disks by the model's swimmer mass rule
------------------------------------------------------------------------- */

    void place_disks(State &s, const Scene &sc, const DataFile &data)
    {
      const int n = s.n;
      SwimmerState &w = s.sw;
      const double tol_x = 1e-9 * s.Lx;
      for (int i = 0; i < n; ++i) {
        Disk &d = s.disk[i];
        Cold &c = s.cold[i];
        d.r = 0.5 * data.diameter[i];
        d.count = 0u;
        d.partner = -1;
        d.pcount = 0u;
        d.type = EV_NONE;
        const double dia = data.diameter[i];
        // grains (and the driven disk) by the data file's density rule;
        // swimmer disks by the model's swimmer mass rule (FIXED: the start
        // shape's, not the file's)
        c.m = s.fixed_radius(i)
            ? data_file_mass(sc.mass_rule, data.density[i], dia)
            : swimmer_disk_mass(sc.swimmer_mass, w.density, w.params, s.sw_index(i), dia, 2);
        double x = data.x[i] - s.xlo;
        if (x < -tol_x || x > s.Lx + tol_x)
          throw InputError("atom " + std::to_string(s.id[i]) + " at x = " + num(data.x[i]) +
                           " is outside the periodic box [" + num(data.xlo) + ", " + num(data.xhi) +
                           ")");
        if (x >= s.Lx) x -= s.Lx;
        if (x < 0.0) x += s.Lx;
        if (x >= s.Lx) x = 0.0;
        double y = data.y[i] - s.ylo;
        if (s.periodic_y) {
          const double tol_y = 1e-9 * s.Ly;
          if (y < -tol_y || y > s.Ly + tol_y)
            throw InputError("atom " + std::to_string(s.id[i]) + " at y = " + num(data.y[i]) +
                             " is outside the periodic box [" + num(data.ylo) + ", " +
                             num(data.yhi) + ")");
          if (y >= s.Ly) y -= s.Ly;
          if (y < 0.0) y += s.Ly;
          if (y >= s.Ly) y = 0.0;
        } else if (y > s.Ly + 1e-9 * s.Ly) {
          // the box holds the atoms in both engines (LAMMPS' read_data too)
          throw InputError("atom " + std::to_string(s.id[i]) + " at y = " + num(data.y[i]) +
                           " is above the data file's box (ylo yhi " + num(data.ylo) + " " +
                           num(data.yhi) + "): raise yhi in the data file");
        }
        d.x = x;
        d.y = y;
        d.vx = data.vx[i];
        d.vy = data.vy[i];
        d.t = 0.0;
        c.tlast = -1.0e300;
        if (i < static_cast<int>(data.ix.size())) s.imgx[i] = data.ix[i];
        if (i < static_cast<int>(data.iy.size()) && s.periodic_y) s.imgy[i] = data.iy[i];
      }
    }

    /* ----------------------------------------------------------------------
   the heavy lid: at lid_height, or touching the highest disk
------------------------------------------------------------------------- */

    void place_lid(State &s, const Scene &sc)
    {
      s.lid = sc.lid;
      if (s.lid) {
        double top = -1.0e300;
        for (const Disk &d : s.disk) top = std::max(top, d.y + d.r);
        s.lid_y = sc.lid_height_set ? sc.lid_height - s.ylo : top;
        s.lid_vy = sc.lid_velocity;
        s.lid_t = 0.0;
        s.lid_mass = sc.lid_density * s.Lx;
        if (s.lid_y <= s.ywall)
          throw InputError("lid_height " + num(s.lid_y + s.ylo) + " must be above the floor at " +
                           num(s.ywall + s.ylo));
        if (sc.lid_height_set && s.lid_y > s.Ly + 1e-9 * s.Ly)
          throw InputError("lid_height " + num(s.lid_y + s.ylo) +
                           " is above the data file's box (ylo yhi " + num(s.ylo) + " " +
                           num(s.ylo + s.Ly) + "): the lid must start inside the box");
      }
    }

    /* ----------------------------------------------------------------------
   the grains' radius range; returns their mean diameter
------------------------------------------------------------------------- */

    double grain_radii(State &s)
    {
      const int n = s.n;
      SwimmerState &w = s.sw;
      double rsum = 0.0;
      int ngrain = 0;
      s.rmax = 0.0;
      s.rmin = 1.0e300;
      for (int i = 0; i < n; ++i)
        if (s.aux[i].kind == GRAIN) {
          s.rmax = std::max(s.rmax, s.disk[i].r);
          s.rmin = std::min(s.rmin, s.disk[i].r);
          rsum += s.disk[i].r;
          ++ngrain;
        }
      if (ngrain == 0) {
        s.rmax = s.rmin = 0.5 * (w.on ? w.params.dminus : 1.0);
        rsum = s.rmax;
        ngrain = 1;
      }
      return 2.0 * rsum / ngrain;
    }

    /* ----------------------------------------------------------------------
   initial overlaps: name the worst, or (initial_overlap shrink, relax)
   move the grains apart and shrink them uniformly
------------------------------------------------------------------------- */

    void resolve_initial_overlaps(State &s, const Scene &sc, const DataFile &data)
    {
      const int n = s.n;
      const bool repair = sc.initial_overlap != "error";
      if (sc.initial_overlap == "relax") s.log += relax_overlaps(s, sc.overlap_tolerance);
      for (int pass = 0; pass < 2; ++pass) {
        OverlapReport rep;
        double factor = 1.0;
        for_each_near_pair(s, [&](int i, int j, double dist) {
          const double sig = s.disk[i].r + s.disk[j].r;
          const double ov = (sig - dist) / sig;
          if (ov > rep.worst) {
            rep.worst = ov;
            rep.id_a = s.id[i];
            rep.id_b = s.id[j];
          }
          if (!(ov > sc.overlap_tolerance)) return;
          ++rep.pairs;
          if (s.aux[i].kind != GRAIN && s.aux[j].kind != GRAIN)
            throw InputError("the two swimmer disks overlap: atoms " + std::to_string(s.id[i]) +
                             " and " + std::to_string(s.id[j]));
          if (s.aux[i].kind == GRAIN && s.aux[j].kind == GRAIN) {
            factor = std::min(factor, dist / sig);
          } else {
            const int gi = s.aux[i].kind == GRAIN ? i : j;
            factor = std::min(factor, (dist - (sig - s.disk[gi].r)) / s.disk[gi].r);
          }
        });
        for (int i = 0; i < n; ++i) {
          const Disk &d = s.disk[i];
          const bool below = !s.periodic_y && d.y - d.r < s.ywall - sc.overlap_tolerance * d.r;
          const bool above = s.lid && d.y + d.r > s.lid_y + sc.overlap_tolerance * d.r;
          if (!below && !above) continue;
          if (s.aux[i].kind != GRAIN || !repair)
            throw InputError("atom " + std::to_string(s.id[i]) + " at y = " + num(d.y + s.ylo) +
                             " with radius " + num(d.r) +
                             (below ? " reaches below the floor at y = " + num(s.ywall + s.ylo)
                                    : " reaches above the lid at y = " + num(s.lid_y + s.ylo)));
          ++rep.pairs;
          factor = std::min(factor, below ? (d.y - s.ywall) / d.r : (s.lid_y - d.y) / d.r);
        }
        if (rep.pairs == 0) break;
        if (!repair || pass == 1) {
          std::ostringstream o;
          o << "initial overlap: atoms " << rep.id_a << " and " << rep.id_b << " overlap by "
            << num(rep.worst) << " of their contact distance (" << rep.pairs
            << " overlapping pairs in all, tolerance " << num(sc.overlap_tolerance)
            << "); fix the data file or set 'initial_overlap relax' (or shrink)";
          throw InputError(o.str());
        }
        if (!(factor > 0.5))
          throw InputError("initial_overlap shrink would scale grain diameters by " + num(factor) +
                           " (worst pair: atoms " + std::to_string(rep.id_a) + " and " +
                           std::to_string(rep.id_b) +
                           "); the data file is not a hard-disk packing");
        factor *= 1.0 - 1e-9;
        for (int i = 0; i < n; ++i)
          if (s.aux[i].kind == GRAIN) {
            Disk &d = s.disk[i];
            d.r *= factor;
            // the disk keeps its area density: its mass follows its area
            const double dia = 2.0 * d.r;
            s.cold[i].m = sc.mass_rule == DataDensity::AREA
                ? data_file_mass(DataDensity::AREA, data.density[i], dia)
                : s.cold[i].m * factor * factor;
          }
        s.rmax *= factor;
        s.rmin *= factor;
        s.log += "initial_overlap shrink: grain diameters scaled by " + num(factor) +
            " (worst overlap " + num(rep.worst) + ", atoms " + std::to_string(rep.id_a) + " and " +
            std::to_string(rep.id_b) + ")\n";
      }
    }

    /* ----------------------------------------------------------------------
   Maxwell velocities at the scene's temperature (zero momentum, KE = N T)
------------------------------------------------------------------------- */

    void draw_velocities(State &s, const Scene &sc)
    {
      const int n = s.n;
      if (sc.temperature >= 0.0) {
        Normal gauss(sc.seed);
        double px = 0.0, py = 0.0, mt = 0.0;
        for (int i = 0; i < n; ++i) {
          if (s.aux[i].kind == DRIVEN_DISK) continue;    // its velocity is the scene's
          Disk &d = s.disk[i];
          const double m = s.cold[i].m;
          const double sd = std::sqrt(sc.temperature / m);
          d.vx = sd * gauss();
          d.vy = sd * gauss();
          px += m * d.vx;
          py += m * d.vy;
          mt += m;
        }
        double ke = 0.0;
        int free = 0;
        for (int i = 0; i < n; ++i) {
          if (s.aux[i].kind == DRIVEN_DISK) continue;
          Disk &d = s.disk[i];
          d.vx -= px / mt;
          d.vy -= py / mt;
          ke += 0.5 * s.cold[i].m * (d.vx * d.vx + d.vy * d.vy);
          ++free;
        }
        if (ke > 0.0) {
          const double scale = std::sqrt(sc.temperature * free / ke);
          for (int i = 0; i < n; ++i) {
            if (s.aux[i].kind == DRIVEN_DISK) continue;
            s.disk[i].vx *= scale;
            s.disk[i].vy *= scale;
          }
        }
      }
    }

    /* ----------------------------------------------------------------------
   a disk at rest on the floor under gravity cannot be simulated
------------------------------------------------------------------------- */

    void refuse_resting_disks(State &s)
    {
      const int n = s.n;
      if (s.g > 0.0 && !s.periodic_y)
        for (int i = 0; i < n; ++i) {
          const Disk &d = s.disk[i];
          if (s.aux[i].kind == DRIVEN_DISK) continue;    // no floor events (driven_check_walls)
          if (d.y - d.r - s.ywall <= 0.0 && d.vy == 0.0)
            throw InputError("atom " + std::to_string(s.id[i]) + " at y = " + num(d.y + s.ylo) +
                             " with radius " + num(d.r) +
                             " rests on the floor at y = " + num(s.ywall + s.ylo) +
                             " with vertical velocity 0 under gravity: a hard disk cannot rest on "
                             "a floor (it would collide with it infinitely often); give the disks "
                             "velocities ('temperature T') or lift it off the floor");
        }
    }

    /* ----------------------------------------------------------------------
   the neighbour-list shells of grains, swimmer disks and the lid
------------------------------------------------------------------------- */

    void choose_shells(State &s, const Scene &sc, double dmean)
    {
      SwimmerState &w = s.sw;
      // a shell is a distance a disk travels between two events of its
      // neighbour list: a vanishing one makes a run that never advances
      const std::pair<const char *, double> shells[] = {{"shell", sc.shell},
                                                        {"swimmer_shell", sc.swimmer_shell},
                                                        {"lid_shell", sc.lid_shell},
                                                        {"driven_shell", sc.driven_shell}};
      for (const auto &ks : shells)
        if (ks.second > 0.0 && ks.second < 1.0e-6 * dmean)
          throw InputError(std::string(ks.first) + " " + num(ks.second) +
                           " is below 1e-6 of the mean grain diameter " + num(dmean) +
                           ": each disk crosses its shell at every event, so the run would "
                           "not advance (0 = automatic)");
      s.shell = sc.shell > 0.0 ? sc.shell : 0.3 * dmean;
      const double reach = 2.0 * s.rmax + 2.0 * s.shell;
      if (!(reach < s.hLx))
        throw InputError("box width " + num(s.Lx) + " is too small for grains of diameter " +
                         num(2.0 * s.rmax) + " with shell " + num(s.shell) + ": need more than " +
                         num(2.0 * reach));
      if (s.periodic_y && !(reach < s.hLy))
        throw InputError("box height " + num(s.Ly) +
                         " is too small for periodic y: need more than " + num(2.0 * reach));
      if (w.on) {
        w.shell = sc.swimmer_shell > 0.0 ? sc.swimmer_shell : dmean;
        const double sreach = 0.5 * w.params.dplus + w.shell + s.rmax + s.shell;
        if (!(sreach < s.hLx))
          throw InputError("box width " + num(s.Lx) + " is too small for a swimmer disk of D+ = " +
                           num(w.params.dplus) + ": need more than " + num(2.0 * sreach));
      }
      s.lid_shell = sc.lid_shell > 0.0 ? sc.lid_shell : 0.5 * dmean;
      if (s.drv.on) {
        s.drv.shell = sc.driven_shell > 0.0 ? sc.driven_shell : dmean;
        const double dreach = s.disk[s.drv.disk].r + s.drv.shell + s.rmax + s.shell;
        if (!(dreach < s.hLx))
          throw InputError("box width " + num(s.Lx) +
                           " is too small for the driven disk of "
                           "diameter " +
                           num(2.0 * s.disk[s.drv.disk].r) + ": need more than " +
                           num(2.0 * dreach));
        if (s.periodic_y && !(dreach < s.hLy))
          throw InputError("box height " + num(s.Ly) +
                           " is too small for the driven disk of "
                           "diameter " +
                           num(2.0 * s.disk[s.drv.disk].r) + ": need more than " +
                           num(2.0 * dreach));
      }
    }

    /* ----------------------------------------------------------------------
   the driven disk: its velocity (the scene's, whatever the data file
   says), its bounding disk; it may not touch the floor or the lid
------------------------------------------------------------------------- */

    void start_driven(State &s)
    {
      DrivenState &w = s.drv;
      if (!w.on) return;
      Disk &d = s.disk[w.disk];
      d.vx = w.vx;
      d.vy = w.vy;
      w.bx = d.x;
      w.by = d.y;
      w.bR = d.r + w.shell;
      driven_check_walls(s);
    }

    /* ----------------------------------------------------------------------
   the swimmer's schedule before its clock starts, and the bond's kick
   interval (the direction and origin: at the clock's first event)
------------------------------------------------------------------------- */

    void schedule_swimmer(State &s, const Scene &sc)
    {
      SwimmerState &w = s.sw;
      if (w.on) {
        swimmer_set_segment(s, -1, 0);
        // the lighter disk: the anterior at D- (area rule: either disk at D-)
        const double mmin =
            swimmer_disk_mass(sc.swimmer_mass, w.density, w.params, 0, w.params.dminus, 2);
        // the bond must follow the stroke (model: stroke.h, both engines)
        const BondFollow follow = bond_follow(w.K, 0.5 * mmin, w.params.period);
        if (follow.refused()) throw InputError("swimmer: " + follow.text(w.K, 0.5 * mmin));
        if (follow.lagging()) s.log += "warning: swimmer: " + follow.text(w.K, 0.5 * mmin) + "\n";
        const std::string odd = w.params.warning();
        if (!odd.empty()) s.log += "warning: swimmer: " + odd + "\n";
        const double omega = std::sqrt(2.0 * w.K / mmin);
        w.h = sc.bond_dt > 0.0 ? sc.bond_dt : 2.0 * M_PI / omega / 64.0;
        if (omega * w.h >= 2.0)
          throw InputError("bond_dt " + num(w.h) + " is unstable for bond_k " + num(w.K) +
                           ": omega dt = " + num(omega * w.h) + " >= 2 (omega = " + num(omega) +
                           "); use bond_dt below " + num(2.0 / omega));
        if (omega * w.h > 0.5)
          s.log += "warning: bond_dt " + num(w.h) + " gives omega dt = " + num(omega * w.h) +
              " > 0.5; the bond's kick scheme is inaccurate there\n";
        w.kick_t0 = 0.0;
        w.kick_k = 0;
        for (int k = 0; k < 2; ++k) {
          const Disk &d = s.disk[w.disk[k]];
          w.bx[k] = d.x;
          w.by[k] = d.y;
          w.bR[k] = d.r + w.shell;
        }
        w.U_initial = bond_energy(s);
      }
    }

    /* ----------------------------------------------------------------------
   the cell grid of build positions
------------------------------------------------------------------------- */

    void build_cell_grid(State &s)
    {
      const int n = s.n;
      {
        const double cmin = 2.0 * (s.rmax + s.shell);
        s.ncx = std::max(1, static_cast<int>(s.Lx / cmin));
        s.csx = s.Lx / s.ncx;
        double H;
        if (s.periodic_y)
          H = s.Ly;
        else {
          H = 0.0;
          for (const Disk &d : s.disk) H = std::max(H, d.y + d.r);
          if (s.lid) H = std::max(H, s.lid_y);
          H += cmin;
        }
        s.ncy = std::max(1, static_cast<int>(H / cmin));
        s.csy = H / s.ncy;
        s.head.assign(static_cast<std::size_t>(s.ncx) * s.ncy, -1);
        for (Aux &a : s.aux) a.cnext = -1;
        s.cprev.assign(n, -1);
        s.cell.assign(n, -1);
      }
    }

    /* ----------------------------------------------------------------------
   every grain's neighbour list and the special bodies' member lists
------------------------------------------------------------------------- */

    void build_neighbour_lists(State &s)
    {
      const int n = s.n;
      SwimmerState &w = s.sw;
      s.lid_Y = s.lid_y;
      // neighbour lists: bound from core exclusion (docs/edmd.md)
      {
        const double rout = 2.0 * s.rmax + 4.0 * s.shell + s.rmin;
        const double bound = (rout * rout - s.rmin * s.rmin) / (s.rmin * s.rmin);
        s.cap_bound = static_cast<int>(std::ceil(bound)) + 4;
        s.cap = std::min(s.cap_bound, 8);    // grows to fit the start, then rarely
        s.nb.assign(static_cast<std::size_t>(n) * s.cap, -1);
        for (Aux &a : s.aux) {
          a.nnb = 0;
          a.bx = a.by = 0.0;
        }
      }
      s.lidlist.init(n, NEAR_LID);
      s.swimlist[0].init(n, NEAR_A);
      s.swimlist[1].init(n, NEAR_P);
      for (int i = 0; i < n; ++i) s.aux[i].rb = float_up(s.disk[i].r);
      for (int i = 0; i < n; ++i) {
        if (s.aux[i].kind != GRAIN) continue;
        if (s.drv.on) {
          // (the driven kernels: the grains join the driven disk's list too)
          if (s.g > 0.0)
            build_list<DrivenGravity>(s, i);
          else
            build_list<DrivenFlat>(s, i);
        } else if (s.g > 0.0) {
          build_list<GeneralGravity>(s, i);
        } else {
          build_list<GeneralFlat>(s, i);
        }
      }
      if (w.on) {
        // the swimmer disks gather their grains
        for (int k = 0; k < 2; ++k) {
          for (int i = 0; i < n; ++i) {
            if (s.aux[i].kind != GRAIN) continue;
            const double dx = s.min_image_x(s.aux[i].bx - w.bx[k]);
            const double dy = s.min_image_y(s.aux[i].by - w.by[k]);
            const double lim = s.disk[i].r + s.shell + w.bR[k];
            if (dx * dx + dy * dy < lim * lim) s.swimlist[k].add(i, s.aux);
          }
        }
      }
    }

    /* ----------------------------------------------------------------------
   every slot's first event, at t = 0
------------------------------------------------------------------------- */

    void start_events(State &s)
    {
      s.now = 0.0;
      if (s.drv.on) {
        if (s.g > 0.0)
          init_events<DrivenGravity>(s);
        else
          init_events<DrivenFlat>(s);
      } else if (s.g > 0.0)
        init_events<GeneralGravity>(s);
      else
        init_events<GeneralFlat>(s);
    }

  }    // namespace

  /* ----------------------------------------------------------------------
   everything from a scene and the disks of a data file, step by step
------------------------------------------------------------------------- */

  void Engine::setup(const DataFile &data)
  {
    State &s = *s_;
    const Scene &sc = s.scene;
    set_box_and_physics(s, sc, data);
    find_swimmer(s, sc, data);
    find_driven(s, sc);
    place_disks(s, sc, data);
    place_lid(s, sc);
    const double dmean = grain_radii(s);
    resolve_initial_overlaps(s, sc, data);
    draw_velocities(s, sc);
    refuse_resting_disks(s);
    choose_shells(s, sc, dmean);
    schedule_swimmer(s, sc);
    start_driven(s);
    build_cell_grid(s);
    build_neighbour_lists(s);
    start_events(s);
    s.energy0 = 0.0;
    s.energy0 = energy().total();
    global_watchdog_reset(s, sc);
  }

}    // namespace edmd
}    // namespace sandswim
