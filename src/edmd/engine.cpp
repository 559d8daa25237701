/* ----------------------------------------------------------------------
   sandswim - event-driven engine: setup, public API, the swimmer's
   schedule, checkpoints, dumps
------------------------------------------------------------------------- */

#include "edmd.h"

#include "core.h"

#include <array>
#include <cerrno>
#include <cinttypes>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <type_traits>
#include <utility>

namespace sandswim {
namespace edmd {

  // the general kernels: walls, swimmer and dissipation compiled in, each
  // switched by the scene at run time (setup, and benchmarks and tests)
  using GeneralFlat = Features<false, true, true, true>;
  using GeneralGravity = Features<true, true, true, true>;

  namespace {

    std::string num(double v)
    {
      char buf[64];
      std::snprintf(buf, sizeof(buf), "%.10g", v);
      return buf;
    }

    const char *kind_name(uint8_t k)
    {
      return k == GRAIN ? "grain"
                        : (k == ANTERIOR ? "anterior swimmer disk" : "posterior swimmer disk");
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

  }    // namespace

  /* ----------------------------------------------------------------------
   every pair of disks that may touch at the current stored positions, and
   at least every pair of grains closer than `reach` (default 2 rmax): grains
   through a cell grid of cells no smaller than that, swimmer disks against
   all; f(i, j, distance)
------------------------------------------------------------------------- */

  template <class Fn> static void for_each_near_pair(const State &s, Fn f, double reach = 0.0)
  {
    const int n = s.n;
    std::vector<double> x(n), y(n);
    for (int i = 0; i < n; ++i) {
      double vx, vy;
      s.state_at(i, s.now, x[i], y[i], vx, vy);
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

  static std::string relax_overlaps(State &s, double tolerance)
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
      const double mx = s.min_image_x(s.disk[i].x - xs[i]), my = s.min_image_y(s.disk[i].y - ys[i]);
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

  /* ----------------------------------------------------------------------
   watchdog message: who, when, with whom
------------------------------------------------------------------------- */

  std::string watchdog_message(const State &s, int i)
  {
    std::string partner;
    const Event e = event_of(s, i);
    if (e.type == EV_PAIR && e.partner >= 0 && e.partner < s.n)
      partner =
          "atom " + std::to_string(s.id[e.partner]) + " (" + kind_name(s.aux[e.partner].kind) + ")";
    else if (e.type == EV_WALL)
      partner = "the floor";
    else if (e.type == EV_LID)
      partner = "the lid";
    else
      partner = "no partner";
    std::string hint = s.tc > 0.0
        ? "a disk squeezed between growing disks, the floor or the lid"
        : "inelastic collapse (tc is 0: the TC model is off) or a squeezed disk";
    if (e.type == EV_WALL && s.g > 0.0) {
      // bounces on the floor come every 2 w / g: a vanishing rise w is a Zeno state
      const double w = s.disk[i].vy - s.rate_of(i);
      hint = "a disk all but resting on the floor (its gap rate is " + num(w) +
          ", so it bounces every " + num(2.0 * std::fabs(w) / s.g) + " time units)" +
          (s.tc > 0.0 || s.e_wall >= 1.0
               ? std::string()
               : ", from inelastic collapse (tc is 0: the TC model is off)");
    }
    return "collapse watchdog: atom " + std::to_string(s.id[i]) + " (" + kind_name(s.aux[i].kind) +
        ") had " + std::to_string(s.wd_max) + " events within " + num(s.wd_window) +
        " time units, at t = " + num(s.now) + " near y = " + num(s.disk[i].y + s.ylo) +
        "; its current partner is " + partner + ". Likely " + hint +
        ". Raise watchdog_events or watchdog_window if this event rate is real.";
  }

  /* ----------------------------------------------------------------------
   global runaway watchdog: every gw_block events, the block's rate
   (events per unit simulated time) against the running average of the
   blocks before it, and the time it advanced against gw_stall
------------------------------------------------------------------------- */

  void global_watchdog_reset(State &s, const Scene &sc)
  {
    const uint64_t automatic = std::max<uint64_t>(100000, 20 * static_cast<uint64_t>(s.nslot));
    s.gw_block = sc.watchdog_block > 0 ? static_cast<uint64_t>(sc.watchdog_block) : automatic;
    s.gw_left = s.gw_block;
    s.gw_rate = sc.watchdog_rate;
    s.gw_stall = sc.watchdog_stall;
    s.gw_t = s.now;
    s.gw_hist_events = s.gw_hist_time = 0.0;
    s.gw_blocks = 0;
    std::fill(s.gw_ring, s.gw_ring + State::GW_RING, -1);
  }

  void global_watchdog(State &s)
  {
    s.gw_left = s.gw_block;
    const double events = static_cast<double>(s.gw_block);
    const double dt = s.now - s.gw_t;
    std::string why;
    if (!(dt > s.gw_stall)) {
      why = "the time advanced by only " + num(dt) + " (watchdog_stall " + num(s.gw_stall) + ")";
    } else if (s.gw_blocks >= 3 && s.gw_hist_time > 0.0) {
      const double average = s.gw_hist_events / s.gw_hist_time;
      const double rate = events / dt;
      if (rate > s.gw_rate * average)
        why = "the event rate " + num(rate) + " per time unit is " + num(rate / average) +
            " times the running average " + num(average) + " (watchdog_rate " + num(s.gw_rate) +
            ")";
    }
    if (why.empty()) {
      s.gw_hist_events += events;
      s.gw_hist_time += dt;
      ++s.gw_blocks;
      s.gw_t = s.now;
      return;
    }
    // the slots of the last events, most frequent first
    std::vector<std::pair<int, int>> tally;    // (count, slot)
    for (int k = 0; k < State::GW_RING; ++k) {
      const int slot = s.gw_ring[k];
      if (slot < 0) continue;
      auto it = std::find_if(tally.begin(), tally.end(), [&](const auto &p) {
        return p.second == slot;
      });
      if (it == tally.end())
        tally.push_back({1, slot});
      else
        ++it->first;
    }
    std::stable_sort(tally.begin(), tally.end(), [](const auto &a, const auto &b) {
      return a.first > b.first;
    });
    std::ostringstream o;
    o << "runaway watchdog: " << s.gw_block << " events from t = " << num(s.gw_t)
      << " to t = " << num(s.now) << ": " << why << ". Of the last " << State::GW_RING
      << " events, ";
    const std::size_t shown = std::min<std::size_t>(tally.size(), 4);
    for (std::size_t k = 0; k < shown; ++k) {
      const int slot = tally[k].second;
      if (k) o << ", ";
      if (slot < s.n) {
        double x, y, vx, vy;
        s.state_at(slot, s.now, x, y, vx, vy);
        o << "atom " << s.id[slot] << " (" << kind_name(s.aux[slot].kind)
          << ", at x = " << num(x + s.xlo) << " y = " << num(y + s.ylo) << ") had "
          << tally[k].first;
      } else {
        o << (slot == s.LID ? "the lid" : "the swimmer clock") << " had " << tally[k].first;
      }
    }
    o << ". Likely a disk squeezed between growing disks, the floor or the lid, or an inelastic "
         "collapse; raise watchdog_rate, watchdog_stall or watchdog_block if this is real.";
    throw WatchdogError(o.str());
  }

  /* ----------------------------------------------------------------------
   swimmer: bond energy and the stroke's rate segments
------------------------------------------------------------------------- */

  double bond_energy(const State &s)
  {
    if (!s.sw.on) return 0.0;
    double xa, ya, vxa, vya, xp, yp, vxp, vyp;
    s.state_at(s.sw.disk[0], s.now, xa, ya, vxa, vya);
    s.state_at(s.sw.disk[1], s.now, xp, yp, vxp, vyp);
    const double dx = s.min_image_x(xa - xp), dy = s.min_image_y(ya - yp);
    const double ext = std::sqrt(dx * dx + dy * dy) - s.l0_at(s.now);
    return 0.5 * s.sw.K * ext * ext;
  }

  void swimmer_set_segment(State &s, long index, int sub)
  {
    SwimmerState &w = s.sw;
    const StrokeParams &p = w.params;
    w.seg_index = index;
    w.seg_sub = sub;
    if (index < 0) {
      w.phase = -1;
      w.seg_end = w.start;
      w.base_t = 0.0;
      w.base_r[0] = 0.5 * p.dminus;
      w.base_r[1] = 0.5 * p.dplus;
      w.rate_r[0] = w.rate_r[1] = 0.0;
      return;
    }
    w.phase = static_cast<int>(index % 4);
    const double t0 = w.start + static_cast<double>(index) * p.period;
    // the model's rate segments of the phase (one, or two when a fast
    // deflation ends within B or D)
    const PhaseSegment seg = phase_segment(p, w.phase, sub);
    const double begin = t0 + seg.begin, end = t0 + seg.end;
    w.seg_end = end;
    const double tmid = 0.5 * (begin + end);
    const StrokeState st = Stroke(p).at(tmid - w.start);
    w.base_t = tmid;
    w.base_r[0] = 0.5 * st.da;
    w.base_r[1] = 0.5 * st.dp;
    w.rate_r[0] = 0.5 * st.da_rate;
    w.rate_r[1] = 0.5 * st.dp_rate;
  }

  static void swimmer_midpoint(const State &s, double &mx, double &my)
  {
    const int a = s.sw.disk[0], p = s.sw.disk[1];
    double xa, ya, vxa, vya, xp, yp, vxp, vyp;
    s.state_at(a, s.now, xa, ya, vxa, vya);
    s.state_at(p, s.now, xp, yp, vxp, vyp);
    xa += s.imgx[a] * s.Lx;
    xp += s.imgx[p] * s.Lx;
    ya += s.imgy[a] * s.Ly;
    yp += s.imgy[p] * s.Ly;
    mx = 0.5 * (xa + xp);
    my = 0.5 * (ya + yp);
  }

  /* ----------------------------------------------------------------------
   a stroke boundary (the clock's first event included): the ledger starts
   at the clock's first event, with the direction posterior -> anterior and
   the midpoint then; later boundaries close the open stroke, with the
   actuators' work over it (inflation, kicks, bond energy change), and
   write its row
------------------------------------------------------------------------- */

  void swimmer_stroke_boundary(State &s)
  {
    SwimmerState &w = s.sw;
    double mid[3] = {0.0, 0.0, 0.0};
    swimmer_midpoint(s, mid[0], mid[1]);
    const double U = bond_energy(s);
    if (!w.ledger.started()) {
      double xa, ya, vxa, vya, xp, yp, vxp, vyp;
      s.state_at(w.disk[0], s.now, xa, ya, vxa, vya);
      s.state_at(w.disk[1], s.now, xp, yp, vxp, vyp);
      const double axis[3] = {s.min_image_x(xa - xp), s.min_image_y(ya - yp), 0.0};
      if (!w.ledger.start(axis, mid, 0))
        throw std::logic_error("edmd: the swimmer's disks are concentric at the clock's start");
    } else {
      w.ledger.add_actuator(w.stroke_inflation + w.stroke_kicks + U - w.stroke_U0);
      const StrokeRecord r = w.ledger.close(s.now, mid);
      w.records.push_back(r);
      if (s.strokes_out.is_open()) {
        const std::string why = s.strokes_out.write(r);
        if (!why.empty()) throw IOError(why);
      }
    }
    w.stroke_inflation = 0.0;
    w.stroke_kicks = 0.0;
    w.stroke_U0 = U;
  }

  /* ----------------------------------------------------------------------
   kernels by features
------------------------------------------------------------------------- */

  template <class F> static void init_events(State &s)
  {
    s.heap.reset(s.nslot, NEVER);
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

  // the kernel for each combination of effects, by Features::INDEX
  using RunFn = void (*)(State &, double);

  template <int K> static void run_kernel(State &s, double t)
  {
    using F = Features<(K & 1) != 0, (K & 2) != 0, (K & 4) != 0, (K & 8) != 0>;
    static_assert(F::INDEX == K, "the kernel table and Features::INDEX share one bit layout");
    run_until<F>(s, t);
  }

  template <int... K>
  static constexpr std::array<RunFn, sizeof...(K)> kernel_table(std::integer_sequence<int, K...>)
  {
    return {{&run_kernel<K>...}};
  }

#ifndef SANDSWIM_EDMD_FLAT_ONLY
  static constexpr int NKERNELS = 16;
#else
  // a benchmark's reference build (bench/features_off.sh): only the kernel
  // with no effects exists, as if walls, swimmer, dissipation and gravity
  // had never been written
  static constexpr int NKERNELS = 1;
#endif
  static constexpr std::array<RunFn, NKERNELS> KERNELS =
      kernel_table(std::make_integer_sequence<int, NKERNELS>{});

  // the effects the scene has, as a Features::INDEX; the general kernel
  // when a benchmark or test asked for it
  static int kernel_index(const State &s)
  {
    const bool gravity = s.g > 0.0 || s.force_gravity_kernel;
    if (s.force_general_kernel) return (gravity ? 1 : 0) | 2 | 4 | 8;
    const bool walls = !s.periodic_y || s.lid;
    const bool dissipation = s.e_gg < 1.0 || (s.sw.on && s.e_sg < 1.0) ||
        (!s.periodic_y && s.e_wall < 1.0) || (s.lid && s.e_lid < 1.0);
    return (gravity ? 1 : 0) | (walls ? 2 : 0) | (s.sw.on ? 4 : 0) | (dissipation ? 8 : 0);
  }

  static void dispatch_run(State &s, double t)
  {
    const int k = kernel_index(s);
    if (k >= NKERNELS)
      throw InputError("this engine was built with SANDSWIM_EDMD_FLAT_ONLY (a benchmark's "
                       "reference): it runs periodic, elastic, gravity-free scenes only");
    KERNELS[k](s, t);
  }

  /* ---------------------------------------------------------------------- */

  Engine::Engine() : s_(new State) {}
  Engine::~Engine() = default;
  Engine::Engine(Engine &&) noexcept = default;
  Engine &Engine::operator=(Engine &&) noexcept = default;

  Engine::Engine(const Scene &scene, const DataFile &data) : s_(new State)
  {
    s_->scene = scene;
    s_->scene.apply_bed_info();    // what the scene does not set, from the bed's info file
    setup(data);
    open_outputs(false);
  }

  Engine Engine::from_scene_file(const std::string &path)
  {
    Scene sc = Scene::from_file(path);
    if (sc.data_file.empty()) throw InputError(path + ": no data file: set 'data FILE'");
    const DataFile d = DataFile::read(sc.resolve(sc.data_file));
    return Engine(sc, d);
  }

  /* ----------------------------------------------------------------------
   everything from a scene and the disks of a data file
------------------------------------------------------------------------- */

  void Engine::setup(const DataFile &data)
  {
    State &s = *s_;
    const Scene &sc = s.scene;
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

    // swimmer atoms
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
          throw InputError(std::string("swimmer: ") + (k == 0 ? "anterior" : "posterior") +
                           " atom " + std::to_string(s.id[i]) + " has diameter " +
                           num(data.diameter[i]) + " in the data file, but the stroke starts at " +
                           (k == 0 ? "D- = " : "D+ = ") + num(want_d[k]) +
                           " (anterior D-, posterior D+)");
      }
    }

    // positions, radii, masses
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
      // grains by the data file's density rule; swimmer disks by the
      // model's swimmer mass rule (FIXED: the start shape's, not the file's)
      c.m = s.aux[i].kind == GRAIN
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
                           " is outside the periodic box [" + num(data.ylo) + ", " + num(data.yhi) +
                           ")");
        if (y >= s.Ly) y -= s.Ly;
        if (y < 0.0) y += s.Ly;
        if (y >= s.Ly) y = 0.0;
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

    // lid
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
    }

    // grain radii range and the shells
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
    const double dmean = 2.0 * rsum / ngrain;

    // initial overlaps: name the worst, or shrink the grains uniformly (after
    // moving them apart, with relax)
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
                         std::to_string(rep.id_b) + "); the data file is not a hard-disk packing");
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

    // initial velocities
    if (sc.temperature >= 0.0) {
      Normal gauss(sc.seed);
      double px = 0.0, py = 0.0, mt = 0.0;
      for (int i = 0; i < n; ++i) {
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
      for (int i = 0; i < n; ++i) {
        Disk &d = s.disk[i];
        d.vx -= px / mt;
        d.vy -= py / mt;
        ke += 0.5 * s.cold[i].m * (d.vx * d.vx + d.vy * d.vy);
      }
      if (ke > 0.0) {
        const double scale = std::sqrt(sc.temperature * n / ke);
        for (Disk &d : s.disk) {
          d.vx *= scale;
          d.vy *= scale;
        }
      }
    }

    // a disk at rest on the floor under gravity: no sequence of hard-disk
    // events can hold it up (it would meet the floor again at once, for ever).
    // Swimmer disks too: before the stroke clock's first event their radii
    // do not change, so their gap rate is their vy.
    if (s.g > 0.0 && !s.periodic_y)
      for (int i = 0; i < n; ++i) {
        const Disk &d = s.disk[i];
        if (d.y - d.r - s.ywall <= 0.0 && d.vy == 0.0)
          throw InputError("atom " + std::to_string(s.id[i]) + " at y = " + num(d.y + s.ylo) +
                           " with radius " + num(d.r) +
                           " rests on the floor at y = " + num(s.ywall + s.ylo) +
                           " with vertical velocity 0 under gravity: a hard disk cannot rest on "
                           "a floor (it would collide with it infinitely often); give the disks "
                           "velocities ('temperature T') or lift it off the floor");
      }

    // shells
    s.shell = sc.shell > 0.0 ? sc.shell : 0.3 * dmean;
    const double reach = 2.0 * s.rmax + 2.0 * s.shell;
    if (!(reach < s.hLx))
      throw InputError("box width " + num(s.Lx) + " is too small for grains of diameter " +
                       num(2.0 * s.rmax) + " with shell " + num(s.shell) + ": need more than " +
                       num(2.0 * reach));
    if (s.periodic_y && !(reach < s.hLy))
      throw InputError("box height " + num(s.Ly) + " is too small for periodic y: need more than " +
                       num(2.0 * reach));
    if (w.on) {
      w.shell = sc.swimmer_shell > 0.0 ? sc.swimmer_shell : dmean;
      const double sreach = 0.5 * w.params.dplus + w.shell + s.rmax + s.shell;
      if (!(sreach < s.hLx))
        throw InputError("box width " + num(s.Lx) + " is too small for a swimmer disk of D+ = " +
                         num(w.params.dplus) + ": need more than " + num(2.0 * sreach));
    }
    s.lid_shell = sc.lid_shell > 0.0 ? sc.lid_shell : 0.5 * dmean;

    // swimmer schedule and bond (the direction: at the clock's first event)
    if (w.on) {
      swimmer_set_segment(s, -1, 0);
      // the lighter disk: the anterior at D- (area rule: either disk at D-)
      const double mmin =
          swimmer_disk_mass(sc.swimmer_mass, w.density, w.params, 0, w.params.dminus, 2);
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
    s.lid_Y = s.lid_y;

    // cell grid of build positions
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
      if (s.g > 0.0)
        build_list<GeneralGravity>(s, i);
      else
        build_list<GeneralFlat>(s, i);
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

    s.now = 0.0;
    if (s.g > 0.0)
      init_events<GeneralGravity>(s);
    else
      init_events<GeneralFlat>(s);
    s.energy0 = 0.0;
    s.energy0 = energy().total();
    global_watchdog_reset(s, sc);
  }

  /* ----------------------------------------------------------------------
   output files named by the scene
------------------------------------------------------------------------- */

  void Engine::open_outputs(bool append)
  {
    State &s = *s_;
    const Scene &sc = s.scene;
    std::string why = s.strokes_out.close();
    if (!why.empty()) throw IOError(why);
    if (s.sw.on && !sc.strokes_file.empty()) {
      // a resumed run continues the file after the checkpoint's last
      // completed stroke: a torn last line and the rows written after the
      // checkpoint are cut, then "# restart after stroke K" (stroke_file.h)
      const std::string path = sc.resolve(sc.strokes_file);
      why = append ? s.strokes_out.resume(path, "edmd", s.sw.params, s.sw.ledger.completed())
                   : s.strokes_out.open(path, "edmd", s.sw.params);
      if (!why.empty()) throw IOError(why);
    }
    if (!append && !sc.dump_file.empty() && sc.dump_every > 0.0) {
      const std::string path = sc.resolve(sc.dump_file);
      std::FILE *fp = std::fopen(path.c_str(), "w");
      if (!fp || std::fclose(fp) != 0) throw IOError("cannot write dump file '" + path + "'");
    }
    if (!append && !sc.thermo_file.empty() && sc.thermo_every > 0.0) {
      const std::string path = sc.resolve(sc.thermo_file);
      std::FILE *fp = std::fopen(path.c_str(), "w");
      if (!fp || std::fclose(fp) != 0) throw IOError("cannot write thermo file '" + path + "'");
    }
  }

  void Engine::finish()
  {
    const std::string why = s_->strokes_out.close();
    if (!why.empty()) throw IOError(why);
  }

  /* ---------------------------------------------------------------------- */

  void Engine::run_until(double t)
  {
    if (!(t >= s_->now)) return;
    dispatch_run(*s_, t);
  }

  void Engine::run(double duration)
  {
    State &s = *s_;
    const Scene &sc = s.scene;
    if (!(duration >= 0.0))
      throw InputError("run: duration " + num(duration) + " must not be negative");
    const double tend = s.now + duration;
    if (sc.thermo_every > 0.0 && s.next_thermo == 1 && s.now == 0.0) thermo_line(true);
    while (true) {
      double tnext = tend;
      const double td = sc.dump_every > 0.0 ? s.next_dump * sc.dump_every : NEVER;
      const double tt = sc.thermo_every > 0.0 ? s.next_thermo * sc.thermo_every : NEVER;
      const double tk = sc.checkpoint_every > 0.0 ? s.next_checkpoint * sc.checkpoint_every : NEVER;
      tnext = std::min(std::min(tnext, td), std::min(tt, tk));
      dispatch_run(s, tnext);
      if (td <= tnext) {
        write_dump(sc.resolve(sc.dump_file), true);
        ++s.next_dump;
      }
      if (tt <= tnext) {
        thermo_line(false);
        ++s.next_thermo;
      }
      if (tk <= tnext) {
        ++s.next_checkpoint;
        save_checkpoint(sc.resolve(sc.checkpoint_file));
      }
      if (tnext >= tend) break;
    }
  }

  void Engine::run_scene()
  {
    if (s_->scene.run_time > s_->now) run(s_->scene.run_time - s_->now);
  }

  /* ---------------------------------------------------------------------- */

  void Engine::thermo_line(bool header)
  {
    State &s = *s_;
    std::FILE *fp = stdout;
    bool close = false;
    std::string path = "standard output";
    if (!s.scene.thermo_file.empty()) {
      path = s.scene.resolve(s.scene.thermo_file);
      fp = std::fopen(path.c_str(), "a");
      if (!fp) throw IOError("cannot open thermo file '" + path + "': " + std::strerror(errno));
      close = true;
    }
    int rc;
    if (header) {
      rc = std::fprintf(fp,
                        "# time events collisions kinetic potential lid_y bond dissipated "
                        "swimmer_work residual\n");
    } else {
      const EnergyTerms E = energy();
      rc = std::fprintf(fp,
                        "%.10g %" PRIu64 " %" PRIu64 " %.10g %.10g %.10g %.10g %.10g %.10g %.3e\n",
                        s.now, s.n_events, s.n_pair, E.kinetic, E.potential, lid_height(), E.bond,
                        E.dissipated, E.swimmer_work(), E.residual);
    }
    const bool ok = rc >= 0 && (close ? std::fclose(fp) == 0 : std::fflush(fp) == 0);
    if (!ok) throw IOError("cannot write thermo file '" + path + "': " + std::strerror(errno));
  }

  /* ----------------------------------------------------------------------
   accessors (all evaluate at "now" without touching the lazy state)
------------------------------------------------------------------------- */

  double Engine::time() const
  {
    return s_->now;
  }
  int Engine::size() const
  {
    return s_->n;
  }
  const Scene &Engine::scene() const
  {
    return s_->scene;
  }
  double Engine::box_width() const
  {
    return s_->Lx;
  }
  std::string Engine::log() const
  {
    return s_->log;
  }

  std::vector<long> Engine::ids() const
  {
    return s_->id;
  }
  std::vector<int> Engine::types() const
  {
    return std::vector<int>(s_->type.begin(), s_->type.end());
  }

  std::vector<double> Engine::positions() const
  {
    const State &s = *s_;
    std::vector<double> out(2 * static_cast<std::size_t>(s.n));
    for (int i = 0; i < s.n; ++i) {
      double x, y, vx, vy;
      s.state_at(i, s.now, x, y, vx, vy);
      if (x >= s.Lx) x -= s.Lx;
      if (x < 0.0) x += s.Lx;
      if (s.periodic_y) {
        if (y >= s.Ly) y -= s.Ly;
        if (y < 0.0) y += s.Ly;
      }
      out[2 * i] = x + s.xlo;
      out[2 * i + 1] = y + s.ylo;
    }
    return out;
  }

  std::vector<double> Engine::unwrapped() const
  {
    const State &s = *s_;
    std::vector<double> out(2 * static_cast<std::size_t>(s.n));
    for (int i = 0; i < s.n; ++i) {
      double x, y, vx, vy;
      s.state_at(i, s.now, x, y, vx, vy);
      out[2 * i] = x + s.imgx[i] * s.Lx + s.xlo;
      out[2 * i + 1] = y + (s.periodic_y ? s.imgy[i] * s.Ly : 0.0) + s.ylo;
    }
    return out;
  }

  std::vector<double> Engine::velocities() const
  {
    const State &s = *s_;
    std::vector<double> out(2 * static_cast<std::size_t>(s.n));
    for (int i = 0; i < s.n; ++i) {
      double x, y, vx, vy;
      s.state_at(i, s.now, x, y, vx, vy);
      out[2 * i] = vx;
      out[2 * i + 1] = vy;
    }
    return out;
  }

  std::vector<double> Engine::radii() const
  {
    const State &s = *s_;
    std::vector<double> out(s.n);
    for (int i = 0; i < s.n; ++i) out[i] = s.radius_at(i, s.now);
    return out;
  }

  std::vector<double> Engine::masses() const
  {
    const State &s = *s_;
    std::vector<double> out(s.n);
    for (int i = 0; i < s.n; ++i) out[i] = s.mass_at(i, s.now);
    return out;
  }

  /* ---------------------------------------------------------------------- */

  EnergyTerms Engine::energy() const
  {
    const State &s = *s_;
    EnergyTerms E;
    double pending_mass = 0.0;
    for (int i = 0; i < s.n; ++i) {
      double x, y, vx, vy;
      s.state_at(i, s.now, x, y, vx, vy);
      const double m = s.mass_at(i, s.now);
      const double v2 = vx * vx + vy * vy;
      E.kinetic += 0.5 * m * v2;
      E.potential += m * s.g * y;
      if (s.aux[i].kind != GRAIN) pending_mass += (m - s.cold[i].m) * (0.5 * v2 + s.g * y);
    }
    if (s.lid) {
      double yl, vl;
      s.lid_at(s.now, yl, vl);
      E.lid_kinetic = 0.5 * s.lid_mass * vl * vl;
      E.lid_potential = s.lid_mass * s.g * yl;
    }
    E.bond = bond_energy(s);
    E.dissipated = s.dissipated;
    E.work_inflation = s.sw.total_inflation;
    E.work_bond = s.sw.on ? s.sw.total_kicks + E.bond - s.sw.U_initial : 0.0;
    E.mass_change = s.sw.total_mass + pending_mass;
    E.initial = s.energy0;
    E.residual = (E.total() + E.dissipated) - (E.initial + E.swimmer_work());
    return E;
  }

  Counters Engine::counters() const
  {
    const State &s = *s_;
    Counters c;
    c.events = s.n_events;
    c.collisions = s.n_pair;
    c.wall = s.n_wall;
    c.lid = s.n_lidc;
    c.rebuilds = s.n_rebuild;
    c.stale = s.n_invalid;
    c.clock = s.n_clock;
    c.kicks = s.n_kick;
    c.tc_elastic = s.n_tc;
    c.null = s.n_null;
    c.swimmer = s.n_swimmer;
    c.max_contact_overlap = s.max_contact_overlap;
    return c;
  }

  SwimmerInfo Engine::swimmer() const
  {
    const State &s = *s_;
    SwimmerInfo info;
    info.on = s.sw.on;
    if (!info.on) return info;
    info.phase = phase_number(s.sw.phase);
    info.strokes = s.sw.ledger.completed();
    info.bond_dt = s.sw.h;
    double xa, ya, vxa, vya, xp, yp, vxp, vyp;
    s.state_at(s.sw.disk[0], s.now, xa, ya, vxa, vya);
    s.state_at(s.sw.disk[1], s.now, xp, yp, vxp, vyp);
    const double dx = s.min_image_x(xa - xp), dy = s.min_image_y(ya - yp);
    info.length = std::sqrt(dx * dx + dy * dy);
    info.l0 = s.l0_at(s.now);
    info.da = 2.0 * s.sw_radius(0, s.now);
    info.dp = 2.0 * s.sw_radius(1, s.now);
    info.va[0] = vxa;
    info.va[1] = vya;
    info.vp[0] = vxp;
    info.vp[1] = vyp;
    info.tension = s.sw.K * (info.length - info.l0);
    info.bond_energy = bond_energy(s);
    info.last = s.sw.ledger.last();
    for (int k = 0; k < 2; ++k) {
      for (int ph = 0; ph < NPHASE; ++ph) info.work_phase[k][ph] = s.sw.ledger.work_total(k, ph);
      info.work[k] = s.sw.total_work[k];
      info.translation[k] = s.sw.total_translation[k];
      info.inflation[k] = s.sw.total_disk_inflation[k];
    }
    return info;
  }

  const std::vector<StrokeRecord> &Engine::strokes() const
  {
    return s_->sw.records;
  }
  StrokeParams Engine::stroke_params() const
  {
    return s_->sw.params;
  }

  double Engine::lid_height() const
  {
    if (!s_->lid) return 0.0;
    double y, v;
    s_->lid_at(s_->now, y, v);
    return y + s_->ylo;
  }

  double Engine::lid_velocity() const
  {
    if (!s_->lid) return 0.0;
    double y, v;
    s_->lid_at(s_->now, y, v);
    return v;
  }

  double Engine::virial_sum() const
  {
    return s_->virial;
  }
  double Engine::virial_window() const
  {
    return s_->now - s_->virial_t0;
  }
  void Engine::reset_virial()
  {
    s_->virial = 0.0;
    s_->virial_yy = 0.0;
    s_->virial_t0 = s_->now;
    s_->wall_impulse0 = s_->wall_impulse;
    s_->lid_impulse0 = s_->lid_impulse;
  }

  /* ----------------------------------------------------------------------
   floor and lid pressures: momentum given per unit time and unit length
   over the virial window, and the normal (yy) collision-virial pressure
   they must equal in a steady state at g = 0
------------------------------------------------------------------------- */

  Pressures Engine::pressures() const
  {
    const State &s = *s_;
    Pressures p;
    p.window = virial_window();
    if (!(p.window > 0.0)) return p;
    const double per = 1.0 / (s.Lx * p.window);
    if (!s.periodic_y) p.floor = (s.wall_impulse - s.wall_impulse0) * per;
    if (s.lid) p.lid = (s.lid_impulse - s.lid_impulse0) * per;
    // height the centres can reach: the box, or floor to lid less a mean diameter
    double height = NAN;
    if (s.periodic_y) {
      height = s.Ly;
    } else if (s.lid) {
      double rsum = 0.0;
      for (int i = 0; i < s.n; ++i) rsum += s.radius_at(i, s.now);
      double yl, vl;
      s.lid_at(s.now, yl, vl);
      height = yl - s.ywall - 2.0 * rsum / s.n;
    }
    // virial theorem along y: sum m vy^2 (= KE at equipartition in 2D) plus
    // sum sigma J n_y^2 / dt = P (Lx x height)
    const double ke = energy().kinetic;
    p.virial = (ke + s.virial_yy / p.window) / (s.Lx * height);
    return p;
  }

  double Engine::compressibility() const
  {
    const double ke = energy().kinetic;
    const double dt = virial_window();
    if (!(dt > 0.0) || !(ke > 0.0)) return 0.0;
    // P A = N T + sum(sigma J) / (2 dt), N T = KE in 2D
    return 1.0 + s_->virial / (2.0 * dt * ke);
  }

  /* ----------------------------------------------------------------------
   brute-force overlap check at the current time (floor and lid included)
------------------------------------------------------------------------- */

  OverlapReport Engine::check_overlaps(double tolerance) const
  {
    const State &s = *s_;
    OverlapReport rep;
    rep.worst = -1.0e300;
    auto note = [&](double ov, long a, long b) {
      if (ov > tolerance) ++rep.pairs;
      if (ov > rep.worst) {
        rep.worst = ov;
        rep.id_a = a;
        rep.id_b = b;
      }
    };
    for_each_near_pair(s, [&](int i, int j, double dist) {
      const double sig = s.radius_at(i, s.now) + s.radius_at(j, s.now);
      note((sig - dist) / sig, s.id[i], s.id[j]);
    });
    double ylid = 0.0, vlid = 0.0;
    if (s.lid) s.lid_at(s.now, ylid, vlid);
    for (int i = 0; i < s.n; ++i) {
      double x, y, vx, vy;
      s.state_at(i, s.now, x, y, vx, vy);
      const double r = s.radius_at(i, s.now);
      if (!s.periodic_y) note((s.ywall - (y - r)) / r, s.id[i], -1);    // -1: the floor
      if (s.lid) note((y + r - ylid) / r, s.id[i], -2);                 // -2: the lid
    }
    return rep;
  }

  /* ---------------------------------------------------------------------- */

  std::string Engine::check_invariants() const
  {
    const State &s = *s_;
    if (!s.heap.valid()) return "event heap order broken";
    for (int i = 0; i < s.n; ++i) {
      if (s.heap.time_of(i) < s.now - 1e-9)
        return "event of atom " + std::to_string(s.id[i]) + " in the past";
      if (s.aux[i].kind != GRAIN) continue;
      const int32_t *l = &s.nb[static_cast<std::size_t>(i) * s.cap];
      for (int k = 0; k < s.aux[i].nnb; ++k) {
        const int j = l[k];
        const int32_t *lj = &s.nb[static_cast<std::size_t>(j) * s.cap];
        if (std::find(lj, lj + s.aux[j].nnb, i) == lj + s.aux[j].nnb)
          return "neighbour lists not symmetric: " + std::to_string(s.id[i]) + " " +
              std::to_string(s.id[j]);
      }
      // a disk stays inside its shell
      double x, y, vx, vy;
      s.state_at(i, s.now, x, y, vx, vy);
      const double dx = s.min_image_x(x - s.aux[i].bx), dy = s.min_image_y(y - s.aux[i].by);
      if (std::sqrt(dx * dx + dy * dy) > s.shell * (1.0 + 1e-9) + 1e-12)
        return "atom " + std::to_string(s.id[i]) + " left its neighbour shell";
    }
    return {};
  }

  /* ----------------------------------------------------------------------
   LAMMPS-style text dump (OVITO reads it; ITEM: TIME as dump_modify time)
------------------------------------------------------------------------- */

  void Engine::write_dump(const std::string &path, bool append) const
  {
    const State &s = *s_;
    std::FILE *fp = std::fopen(path.c_str(), append ? "a" : "w");
    if (!fp) throw IOError("cannot open dump file '" + path + "': " + std::strerror(errno));
    const std::vector<double> xy = positions(), v = velocities(), r = radii();
    const double ytop = s.periodic_y ? s.ylo + s.Ly : (s.lid ? lid_height() : s.ylo + s.Ly);
    bool ok =
        std::fprintf(fp, "ITEM: TIME\n%.16g\nITEM: TIMESTEP\n%ld\nITEM: NUMBER OF ATOMS\n%d\n",
                     s.now, s.dump_frames, s.n) >= 0;
    ok = std::fprintf(fp, "ITEM: BOX BOUNDS pp %s pp\n%.16g %.16g\n%.16g %.16g\n%.16g %.16g\n",
                      s.periodic_y ? "pp" : "ff", s.xlo, s.xlo + s.Lx, s.ylo, ytop, s.zlo,
                      s.zhi) >= 0 &&
        ok;
    ok = std::fprintf(fp, "ITEM: ATOMS id type radius x y z vx vy vz\n") >= 0 && ok;
    for (int i = 0; i < s.n && ok; ++i)
      ok = std::fprintf(fp, "%ld %d %.10g %.12g %.12g 0 %.10g %.10g 0\n", s.id[i], s.type[i], r[i],
                        xy[2 * i], xy[2 * i + 1], v[2 * i], v[2 * i + 1]) >= 0;
    ok = std::fclose(fp) == 0 && ok;
    if (!ok) throw IOError("cannot write dump file '" + path + "': " + std::strerror(errno));
    ++const_cast<State &>(s).dump_frames;
  }

  /* ----------------------------------------------------------------------
   checkpoints: every field of the state, bit for bit, so that a resumed
   run pops the same events in the same order as an uninterrupted one
------------------------------------------------------------------------- */

  namespace {

    // v4 stores the stroke ledger (model: ledger.h) through its visit();
    // v3 adds the global watchdog's running average; v2 and v3 files still
    // load (their ledger fields converted; v2's average restarts on resume,
    // which changes no trajectory)
    static constexpr int CHECKPOINT_VERSION = 4;
    static constexpr const char *CHECKPOINT_MAGIC = "sandswim-edmd-checkpoint v4";
    static constexpr const char *CHECKPOINT_MAGIC_V3 = "sandswim-edmd-checkpoint v3";
    static constexpr const char *CHECKPOINT_MAGIC_V2 = "sandswim-edmd-checkpoint v2";

    struct Writer {
      std::ofstream out;
      template <class T> void pod(T &v)
      {
        out.write(reinterpret_cast<const char *>(&v), sizeof(T));
      }
      template <class T, class A> void vec(std::vector<T, A> &v)
      {
        uint64_t k = v.size();
        pod(k);
        if (k) out.write(reinterpret_cast<const char *>(v.data()), sizeof(T) * k);
      }
      void str(std::string &v)
      {
        uint64_t k = v.size();
        pod(k);
        out.write(v.data(), static_cast<std::streamsize>(k));
      }
    };

    struct Reader {
      std::ifstream in;
      std::string name;
      void check()
      {
        if (!in) throw InputError("checkpoint '" + name + "' is truncated or unreadable");
      }
      template <class T> void pod(T &v)
      {
        in.read(reinterpret_cast<char *>(&v), sizeof(T));
        check();
      }
      template <class T, class A> void vec(std::vector<T, A> &v)
      {
        uint64_t k = 0;
        pod(k);
        if (k > (uint64_t(1) << 40)) throw InputError("checkpoint '" + name + "' is corrupt");
        v.resize(k);
        if (k) in.read(reinterpret_cast<char *>(v.data()), sizeof(T) * k);
        check();
      }
      void str(std::string &v)
      {
        uint64_t k = 0;
        pod(k);
        if (k > (uint64_t(1) << 32)) throw InputError("checkpoint '" + name + "' is corrupt");
        v.resize(k);
        in.read(&v[0], static_cast<std::streamsize>(k));
        check();
      }
    };

    /* ----------------------------------------------------------------------
     the swimmer's per-stroke fields of a v2/v3 checkpoint, into the ledger:
     the direction then was the one taken at t = 0 (kept: the resumed
     strokes continue the run's own projection); the per-phase totals are
     the closed strokes' rows plus the open stroke's
  ------------------------------------------------------------------------- */

    struct LegacyLedger {
      double ex = 1.0, ey = 0.0;
      double work_disk[2][4] = {{0.0}};
      double mid_x = 0.0, mid_y = 0.0;
      long strokes_done = 0;

      void restore(SwimmerState &w) const
      {
        std::vector<double> f;    // the ledger's fields in visit() order
        f.push_back(w.seg_index >= 0 ? 1.0 : 0.0);
        for (double c : {ex, ey, 0.0, mid_x, mid_y, 0.0}) f.push_back(c);
        f.push_back(static_cast<double>(strokes_done));
        f.push_back(static_cast<double>(strokes_done));
        for (const auto &d : work_disk)
          for (double v : d) f.push_back(v);
        double actuator_total = 0.0;
        for (int k = 0; k < 2; ++k)
          for (int ph = 0; ph < 4; ++ph) {
            double total = work_disk[k][ph];
            for (const StrokeRecord &r : w.records) total += r.work_disk[k][ph];
            f.push_back(total);
          }
        for (const StrokeRecord &r : w.records) actuator_total += r.work_actuator;
        f.push_back(0.0);    // the open stroke's actuator work: booked when it closes
        f.push_back(actuator_total);
        const StrokeRecord last = w.records.empty() ? StrokeRecord() : w.records.back();
        f.push_back(static_cast<double>(last.stroke));
        f.push_back(last.time);
        f.push_back(last.dx);
        for (const auto &d : last.work_disk)
          for (double v : d) f.push_back(v);
        f.push_back(last.work_actuator);
        std::size_t k = 0;
        StrokeLedger ledger;
        ledger.visit([&](auto &field) {
          using T = std::remove_reference_t<decltype(field)>;
          field = static_cast<T>(f.at(k++));
        });
        w.ledger = ledger;
      }
    };

    template <class Ar> void serialize(Ar &ar, State &s, int version)
    {
      ar.pod(s.n);
      ar.pod(s.LID);
      ar.pod(s.CLOCK);
      ar.pod(s.nslot);
      ar.pod(s.xlo);
      ar.pod(s.ylo);
      ar.pod(s.Lx);
      ar.pod(s.hLx);
      ar.pod(s.Ly);
      ar.pod(s.hLy);
      ar.pod(s.periodic_y);
      ar.pod(s.ywall);
      ar.pod(s.g);
      ar.pod(s.e_gg);
      ar.pod(s.e_sg);
      ar.pod(s.e_wall);
      ar.pod(s.e_lid);
      ar.pod(s.tc);
      ar.pod(s.zlo);
      ar.pod(s.zhi);
      ar.pod(s.force_general_kernel);    // (a "minimal kernel" flag before: same trajectories)
      ar.pod(s.force_gravity_kernel);
      ar.vec(s.disk);
      ar.vec(s.id);
      ar.vec(s.type);
      // the aux table in the checkpoint's column layout (same bytes as before)
      std::vector<uint8_t> kind(s.aux.size()), flags(s.aux.size());
      std::vector<int32_t> nnb(s.aux.size());
      std::vector<double> bx(s.aux.size()), by(s.aux.size());
      for (std::size_t i = 0; i < s.aux.size(); ++i) {
        kind[i] = s.aux[i].kind;
        flags[i] = s.aux[i].flags;
        nnb[i] = s.aux[i].nnb;
        bx[i] = s.aux[i].bx;
        by[i] = s.aux[i].by;
      }
      ar.vec(kind);
      ar.vec(flags);
      ar.vec(s.imgx);
      ar.vec(s.imgy);
      ar.vec(s.cold);
      ar.vec(s.sev);
      ar.vec(s.scount);
      s.heap.serialize(ar);
      ar.pod(s.now);
      ar.pod(s.shell);
      ar.pod(s.rmax);
      ar.pod(s.rmin);
      ar.pod(s.cap);
      ar.pod(s.cap_bound);
      ar.vec(s.nb);
      ar.vec(nnb);
      ar.vec(bx);
      ar.vec(by);
      s.aux.resize(kind.size());
      for (std::size_t i = 0; i < s.aux.size(); ++i) {
        s.aux[i].kind = kind[i];
        s.aux[i].flags = flags[i];
        s.aux[i].nnb = nnb[i];
        s.aux[i].bx = bx[i];
        s.aux[i].by = by[i];
      }
      ar.pod(s.ncx);
      ar.pod(s.ncy);
      ar.pod(s.csx);
      ar.pod(s.csy);
      ar.vec(s.head);
      std::vector<int32_t> cnext(s.aux.size());
      for (std::size_t i = 0; i < s.aux.size(); ++i) cnext[i] = s.aux[i].cnext;
      ar.vec(cnext);
      for (std::size_t i = 0; i < s.aux.size(); ++i) {
        s.aux[i].cnext = cnext[i];
        s.aux[i].rb = float_up(s.disk[i].r);
      }
      ar.vec(s.cprev);
      ar.vec(s.cell);
      for (Special *sp : {&s.lidlist, &s.swimlist[0], &s.swimlist[1]}) {
        ar.vec(sp->members);
        ar.vec(sp->slot);
        ar.pod(sp->bit);
      }
      ar.pod(s.lid);
      ar.pod(s.lid_y);
      ar.pod(s.lid_vy);
      ar.pod(s.lid_t);
      ar.pod(s.lid_mass);
      ar.pod(s.lid_Y);
      ar.pod(s.lid_shell);
      // swimmer: everything but the record vector is plain data
      SwimmerState &w = s.sw;
      ar.pod(w.on);
      ar.pod(w.disk);
      ar.pod(w.params);
      ar.pod(w.start);
      ar.pod(w.K);
      ar.pod(w.density);
      ar.pod(w.mass_area);
      ar.pod(w.h);
      ar.pod(w.seg_index);
      ar.pod(w.seg_sub);
      ar.pod(w.phase);
      ar.pod(w.seg_end);
      ar.pod(w.base_t);
      ar.pod(w.base_r);
      ar.pod(w.rate_r);
      ar.pod(w.kick_k);
      ar.pod(w.kick_t0);
      ar.pod(w.bx);
      ar.pod(w.by);
      ar.pod(w.bR);
      ar.pod(w.shell);
      // the stroke ledger (v4); v2 and v3 kept its fields apart, read below
      LegacyLedger legacy;
      if (version >= 4) {
        w.ledger.visit([&](auto &field) {
          ar.pod(field);
        });
      } else {
        ar.pod(legacy.ex);
        ar.pod(legacy.ey);
        ar.pod(legacy.work_disk);
      }
      ar.pod(w.stroke_inflation);
      ar.pod(w.stroke_kicks);
      ar.pod(w.stroke_U0);
      if (version < 4) {
        ar.pod(legacy.mid_x);
        ar.pod(legacy.mid_y);
        ar.pod(legacy.strokes_done);
      }
      ar.pod(w.total_inflation);
      ar.pod(w.total_kicks);
      ar.pod(w.total_mass);
      ar.pod(w.total_work);
      ar.pod(w.total_translation);
      ar.pod(w.total_disk_inflation);
      ar.pod(w.U_initial);
      ar.vec(w.records);
      if (version < 4) legacy.restore(w);
      ar.pod(s.dissipated);
      ar.pod(s.virial);
      ar.pod(s.virial_t0);
      ar.pod(s.wall_impulse);
      ar.pod(s.lid_impulse);
      ar.pod(s.virial_yy);
      ar.pod(s.wall_impulse0);
      ar.pod(s.lid_impulse0);
      ar.pod(s.energy0);
      ar.pod(s.max_contact_overlap);
      for (uint64_t *c : {&s.n_events, &s.n_pair, &s.n_wall, &s.n_lidc, &s.n_rebuild, &s.n_invalid,
                          &s.n_clock, &s.n_kick, &s.n_tc, &s.n_null, &s.n_swimmer})
        ar.pod(*c);
      ar.pod(s.wd_window);
      ar.pod(s.wd_max);
      ar.pod(s.next_dump);
      ar.pod(s.next_thermo);
      ar.pod(s.next_checkpoint);
      ar.pod(s.dump_frames);
      ar.str(s.log);
      if (version >= 3) {
        // the global watchdog: a resumed run trips exactly where an
        // uninterrupted one would (block size, rate and stall come from the scene)
        ar.pod(s.gw_left);
        ar.pod(s.gw_t);
        ar.pod(s.gw_hist_events);
        ar.pod(s.gw_hist_time);
        ar.pod(s.gw_blocks);
        ar.pod(s.gw_ring);
      }
    }

  }    // namespace

  void Engine::save_checkpoint(const std::string &path) const
  {
    const std::string tmp = path + ".tmp";
    {
      Writer w;
      w.out.open(tmp, std::ios::binary | std::ios::trunc);
      if (!w.out) throw InputError("cannot write checkpoint '" + path + "'");
      std::string magic = CHECKPOINT_MAGIC;
      w.str(magic);
      std::string scene = s_->scene.to_text();
      std::string base = s_->scene.base_dir;
      w.str(scene);
      w.str(base);
      serialize(w, *s_, CHECKPOINT_VERSION);
      w.out.flush();
      if (!w.out) throw InputError("writing checkpoint '" + path + "' failed");
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0)
      throw InputError("cannot move checkpoint into place at '" + path + "'");
  }

  Engine Engine::load_checkpoint(const std::string &path)
  {
    Reader r;
    r.name = path;
    r.in.open(path, std::ios::binary);
    if (!r.in) throw InputError("cannot open checkpoint '" + path + "'");
    std::string magic, scene_text, base;
    r.str(magic);
    const int version = magic == CHECKPOINT_MAGIC ? CHECKPOINT_VERSION
        : magic == CHECKPOINT_MAGIC_V3            ? 3
        : magic == CHECKPOINT_MAGIC_V2            ? 2
                                                  : 0;
    if (version == 0) {
      if (magic.rfind("sandswim-edmd-checkpoint ", 0) == 0)
        throw InputError("checkpoint '" + path + "' has format '" + magic +
                         "'; this build reads '" + CHECKPOINT_MAGIC + "', v3 and v2 only");
      throw InputError("'" + path + "' is not a sandswim-edmd checkpoint");
    }
    r.str(scene_text);
    r.str(base);
    Engine e;
    e.s_->scene = Scene::from_text(scene_text, path + " (scene)");
    e.s_->scene.base_dir = base;
    State &st = *e.s_;
    serialize(r, st, version);
    // block size, rate and stall from the scene; the running average from
    // the file (v3) or started afresh (v2)
    const uint64_t left = st.gw_left;
    const double gw_t = st.gw_t, hist_events = st.gw_hist_events, hist_time = st.gw_hist_time;
    const int blocks = st.gw_blocks;
    int32_t ring[State::GW_RING];
    std::copy(st.gw_ring, st.gw_ring + State::GW_RING, ring);
    global_watchdog_reset(st, st.scene);
    if (version >= 3) {
      st.gw_left = std::min(left, st.gw_block);
      st.gw_t = gw_t;
      st.gw_hist_events = hist_events;
      st.gw_hist_time = hist_time;
      st.gw_blocks = blocks;
      std::copy(ring, ring + State::GW_RING, st.gw_ring);
    }
    e.open_outputs(true);
    return e;
  }

  /* ---------------------------------------------------------------------- */

  void Engine::use_general_kernel(bool on)
  {
    s_->force_general_kernel = on;
  }

  std::string Engine::kernel() const
  {
    const int k = kernel_index(*s_);
    std::string name = (k & 1) ? "gravity" : "flat";
    if (k & 2) name += " walls";
    if (k & 4) name += " swimmer";
    if (k & 8) name += " dissipation";
    return name;
  }

  void Engine::use_gravity_kernel(bool on)
  {
    s_->force_gravity_kernel = on;
  }

}    // namespace edmd
}    // namespace sandswim
