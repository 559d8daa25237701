/* ----------------------------------------------------------------------
   sandswim - event-driven engine (internal): the state: disks, their
   cold data and aux records, the special bodies' member lists, the
   swimmer's state, State, and moving a disk or the lid to "now"
   (core.h has the overview of the algorithm)
------------------------------------------------------------------------- */

#ifndef SANDSWIM_EDMD_STATE_H
#define SANDSWIM_EDMD_STATE_H

#include "event_calendar.h"
#include "ledger.h"
#include "event_times.h"
#include "scene.h"
#include "stroke.h"
#include "stroke_file.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

// the hot helpers the kernels must inline whatever else shares their
// translation unit (advance, advance_lid, wrap): GCC's heuristics otherwise
// decide by what else the file holds, and when the setup moved out of
// engine.cpp advance<F> and wrap went out of line, +2.1% instructions a
// collision in the main case (bench/features_off.sh)
#if defined(__GNUC__)
#define SANDSWIM_EDMD_ALWAYS_INLINE __attribute__((always_inline)) inline
#else
#define SANDSWIM_EDMD_ALWAYS_INLINE inline
#endif

#ifndef NDEBUG
#define SANDSWIM_EDMD_DEBUG_CHECK(cond, msg)               \
  do {                                                     \
    if (!(cond)) throw std::logic_error(std::string(msg)); \
  } while (0)
#else
#define SANDSWIM_EDMD_DEBUG_CHECK(cond, msg) \
  do {                                       \
  } while (0)
#endif

namespace sandswim {
namespace edmd {

  template <bool G, bool W, bool S, bool D, bool R = false> struct Features {
    static constexpr bool GRAVITY = G;        // parabolic flights
    static constexpr bool WALLS = W;          // the floor and/or the lid
    static constexpr bool SWIMMER = S;        // two growing disks, the stroke clock
    static constexpr bool DISSIPATION = D;    // a restitution < 1 (and the TC model)
    // a disk driven at a constant velocity (driven.cpp: its own kernels,
    // outside the table of the 16 combinations above, so that they do not
    // change what the compiler makes of those)
    static constexpr bool DRIVEN = R;
    // the per-disk collapse watchdog: only where events can pile up (an
    // inelastic collapse, a disk squeezed by the swimmer or resting on the
    // floor); the global runaway watchdog runs in every kernel
    static constexpr bool WATCH = G || S || D;
    static constexpr int INDEX =
        (G ? 1 : 0) | (W ? 2 : 0) | (S ? 4 : 0) | (D ? 8 : 0) | (R ? 16 : 0);
  };

  // one cache line per disk: what a neighbour's prediction reads, and the
  // disk's own event (its time lives in the calendar) and collision counter
  struct alignas(64) Disk {
    double x, y;        // position at time t (x in [0, Lx))
    double vx, vy;      // velocity at time t
    double t;           // time of this state
    double r;           // radius at time t
    uint32_t count;     // collision counter: bumped at every change of trajectory
    int32_t partner;    // event partner: particle, LID slot, or -1
    uint32_t pcount;    // partner's counter when the event was predicted
    int32_t type;       // EventType
  };

  // what only collisions read (and the watchdog, which runs at collisions)
  struct alignas(32) Cold {
    double m;             // mass
    double tlast;         // time of the last collision (TC model)
    double wd_start;      // start of the watchdog window
    uint32_t wd_count;    // events in the watchdog window
    uint32_t pad;
  };

  // EV_DRIVEN: a grain meets the driven disk (in the grain's slot)
  enum EventType : int32_t {
    EV_NONE = 0,
    EV_PAIR,
    EV_WALL,
    EV_LID,
    EV_REBUILD,
    EV_CLOCK,
    EV_DRIVEN
  };

  struct Event {
    double t;
    int32_t type;
    int32_t partner;    // particle, LID slot, or -1
    uint32_t pcount;    // partner's collision counter when predicted
    uint32_t pad;
  };

  enum Kind : uint8_t { GRAIN = 0, ANTERIOR = 1, POSTERIOR = 2, DRIVEN_DISK = 3 };
  enum Flag : uint8_t { NEAR_WALL = 1, NEAR_LID = 2, NEAR_A = 4, NEAR_P = 8, NEAR_D = 16 };

  // what a prediction and a list rebuild read of a disk besides its Disk
  // line, in one 32-byte record: the build position of its neighbour list,
  // the list's length, the next disk in its cell, its radius rounded up to a
  // float (list rebuilds only: a larger radius can only add neighbours), its
  // kind and its special-body flags
  struct alignas(32) Aux {
    double bx = 0.0, by = 0.0;    // build position (cell grid, shell centre)
    int32_t nnb = 0;              // neighbour-list length
    int32_t cnext = -1;           // next disk in the same cell, or -1
    float rb = 0.0f;              // radius rounded up (>= the radius)
    uint8_t kind = 0;             // Kind
    uint8_t flags = 0;            // Flag bits
  };

  // a float not below r
  inline float float_up(double r)
  {
    float f = static_cast<float>(r);
    if (static_cast<double>(f) < r) f = std::nextafter(f, std::numeric_limits<float>::infinity());
    return f;
  }

  // member list of a special body with O(1) insert and remove
  struct Special {
    std::vector<int32_t> members;
    std::vector<int32_t> slot;    // per particle: index in members, or -1
    uint8_t bit = 0;

    void init(int n, uint8_t b)
    {
      members.clear();
      slot.assign(n, -1);
      bit = b;
    }
    bool has(int i) const { return slot[i] >= 0; }
    void add(int i, std::vector<Aux> &aux)
    {
      if (slot[i] >= 0) return;
      slot[i] = static_cast<int32_t>(members.size());
      members.push_back(i);
      aux[i].flags |= bit;
    }
    void remove(int i, std::vector<Aux> &aux)
    {
      const int k = slot[i];
      if (k < 0) return;
      const int last = members.back();
      members[k] = last;
      slot[last] = k;
      members.pop_back();
      slot[i] = -1;
      aux[i].flags &= static_cast<uint8_t>(~bit);
    }
    void clear(std::vector<Aux> &aux)
    {
      for (int i : members) {
        slot[i] = -1;
        aux[i].flags &= static_cast<uint8_t>(~bit);
      }
      members.clear();
    }
  };

  struct SwimmerState {
    bool on = false;
    int disk[2] = {-1, -1};    // particle index of anterior, posterior
    StrokeParams params;
    double start = 0.0;
    double K = 0.0;
    double density = 0.0;
    bool mass_area = true;
    double h = 0.0;    // kick interval

    // current rate segment: radius_k(t) = base_r[k] + rate_r[k] (t - base_t)
    long seg_index = -1;    // phase index since the clock start; -1 before it
    int seg_sub = 0;        // 1 after the deflation ended within phase B or D
    int phase = -1;         // 0..3 = A..D, -1 before the start
    double seg_end = 0.0;
    double base_t = 0.0;
    double base_r[2] = {0.0, 0.0};
    double rate_r[2] = {0.0, 0.0};

    // bond kicks at kick_t0 + (k + 1/2) h
    long kick_k = 0;
    double kick_t0 = 0.0;

    // bounding disks
    double bx[2] = {0.0, 0.0}, by[2] = {0.0, 0.0}, bR[2] = {0.0, 0.0};
    double shell = 0.0;

    // the model's per-stroke book (ledger.h): direction and origin from the
    // clock's start, each disk's work per phase, the strokes it closed
    StrokeLedger ledger;

    // accounting: the actuators of the open stroke (booked in the ledger
    // when it closes), and totals since t = 0
    double stroke_inflation = 0.0, stroke_kicks = 0.0, stroke_U0 = 0.0;
    double total_inflation = 0.0;                // all actuator inflation work (J dsigma/dt)
    double total_kicks = 0.0;                    // kinetic energy the bond kicks gave the disks
    double total_mass = 0.0;                     // energy change from mass following area
    double total_work[2] = {0.0, 0.0};           // on the surroundings, per disk
    double total_translation[2] = {0.0, 0.0};    // of which translation J n.(v-+v+)/2
    double total_disk_inflation[2] = {0.0, 0.0};
    double U_initial = 0.0;
    std::vector<StrokeRecord> records;
  };

  // the driven disk: one disk moving at a prescribed constant velocity,
  // unaffected by gravity and by its collisions (infinite mass), with the
  // momentum and energy it gives the grains (docs/edmd.md, The driven disk)
  struct DrivenState {
    bool on = false;
    int disk = -1;                // particle index
    double vx = 0.0, vy = 0.0;    // its velocity
    // bounding disk (build position, radius) and its shell
    double bx = 0.0, by = 0.0, bR = 0.0, shell = 0.0;
    double impulse[2] = {0.0, 0.0};    // momentum the grains gave the driven disk since t = 0
    double work = 0.0;                 // work of the drive on the grains since t = 0
    uint64_t collisions = 0;
  };

  struct State {
    Scene scene;
    int n = 0;
    int LID = 0, CLOCK = 0, nslot = 0;
    double xlo = 0.0, ylo = 0.0;    // file coordinates of the internal origin
    double Lx = 0.0, hLx = 0.0, Ly = 0.0, hLy = 0.0;
    bool periodic_y = false;
    double ywall = 0.0;
    double g = 0.0;
    double e_gg = 1.0, e_sg = 1.0, e_wall = 1.0, e_lid = 1.0, tc = 0.0;
    double v_elastic = 0.0;    // scene key elastic_below: slower impacts are elastic
    double zlo = -0.5, zhi = 0.5;
    bool force_general_kernel = false;    // benchmarks, tests: every effect's code in the loop
    bool force_gravity_kernel = false;    // benchmarks only: parabolic code with g = 0

    // particles
    std::vector<Disk> disk;
    std::vector<long> id;
    std::vector<int32_t> type;
    std::vector<Aux> aux;    // kind, flags, build position, list length
    std::vector<int32_t> imgx, imgy;
    std::vector<Cold> cold;
    std::vector<Event> sev;          // events of the lid and clock slots
    std::vector<uint32_t> scount;    // counters of the lid and clock slots
    EventCalendar calendar;
    double now = 0.0;

    // neighbour lists
    double shell = 0.0;
    double rmax = 0.0, rmin = 0.0;    // grain radii
    int cap = 0;
    int cap_bound = 0;          // geometric bound from core exclusion
    std::vector<int32_t> nb;    // lists, stride cap; lengths and build positions in aux

    // cells of build positions
    int ncx = 1, ncy = 1;
    double csx = 1.0, csy = 1.0;
    std::vector<int32_t> head, cprev, cell;    // cnext lives in aux

    // specials
    Special lidlist, swimlist[2];

    // lid
    bool lid = false;
    double lid_y = 0.0, lid_vy = 0.0, lid_t = 0.0, lid_mass = 0.0, lid_Y = 0.0, lid_shell = 0.0;

    SwimmerState sw;

    // tallies
    double dissipated = 0.0;
    double virial = 0.0;                             // sum of sigma J over pair collisions
    double virial_t0 = 0.0;                          // start of the virial window
    double wall_impulse = 0.0, lid_impulse = 0.0;    // since the start
    double virial_yy = 0.0;    // sum of sigma J n_y^2 (normal part), same window
    double wall_impulse0 = 0.0, lid_impulse0 = 0.0;    // at the window's start
    double energy0 = 0.0;
    double max_contact_overlap = 0.0;    // max (sigma - |dr|)/sigma seen at a collision
    uint64_t n_events = 0, n_pair = 0, n_wall = 0, n_lidc = 0, n_rebuild = 0, n_invalid = 0;
    uint64_t n_clock = 0, n_kick = 0, n_tc = 0, n_null = 0, n_swimmer = 0;
    uint64_t n_slow = 0;    // collisions made elastic by the slow-impact rule

    // watchdog
    double wd_window = 1e-6;
    uint32_t wd_max = 1000;

    // global runaway watchdog (in checkpoints from v3: a resumed run trips
    // where the uninterrupted one would)
    static constexpr int GW_RING = 256;    // last event slots, to name the culprits
    uint64_t gw_block = 100000, gw_left = 100000;
    double gw_rate = 1e4, gw_stall = 1e-9;
    double gw_t = 0.0;                                  // start of the current block
    double gw_hist_events = 0.0, gw_hist_time = 0.0;    // blocks before it
    int gw_blocks = 0;
    int32_t gw_ring[GW_RING] = {0};

    // outputs (indices of the next output time)
    long next_dump = 1, next_thermo = 1, next_checkpoint = 1, dump_frames = 0;

    StrokeFileWriter strokes_out;    // not part of a checkpoint
    std::string log;

    // the driven disk and its member list (last: the hot fields keep their offsets)
    DrivenState drv;
    Special drvlist;
    // the momentum sink (scene key momentum_every): its next time's index,
    // the x momentum and the kinetic energy it took from the grains
    long next_sink = 1;
    double sink_momentum = 0.0, sink_energy = 0.0;

    /* -------------------------------------------------------------------- */

    double min_image_x(double dx) const
    {
      if (dx > hLx) return dx - Lx;
      if (dx < -hLx) return dx + Lx;
      return dx;
    }
    double min_image_y(double dy) const
    {
      if (!periodic_y) return dy;
      if (dy > hLy) return dy - Ly;
      if (dy < -hLy) return dy + Ly;
      return dy;
    }

    int cell_col(double x) const
    {
      int c = static_cast<int>(x / csx);
      if (c >= ncx) c -= ncx;
      if (c < 0) c += ncx;
      if (c >= ncx || c < 0) c = 0;
      return c;
    }
    int cell_row(double y) const
    {
      if (periodic_y) {
        int r = static_cast<int>(std::floor(y / csy));
        r %= ncy;
        if (r < 0) r += ncy;
        return r;
      }
      const double f = std::floor(y / csy);
      if (f < 0.0) return 0;
      if (f >= ncy - 1) return ncy - 1;
      return static_cast<int>(f);
    }

    void cell_insert(int i, int c)
    {
      cell[i] = c;
      cprev[i] = -1;
      aux[i].cnext = head[c];
      if (head[c] >= 0) cprev[head[c]] = i;
      head[c] = i;
    }
    void cell_remove(int i)
    {
      const int c = cell[i];
      if (cprev[i] >= 0)
        aux[cprev[i]].cnext = aux[i].cnext;
      else
        head[c] = aux[i].cnext;
      if (aux[i].cnext >= 0) cprev[aux[i].cnext] = cprev[i];
      cell[i] = -1;
    }

    // distinct cell columns within `reach` columns of c (periodic)
    int columns_around(int c, int reach, int *out) const
    {
      if (2 * reach + 1 >= ncx) {
        for (int k = 0; k < ncx; ++k) out[k] = k;
        return ncx;
      }
      int m = 0;
      for (int k = -reach; k <= reach; ++k) out[m++] = ((c + k) % ncx + ncx) % ncx;
      return m;
    }
    int rows_around(int r, int reach, int *out) const
    {
      int m = 0;
      if (periodic_y) {
        if (2 * reach + 1 >= ncy) {
          for (int k = 0; k < ncy; ++k) out[k] = k;
          return ncy;
        }
        for (int k = -reach; k <= reach; ++k) out[m++] = ((r + k) % ncy + ncy) % ncy;
        return m;
      }
      const int lo = std::max(0, r - reach), hi = std::min(ncy - 1, r + reach);
      for (int k = lo; k <= hi; ++k) out[m++] = k;
      return m;
    }

    void nb_add(int i, int j)
    {
      if (aux[i].nnb >= cap) grow_lists(cap + cap / 2 + 2);
      nb[static_cast<std::size_t>(i) * cap + aux[i].nnb++] = j;
    }
    // a wider stride for every list (rare: the stride starts at the largest
    // list of the start configuration plus a margin)
    void grow_lists(int newcap)
    {
      if (newcap > cap_bound)
        throw std::logic_error("edmd: neighbour list beyond its geometric bound " +
                               std::to_string(cap_bound));
      std::vector<int32_t> wider(static_cast<std::size_t>(n) * newcap, -1);
      for (int i = 0; i < n; ++i)
        std::copy(&nb[static_cast<std::size_t>(i) * cap],
                  &nb[static_cast<std::size_t>(i) * cap] + aux[i].nnb,
                  &wider[static_cast<std::size_t>(i) * newcap]);
      nb.swap(wider);
      cap = newcap;
    }
    void nb_remove(int i, int j)
    {
      int32_t *l = &nb[static_cast<std::size_t>(i) * cap];
      const int k = aux[i].nnb;
      for (int a = 0; a < k; ++a)
        if (l[a] == j) {
          l[a] = l[k - 1];
          --aux[i].nnb;
          return;
        }
    }

    /* --------------------------------------------------------------------
     swimmer radius and natural length at time t
  -------------------------------------------------------------------- */

    double sw_radius(int k, double t) const
    {
      return sw.base_r[k] + sw.rate_r[k] * (t - sw.base_t);
    }
    int sw_index(int i) const { return aux[i].kind == ANTERIOR ? 0 : 1; }
    double rate_of(int i) const { return aux[i].kind == GRAIN ? 0.0 : sw.rate_r[sw_index(i)]; }
    double l0_at(double t) const
    {
      if (!sw.on) return 0.0;
      if (t < sw.start) return sw.params.lminus;
      return Stroke(sw.params).at(t - sw.start).l0;
    }

    // disk d (= disk[i]) back into the box after a move of less than a box
    // length, counting the periodic images it crossed
    SANDSWIM_EDMD_ALWAYS_INLINE void wrap(Disk &d, int i)
    {
      if (d.x >= Lx) {
        d.x -= Lx;
        ++imgx[i];
      } else if (d.x < 0.0) {
        d.x += Lx;
        --imgx[i];
        if (d.x >= Lx) d.x = 0.0;
      }
      if (periodic_y) {
        if (d.y >= Ly) {
          d.y -= Ly;
          ++imgy[i];
        } else if (d.y < 0.0) {
          d.y += Ly;
          --imgy[i];
          if (d.y >= Ly) d.y = 0.0;
        }
      }
    }

    // state of particle i at time "now" without touching it
    void state_at(int i, double t, double &x, double &y, double &vx, double &vy) const
    {
      const Disk &d = disk[i];
      const double dt = t - d.t;
      x = d.x + d.vx * dt;
      y = d.y + d.vy * dt - 0.5 * g * dt * dt;
      vx = d.vx;
      vy = d.vy - g * dt;
    }
    // any disk, the driven one included (which flies straight: no gravity);
    // not for the kernels, which never ask it for the driven disk
    void body_at(int i, double t, double &x, double &y, double &vx, double &vy) const
    {
      if (aux[i].kind != DRIVEN_DISK) {
        state_at(i, t, x, y, vx, vy);
        return;
      }
      const Disk &d = disk[i];
      x = d.x + d.vx * (t - d.t);
      y = d.y + d.vy * (t - d.t);
      vx = d.vx;
      vy = d.vy;
    }
    bool fixed_radius(int i) const { return aux[i].kind == GRAIN || aux[i].kind == DRIVEN_DISK; }
    double radius_at(int i, double t) const
    {
      return fixed_radius(i) ? disk[i].r : sw_radius(sw_index(i), t);
    }
    double mass_at(int i, double t) const
    {
      if (fixed_radius(i) || !sw.mass_area) return cold[i].m;
      return disk_mass(sw.density, 2.0 * radius_at(i, t), 2);    // src/model/stroke.h
    }
    void lid_at(double t, double &y, double &vy) const
    {
      const double dt = t - lid_t;
      y = lid_y + lid_vy * dt - 0.5 * g * dt * dt;
      vy = lid_vy - g * dt;
    }
  };

  /* ----------------------------------------------------------------------
   bring particle i to "now" (positions, and a swimmer disk's radius and
   mass, tallying the energy the mass change creates)
------------------------------------------------------------------------- */

  template <class F> SANDSWIM_EDMD_ALWAYS_INLINE void advance(State &s, int i)
  {
    Disk &d = s.disk[i];
    const double dt = s.now - d.t;
    d.x += d.vx * dt;
    if (F::GRAVITY) {
      d.y += (d.vy - 0.5 * s.g * dt) * dt;
      d.vy -= s.g * dt;
    } else {
      d.y += d.vy * dt;
    }
    d.t = s.now;
    s.wrap(d, i);
    if (F::SWIMMER && s.aux[i].kind != GRAIN) {
      const int k = s.sw_index(i);
      d.r = s.sw_radius(k, s.now);
      if (s.sw.mass_area) {
        const double m = disk_mass(s.sw.density, 2.0 * d.r, 2);    // src/model/stroke.h
        const double v2 = d.vx * d.vx + d.vy * d.vy;
        Cold &c = s.cold[i];
        s.sw.total_mass += (m - c.m) * (0.5 * v2 + s.g * d.y);
        c.m = m;
      }
    }
  }

  template <class F> SANDSWIM_EDMD_ALWAYS_INLINE void advance_lid(State &s)
  {
    const double dt = s.now - s.lid_t;
    if (F::GRAVITY) {
      s.lid_y += (s.lid_vy - 0.5 * s.g * dt) * dt;
      s.lid_vy -= s.g * dt;
    } else {
      s.lid_y += s.lid_vy * dt;
    }
    s.lid_t = s.now;
  }

}    // namespace edmd
}    // namespace sandswim

#endif
