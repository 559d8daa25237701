/* ----------------------------------------------------------------------
   sandswim - event-driven engine: state and event kernels (internal)

   Algorithm (docs/edmd.md has the long form):
   - one event per slot (disk, lid, swimmer clock) in an indexed heap;
     an event names its partner and the partner's collision counter at
     prediction time; a popped event whose partner has changed its
     trajectory since is stale and only makes its owner predict again
   - lazy state: a disk's (x, y, v) is stored at its own time t and moved
     to "now" only when it takes part in an event
   - neighbour lists with a shell (Donev-style bounding disks): disk i stays
     within `shell` of its build position b_i until its rebuild event;
     i and j are neighbours when their bounding disks overlap; the lists
     are symmetric, so prediction only scans them; the cell grid holds
     build positions, which change only at rebuilds: no cell-crossing events
   - the lid and the two swimmer disks are "special bodies": not in the
     grid, each with its own member list of the grains that can reach it,
     and a flag bit on each member so a grain checks them without a scan
   - the kernels are templates on Features, one flag per optional effect:
     GRAVITY (parabolic flights, or straight ones with no g arithmetic at
     all), WALLS (floor and lid), SWIMMER, DISSIPATION (restitution < 1 and
     the TC model); the engine runs the kernel with exactly the scene's
     effects (engine.cpp, dispatch_run), so an effect that is off has no
     code in the event loop.  The general kernel (WALLS, SWIMMER and
     DISSIPATION compiled in, each switched by the scene at run time) is
     kept for benchmarks and for a test that every specialised kernel
     takes its trajectory bit for bit
------------------------------------------------------------------------- */

#ifndef SANDSWIM_EDMD_CORE_H
#define SANDSWIM_EDMD_CORE_H

#include "event_calendar.h"
#include "ledger.h"
#include "predict.h"
#include "scene.h"
#include "stroke.h"
#include "stroke_file.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#include <stdexcept>
#include <string>
#include <vector>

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

  template <bool G, bool W, bool S, bool D> struct Features {
    static constexpr bool GRAVITY = G;        // parabolic flights
    static constexpr bool WALLS = W;          // the floor and/or the lid
    static constexpr bool SWIMMER = S;        // two growing disks, the stroke clock
    static constexpr bool DISSIPATION = D;    // a restitution < 1 (and the TC model)
    // the per-disk collapse watchdog: only where events can pile up (an
    // inelastic collapse, a disk squeezed by the swimmer or resting on the
    // floor); the global runaway watchdog runs in every kernel
    static constexpr bool WATCH = G || S || D;
    static constexpr int INDEX = (G ? 1 : 0) | (W ? 2 : 0) | (S ? 4 : 0) | (D ? 8 : 0);
  };

  // one cache line per disk: what a neighbour's prediction reads, and the
  // disk's own event (its time lives in the heap) and collision counter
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

  enum EventType : int32_t { EV_NONE = 0, EV_PAIR, EV_WALL, EV_LID, EV_REBUILD, EV_CLOCK };

  struct Event {
    double t;
    int32_t type;
    int32_t partner;    // particle, LID slot, or -1
    uint32_t pcount;    // partner's collision counter when predicted
    uint32_t pad;
  };

  enum Kind : uint8_t { GRAIN = 0, ANTERIOR = 1, POSTERIOR = 2 };
  enum Flag : uint8_t { NEAR_WALL = 1, NEAR_LID = 2, NEAR_A = 4, NEAR_P = 8 };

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
    EventCalendar heap;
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
    void wrap(Disk &d, int i)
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
    double radius_at(int i, double t) const
    {
      return aux[i].kind == GRAIN ? disk[i].r : sw_radius(sw_index(i), t);
    }
    double mass_at(int i, double t) const
    {
      if (aux[i].kind == GRAIN || !sw.mass_area) return cold[i].m;
      const double r = radius_at(i, t);
      return sw.density * M_PI * r * r;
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

  template <class F> inline void advance(State &s, int i)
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
        const double m = s.sw.density * M_PI * d.r * d.r;
        const double v2 = d.vx * d.vx + d.vy * d.vy;
        Cold &c = s.cold[i];
        s.sw.total_mass += (m - c.m) * (0.5 * v2 + s.g * d.y);
        c.m = m;
      }
    }
  }

  template <class F> inline void advance_lid(State &s)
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

  /* ---------------------------------------------------------------------- */

  inline uint32_t count_of(const State &s, int slot)
  {
    return slot < s.n ? s.disk[slot].count : s.scount[slot - s.n];
  }

  // event of disk i (a particle partner, or the lid, or none)
  inline void set_event(State &s, int i, double tau, int type, int partner)
  {
    Disk &d = s.disk[i];
    d.type = type;
    d.partner = partner;
    d.pcount = partner >= 0 ? count_of(s, partner) : 0u;
    s.heap.update(i, s.now + tau);
  }

  // event of the lid or the clock slot
  inline void set_special_event(State &s, int slot, double tau, int type, int partner)
  {
    Event &e = s.sev[slot - s.n];
    e.t = s.now + tau;
    e.type = type;
    e.partner = partner;
    e.pcount = partner >= 0 ? count_of(s, partner) : 0u;
    s.heap.update(slot, e.t);
  }

  // any slot's event, with its time from the heap
  inline Event event_of(const State &s, int slot)
  {
    if (slot >= s.n) return s.sev[slot - s.n];
    const Disk &d = s.disk[slot];
    return Event{s.heap.time_of(slot), d.type, d.partner, d.pcount, 0u};
  }

  /* ----------------------------------------------------------------------
   `ok ? a : b` and max(x, 0) without branches, by bit masks: the approach
   test is a coin flip per neighbour, and the compiler makes branches of
   the ternaries, which would be mispredicted half the time
------------------------------------------------------------------------- */

  inline double select_double(bool ok, double a, double b)
  {
    uint64_t ba, bb;
    std::memcpy(&ba, &a, sizeof ba);
    std::memcpy(&bb, &b, sizeof bb);
    const uint64_t mask = static_cast<uint64_t>(0) - static_cast<uint64_t>(ok);
    const uint64_t r = (ba & mask) | (bb & ~mask);
    double out;
    std::memcpy(&out, &r, sizeof out);
    return out;
  }

  // `ok ? t : NEVER`
  inline double select_time(bool ok, double t)
  {
    return select_double(ok, t, NEVER);
  }

  inline double max_zero(double x)
  {
#if defined(__SSE2__)
    return _mm_cvtsd_f64(_mm_max_sd(_mm_set_sd(x), _mm_setzero_pd()));
#else
    return x > 0.0 ? x : 0.0;
#endif
  }

  /* ----------------------------------------------------------------------
   shell exit of a grain
------------------------------------------------------------------------- */

  template <class F> inline double rebuild_tau(const State &s, int i)
  {
    const Disk &d = s.disk[i];
    const double d0x = s.min_image_x(d.x - s.aux[i].bx);
    const double d0y = s.min_image_y(d.y - s.aux[i].by);
    if (F::GRAVITY)
      return shell_time_bound(std::sqrt(d0x * d0x + d0y * d0y),
                              std::sqrt(d.vx * d.vx + d.vy * d.vy), s.g, s.shell);
    return shell_time(d0x, d0y, d.vx, d.vy, s.shell);
  }

  /* ----------------------------------------------------------------------
   predictions; the particle is at "now"
------------------------------------------------------------------------- */

  template <class F> void predict_swimmer(State &s, int i);

  template <class F> void predict(State &s, int i)
  {
    if (F::SWIMMER && s.aux[i].kind != GRAIN) {
      predict_swimmer<F>(s, i);
      return;
    }
    const Disk di = s.disk[i];
    const double now = s.now;
    double best = rebuild_tau<F>(s, i);
    int type = EV_REBUILD, partner = -1;

    const int32_t *list = &s.nb[static_cast<std::size_t>(i) * s.cap];
    const int nn = s.aux[i].nnb;
    // start every neighbour's cache line on its way before the first is used
    for (int k = 0; k < nn; ++k) __builtin_prefetch(&s.disk[list[k]]);
    int k = 0;
#if defined(__SSE2__) && !defined(SANDSWIM_EDMD_SCALAR)
    // two neighbours at a time: lane by lane the same IEEE operations in the
    // same order as the scalar loop below, so the same roots bit for bit
    if (nn >= 2) {
      const __m128d zero = _mm_setzero_pd();
      const __m128d never = _mm_set1_pd(NEVER);
      const __m128d vnow = _mm_set1_pd(now);
      const __m128d xi = _mm_set1_pd(di.x), yi = _mm_set1_pd(di.y);
      const __m128d vxi = _mm_set1_pd(di.vx), vyi = _mm_set1_pd(di.vy);
      const __m128d ri = _mm_set1_pd(di.r);
      const __m128d Lx = _mm_set1_pd(s.Lx), hLx = _mm_set1_pd(s.hLx), mhLx = _mm_set1_pd(-s.hLx);
      const __m128d Ly = _mm_set1_pd(s.Ly), hLy = _mm_set1_pd(s.hLy), mhLy = _mm_set1_pd(-s.hLy);
      const __m128d half_g = _mm_set1_pd(0.5 * s.g), g = _mm_set1_pd(s.g);
      // x - L where x > h, x + L where x < -h, else x (min_image_x's branches)
      auto image = [](__m128d x, __m128d L, __m128d h, __m128d mh) {
        const __m128d hi = _mm_cmpgt_pd(x, h), lo = _mm_cmplt_pd(x, mh);
        const __m128d mid = _mm_andnot_pd(_mm_or_pd(hi, lo), x);
        return _mm_or_pd(
            mid, _mm_or_pd(_mm_and_pd(hi, _mm_sub_pd(x, L)), _mm_and_pd(lo, _mm_add_pd(x, L))));
      };
      for (; k + 1 < nn; k += 2) {
        const int j0 = list[k], j1 = list[k + 1];
        const Disk &a = s.disk[j0];
        const Disk &b = s.disk[j1];
        const __m128d dt = _mm_sub_pd(vnow, _mm_setr_pd(a.t, b.t));
        const __m128d vxj = _mm_setr_pd(a.vx, b.vx), vyj = _mm_setr_pd(a.vy, b.vy);
        __m128d dx = _mm_sub_pd(_mm_add_pd(_mm_setr_pd(a.x, b.x), _mm_mul_pd(vxj, dt)), xi);
        __m128d dy = _mm_sub_pd(_mm_add_pd(_mm_setr_pd(a.y, b.y), _mm_mul_pd(vyj, dt)), yi);
        __m128d dvy = _mm_sub_pd(vyj, vyi);
        if (F::GRAVITY) {
          dy = _mm_sub_pd(dy, _mm_mul_pd(_mm_mul_pd(half_g, dt), dt));
          dvy = _mm_sub_pd(dvy, _mm_mul_pd(g, dt));
        }
        dx = image(dx, Lx, hLx, mhLx);
        if (s.periodic_y) dy = image(dy, Ly, hLy, mhLy);
        const __m128d dvx = _mm_sub_pd(vxj, vxi);
        const __m128d bb = _mm_add_pd(_mm_mul_pd(dx, dvx), _mm_mul_pd(dy, dvy));
        const __m128d sig = _mm_add_pd(ri, _mm_setr_pd(a.r, b.r));
        const __m128d c =
            _mm_sub_pd(_mm_add_pd(_mm_mul_pd(dx, dx), _mm_mul_pd(dy, dy)), _mm_mul_pd(sig, sig));
        const __m128d v2 = _mm_add_pd(_mm_mul_pd(dvx, dvx), _mm_mul_pd(dvy, dvy));
        const __m128d disc = _mm_sub_pd(_mm_mul_pd(bb, bb), _mm_mul_pd(v2, c));
        const __m128d den = _mm_sub_pd(_mm_sqrt_pd(_mm_max_pd(disc, zero)), bb);
        const __m128d ok = _mm_and_pd(_mm_cmplt_pd(bb, zero), _mm_cmpge_pd(disc, zero));
        const __m128d tau = _mm_or_pd(_mm_and_pd(ok, _mm_div_pd(_mm_max_pd(c, zero), den)),
                                      _mm_andnot_pd(ok, never));
        const double t0 = _mm_cvtsd_f64(tau), t1 = _mm_cvtsd_f64(_mm_unpackhi_pd(tau, tau));
        const bool e0 = t0 < best;
        best = select_double(e0, t0, best);
        partner = e0 ? j0 : partner;
        const bool e1 = t1 < best;
        best = select_double(e1, t1, best);
        partner = e1 ? j1 : partner;
      }
    }
#endif
    for (; k < nn; ++k) {
      const int j = list[k];
      const Disk &dj = s.disk[j];
      const double dt = now - dj.t;
      double dx = dj.x + dj.vx * dt - di.x;
      double dy = dj.y + dj.vy * dt - di.y;
      double dvy = dj.vy - di.vy;
      if (F::GRAVITY) {
        dy -= 0.5 * s.g * dt * dt;
        dvy -= s.g * dt;
      }
      dx = s.min_image_x(dx);
      dy = s.min_image_y(dy);
      const double dvx = dj.vx - di.vx;
      // no branch: the root where the disks approach (b < 0) and meet
      // (disc >= 0), else NEVER; the earliest kept with selects.  An overlap
      // left by round-off (c <= 0) collides now.  (den > 0 when b < 0;
      // otherwise the quotient, inf or NaN, is not selected.)
      const double b = dx * dvx + dy * dvy;
      const double sig = di.r + dj.r;
      const double c = dx * dx + dy * dy - sig * sig;
      const double v2 = dvx * dvx + dvy * dvy;
      const double disc = b * b - v2 * c;
      const double den = std::sqrt(max_zero(disc)) - b;
      const double tau = select_time((b < 0.0) & (disc >= 0.0), max_zero(c) / den);
      const bool earlier = tau < best;
      best = select_double(earlier, tau, best);
      partner = earlier ? j : partner;
    }
    if (partner >= 0) type = EV_PAIR;

    if (F::WALLS || F::SWIMMER) {
      const uint8_t f = s.aux[i].flags;
      if (f) {
        if (F::WALLS && (f & NEAR_WALL)) {
          const double h0 = di.y - di.r - s.ywall;
          const double tau = F::GRAVITY ? floor_time(h0, di.vy, s.g) : floor_time_flat(h0, di.vy);
          if (tau < best) {
            best = tau;
            type = EV_WALL;
            partner = -1;
          }
        }
        if (F::WALLS && (f & NEAR_LID)) {
          double yl, vl;
          s.lid_at(now, yl, vl);
          const double tau = lid_time(yl - di.y - di.r, vl - di.vy);
          if (tau < best) {
            best = tau;
            type = EV_LID;
            partner = s.LID;
          }
        }
        for (int k = 0; F::SWIMMER && k < 2; ++k) {
          if (!(f & (NEAR_A << k))) continue;
          const int j = s.sw.disk[k];
          double xj, yj, vxj, vyj;
          s.state_at(j, now, xj, yj, vxj, vyj);
          const double dx = s.min_image_x(xj - di.x);
          const double dy = s.min_image_y(yj - di.y);
          const double tau = growing_pair_time(dx, dy, vxj - di.vx, vyj - di.vy,
                                               di.r + s.sw_radius(k, now), s.sw.rate_r[k]);
          if (tau < best) {
            best = tau;
            type = EV_PAIR;
            partner = j;
          }
        }
      }
    }
    set_event(s, i, best, type, partner);
  }

  /* ---------------------------------------------------------------------- */

  template <class F> void predict_swimmer(State &s, int i)
  {
    const int k = s.sw_index(i);
    const Disk di = s.disk[i];
    const double now = s.now;
    const double rate = s.sw.rate_r[k];
    // shell exit including growth of the disk inside its bounding disk
    const double d0x = s.min_image_x(di.x - s.sw.bx[k]);
    const double d0y = s.min_image_y(di.y - s.sw.by[k]);
    const double used = std::sqrt(d0x * d0x + d0y * d0y) + di.r - (s.sw.bR[k] - s.sw.shell);
    double best = shell_time_bound(
        used, std::sqrt(di.vx * di.vx + di.vy * di.vy) + std::max(rate, 0.0), s.g, s.sw.shell);
    int type = EV_REBUILD, partner = -1;

    for (int j : s.swimlist[k].members) {
      double xj, yj, vxj, vyj;
      s.state_at(j, now, xj, yj, vxj, vyj);
      const double dx = s.min_image_x(xj - di.x);
      const double dy = s.min_image_y(yj - di.y);
      const double tau =
          growing_pair_time(dx, dy, vxj - di.vx, vyj - di.vy, di.r + s.disk[j].r, rate);
      if (tau < best) {
        best = tau;
        type = EV_PAIR;
        partner = j;
      }
    }
    {
      // the other swimmer disk
      const int j = s.sw.disk[1 - k];
      double xj, yj, vxj, vyj;
      s.state_at(j, now, xj, yj, vxj, vyj);
      const double dx = s.min_image_x(xj - di.x);
      const double dy = s.min_image_y(yj - di.y);
      const double tau =
          growing_pair_time(dx, dy, vxj - di.vx, vyj - di.vy, di.r + s.sw_radius(1 - k, now),
                            rate + s.sw.rate_r[1 - k]);
      if (tau < best) {
        best = tau;
        type = EV_PAIR;
        partner = j;
      }
    }
    if (!s.periodic_y) {
      const double tau = floor_time(di.y - di.r - s.ywall, di.vy - rate, s.g);
      if (tau < best) {
        best = tau;
        type = EV_WALL;
        partner = -1;
      }
    }
    if (s.lid) {
      double yl, vl;
      s.lid_at(now, yl, vl);
      const double tau = lid_time(yl - di.y - di.r, vl - di.vy - rate);
      if (tau < best) {
        best = tau;
        type = EV_LID;
        partner = s.LID;
      }
    }
    set_event(s, i, best, type, partner);
  }

  /* ---------------------------------------------------------------------- */

  template <class F> void predict_lid(State &s)
  {
    const double now = s.now;
    const double yl = s.lid_y, vl = s.lid_vy;    // lid is at now
    double best = shell_time_bound(std::fabs(yl - s.lid_Y), std::fabs(vl), s.g, s.lid_shell);
    int type = EV_REBUILD, partner = -1;
    for (int j : s.lidlist.members) {
      const Disk &dj = s.disk[j];
      const double dt = now - dj.t;
      const double yj = dj.y + dj.vy * dt - 0.5 * s.g * dt * dt;
      const double vyj = dj.vy - s.g * dt;
      const double tau = lid_time(yl - yj - dj.r, vl - vyj);
      if (tau < best) {
        best = tau;
        type = EV_LID;
        partner = j;
      }
    }
    if (F::SWIMMER && s.sw.on) {
      for (int k = 0; k < 2; ++k) {
        const int j = s.sw.disk[k];
        double xj, yj, vxj, vyj;
        s.state_at(j, now, xj, yj, vxj, vyj);
        const double tau = lid_time(yl - yj - s.sw_radius(k, now), vl - vyj - s.sw.rate_r[k]);
        if (tau < best) {
          best = tau;
          type = EV_LID;
          partner = j;
        }
      }
    }
    set_special_event(s, s.LID, best, type, partner);
  }

  /* ----------------------------------------------------------------------
   swimmer clock: next rate change or bond kick
------------------------------------------------------------------------- */

  inline double next_kick_time(const State &s)
  {
    return s.sw.kick_t0 + (static_cast<double>(s.sw.kick_k) + 0.5) * s.sw.h;
  }

  inline void predict_clock(State &s)
  {
    const double t = std::min(s.sw.seg_end, next_kick_time(s));
    Event &e = s.sev[s.CLOCK - s.n];
    e.t = t;
    e.type = EV_CLOCK;
    e.partner = -1;
    e.pcount = 0;
    s.heap.update(s.CLOCK, t);
  }

  /* ----------------------------------------------------------------------
   watchdog: too many events for one particle within a tiny window
------------------------------------------------------------------------- */

  std::string watchdog_message(const State &s, int i);
  void global_watchdog(State &s);    // engine.cpp: a block of events is done

  inline void watchdog(State &s, int i)
  {
    Cold &c = s.cold[i];
    if (s.now - c.wd_start > s.wd_window) {
      c.wd_start = s.now;
      c.wd_count = 0;
    }
    if (++c.wd_count > s.wd_max) throw WatchdogError(watchdog_message(s, i));
  }

  /* ----------------------------------------------------------------------
   restitution e0 of a collision, unless the TC model makes it elastic:
   a partner collided less than tc ago (tlast: the latest partner's time)
------------------------------------------------------------------------- */

  inline double tc_restitution(State &s, double e0, double tlast)
  {
    if (e0 < 1.0 && s.now - tlast < s.tc) {
      ++s.n_tc;
      return 1.0;
    }
    return e0;
  }

  /* ----------------------------------------------------------------------
   work of a swimmer disk on its surroundings
------------------------------------------------------------------------- */

  inline void tally_swimmer_work(State &s, int k, double work, double translation, double inflation)
  {
    s.sw.total_work[k] += work;
    s.sw.total_translation[k] += translation;
    s.sw.total_disk_inflation[k] += inflation;
    // the ledger books work only while the stroke clock runs
    if (s.sw.ledger.started()) s.sw.ledger.add_work(k, s.sw.phase, work);
  }

  /* ----------------------------------------------------------------------
   pair collision; i and j are brought to now
------------------------------------------------------------------------- */

  template <class F> void collide_pair(State &s, int i, int j)
  {
    if (F::SWIMMER && s.aux[i].kind == GRAIN && s.aux[j].kind != GRAIN)
      std::swap(i, j);    // i = swimmer
    // both neighbour lists on their way while the collision is resolved
    const int32_t *list_j = &s.nb[static_cast<std::size_t>(j) * s.cap];
    __builtin_prefetch(&s.nb[static_cast<std::size_t>(i) * s.cap]);
    __builtin_prefetch(list_j);
    advance<F>(s, i);
    advance<F>(s, j);
    Disk &a = s.disk[i];
    Disk &b = s.disk[j];
    Cold &ca = s.cold[i];
    Cold &cb = s.cold[j];
    const double dx = s.min_image_x(b.x - a.x);
    const double dy = s.min_image_y(b.y - a.y);
    const double dist = std::sqrt(dx * dx + dy * dy);
    const double nx = dx / dist, ny = dy / dist;
    const double sig = a.r + b.r;
    double sdot = 0.0;
    bool swim = false;
    if (F::SWIMMER) {
      swim = s.aux[i].kind != GRAIN;
      if (swim) sdot = s.rate_of(i) + s.rate_of(j);
    }
    const double u = (b.vx - a.vx) * nx + (b.vy - a.vy) * ny - sdot;
    const double ov = (sig - dist) / sig;
    if (ov > s.max_contact_overlap) s.max_contact_overlap = ov;
    SANDSWIM_EDMD_DEBUG_CHECK(std::fabs(ov) < 1e-8,
                              "edmd: collision off contact, atoms " + std::to_string(s.id[i]) +
                                  " " + std::to_string(s.id[j]));
    if (u >= 0.0) {
      ++s.n_null;
      if (F::WATCH) {
        watchdog(s, i);
        watchdog(s, j);
      }
      predict<F>(s, i);
      predict<F>(s, j);
      return;
    }
    double e = 1.0;
    if (F::DISSIPATION)
      e = tc_restitution(s, swim ? (s.aux[j].kind != GRAIN ? 1.0 : s.e_sg) : s.e_gg,
                         std::max(ca.tlast, cb.tlast));
    const double mu = ca.m * cb.m / (ca.m + cb.m);
    const double J = -(1.0 + e) * mu * u;
    const double van = a.vx * nx + a.vy * ny;
    const double vbn = b.vx * nx + b.vy * ny;
    a.vx -= J / ca.m * nx;
    a.vy -= J / ca.m * ny;
    b.vx += J / cb.m * nx;
    b.vy += J / cb.m * ny;
    s.virial += J * dist;
    s.virial_yy += J * dist * ny * ny;
    ++s.n_pair;
    ++a.count;
    ++b.count;
    if (F::DISSIPATION) {
      if (e < 1.0) s.dissipated += 0.5 * mu * (1.0 - e * e) * u * u;
      ca.tlast = s.now;
      cb.tlast = s.now;
    }
    if (F::SWIMMER) {
      if (swim) {
        ++s.n_swimmer;
        s.sw.total_inflation += J * sdot;
        s.sw.stroke_inflation += J * sdot;
        if (s.aux[j].kind == GRAIN) {
          const double van2 = a.vx * nx + a.vy * ny;
          const double vbn2 = b.vx * nx + b.vy * ny;
          const double work = 0.5 * J * (vbn + vbn2);
          tally_swimmer_work(s, s.sw_index(i), work, 0.5 * J * (van + van2), J * sdot);
        }
      }
    }
    if (F::WATCH) {
      watchdog(s, i);
      watchdog(s, j);
    }
    (void) van;
    (void) vbn;
    // j's neighbours' lines on their way while i predicts
    for (int k = 0, nn = s.aux[j].nnb; k < nn; ++k) __builtin_prefetch(&s.disk[list_j[k]]);
    predict<F>(s, i);
    predict<F>(s, j);
  }

  /* ---------------------------------------------------------------------- */

  template <class F> void collide_wall(State &s, int i)
  {
    advance<F>(s, i);
    Disk &a = s.disk[i];
    Cold &ca = s.cold[i];
    const double rate = F::SWIMMER ? s.rate_of(i) : 0.0;
    const double w = a.vy - rate;
    if (w >= 0.0) {
      ++s.n_null;
      if (F::WATCH) watchdog(s, i);
      predict<F>(s, i);
      return;
    }
    const double e = F::DISSIPATION ? tc_restitution(s, s.e_wall, ca.tlast) : 1.0;
    const double vy_new = rate - e * w;
    const double J = ca.m * (vy_new - a.vy);
    a.vy = vy_new;
    if (F::DISSIPATION) {
      s.dissipated += 0.5 * ca.m * (1.0 - e * e) * w * w;
      ca.tlast = s.now;
    }
    s.wall_impulse += J;
    if (F::SWIMMER && s.aux[i].kind != GRAIN) {
      s.sw.total_inflation += J * rate;
      s.sw.stroke_inflation += J * rate;
      ++s.n_swimmer;
    }
    ++s.n_wall;
    ++a.count;
    if (F::WATCH) watchdog(s, i);
    predict<F>(s, i);
  }

  /* ---------------------------------------------------------------------- */

  template <class F> void collide_lid(State &s, int i)
  {
    advance_lid<F>(s);
    advance<F>(s, i);
    Disk &a = s.disk[i];
    Cold &ca = s.cold[i];
    const double rate = F::SWIMMER ? s.rate_of(i) : 0.0;
    const double w = s.lid_vy - a.vy - rate;
    if (w >= 0.0) {
      ++s.n_null;
      if (F::WATCH) watchdog(s, i);
      predict<F>(s, i);
      predict_lid<F>(s);
      return;
    }
    const double e = F::DISSIPATION ? tc_restitution(s, s.e_lid, ca.tlast) : 1.0;
    const double mu = ca.m * s.lid_mass / (ca.m + s.lid_mass);
    const double J = -(1.0 + e) * mu * w;
    const double vl0 = s.lid_vy, va0 = a.vy;
    s.lid_vy += J / s.lid_mass;
    a.vy -= J / ca.m;
    if (F::DISSIPATION) {
      s.dissipated += 0.5 * mu * (1.0 - e * e) * w * w;
      ca.tlast = s.now;
    }
    s.lid_impulse += J;
    if (F::SWIMMER && s.aux[i].kind != GRAIN) {
      s.sw.total_inflation += J * rate;
      s.sw.stroke_inflation += J * rate;
      tally_swimmer_work(s, s.sw_index(i), 0.5 * J * (vl0 + s.lid_vy), 0.5 * J * (va0 + a.vy),
                         J * rate);
      ++s.n_swimmer;
    }
    ++s.n_lidc;
    ++a.count;
    ++s.scount[0];
    if (F::WATCH) watchdog(s, i);
    predict<F>(s, i);
    predict_lid<F>(s);
  }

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
  }

  template <class F> void rebuild(State &s, int i)
  {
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
      const double reach = s.sw.bR[k] + s.rmax + s.shell;
      const int rc = static_cast<int>(std::ceil(reach / s.csx)) + 1;
      const int rr = static_cast<int>(std::ceil(reach / s.csy)) + 1;
      std::vector<int> cols(static_cast<std::size_t>(std::max(s.ncx, 2 * rc + 1)));
      std::vector<int> rows(static_cast<std::size_t>(std::max(s.ncy, 2 * rr + 1)));
      const int nc = s.columns_around(s.cell_col(d.x), rc, cols.data());
      const int nr = s.rows_around(s.cell_row(d.y), rr, rows.data());
      for (int a = 0; a < nr; ++a)
        for (int b = 0; b < nc; ++b)
          for (int j = s.head[rows[a] * s.ncx + cols[b]]; j >= 0; j = s.aux[j].cnext) {
            const double dx = s.min_image_x(s.aux[j].bx - d.x);
            const double dy = s.min_image_y(s.aux[j].by - d.y);
            const double lim = s.disk[j].r + s.shell + s.sw.bR[k];
            if (dx * dx + dy * dy < lim * lim) list.add(j, s.aux);
          }
      predict<F>(s, i);
      return;
    }
    build_list<F>(s, i);
    predict<F>(s, i);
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

  /* ----------------------------------------------------------------------
   swimmer clock events
------------------------------------------------------------------------- */

  void swimmer_set_segment(State &s, long index, int sub);    // engine.cpp
  void swimmer_stroke_boundary(State &s);                     // engine.cpp
  double bond_energy(const State &s);                         // engine.cpp

  template <class F> void clock_event(State &s)
  {
    SwimmerState &w = s.sw;
    const int a = w.disk[0], p = w.disk[1];
    advance<F>(s, a);
    advance<F>(s, p);
    ++s.n_clock;
    if (w.seg_end <= next_kick_time(s)) {
      // a rate change: the next segment of the stroke
      long index = w.seg_index;
      int sub = w.seg_sub;
      if (index < 0) {
        index = 0;
        sub = 0;
      } else if (sub + 1 < phase_segment_count(w.params, static_cast<int>(index % 4))) {
        sub = 1;
      } else {
        ++index;
        sub = 0;
      }
      if (sub == 0 && index % 4 == 0) swimmer_stroke_boundary(s);
      swimmer_set_segment(s, index, sub);
      advance<F>(s, a);    // radius and mass from the new segment
      advance<F>(s, p);
    } else {
      // a bond kick: impulse K (L0 - L) h along the bond
      Disk &da = s.disk[a];
      Disk &dp = s.disk[p];
      const double dx = s.min_image_x(da.x - dp.x);
      const double dy = s.min_image_y(da.y - dp.y);
      const double L = std::sqrt(dx * dx + dy * dy);
      const double nx = dx / L, ny = dy / L;
      const double imp = -w.K * (L - s.l0_at(s.now)) * w.h;
      const double ke0 = 0.5 * s.cold[a].m * (da.vx * da.vx + da.vy * da.vy) +
          0.5 * s.cold[p].m * (dp.vx * dp.vx + dp.vy * dp.vy);
      da.vx += imp / s.cold[a].m * nx;
      da.vy += imp / s.cold[a].m * ny;
      dp.vx -= imp / s.cold[p].m * nx;
      dp.vy -= imp / s.cold[p].m * ny;
      const double ke1 = 0.5 * s.cold[a].m * (da.vx * da.vx + da.vy * da.vy) +
          0.5 * s.cold[p].m * (dp.vx * dp.vx + dp.vy * dp.vy);
      w.total_kicks += ke1 - ke0;
      w.stroke_kicks += ke1 - ke0;
      ++w.kick_k;
      ++s.n_kick;
    }
    ++s.disk[a].count;
    ++s.disk[p].count;
    predict<F>(s, a);
    predict<F>(s, p);
    predict_clock(s);
  }

  /* ----------------------------------------------------------------------
   the event loop: every event up to and including time tend
------------------------------------------------------------------------- */

  template <class F> void run_until(State &s, double tend)
  {
    while (true) {
      const int slot = s.heap.top();
      const double t = s.heap.top_time();
      if (!(t <= tend)) break;
      SANDSWIM_EDMD_DEBUG_CHECK(t >= s.now - 1e-12 * (1.0 + std::fabs(s.now)),
                                "edmd: event in the past");
      s.now = t;
      ++s.n_events;
      s.gw_ring[s.n_events & (State::GW_RING - 1)] = slot;
      if (--s.gw_left == 0) global_watchdog(s);
      // own event: disk line for a disk, the small table for lid and clock
      const Disk &own = s.disk[slot < s.n ? slot : 0];
      const Event e = slot < s.n ? Event{t, own.type, own.partner, own.pcount, 0u}
                                 : s.sev[slot - s.n];
      if ((F::WALLS || F::SWIMMER) && slot >= s.n) {
        if (F::WALLS && slot == s.LID) {
          if (e.type == EV_LID) {
            if (s.disk[e.partner].count != e.pcount) {
              ++s.n_invalid;
              advance_lid<F>(s);
              predict_lid<F>(s);
            } else {
              collide_lid<F>(s, e.partner);
            }
          } else {
            rebuild_lid<F>(s);
          }
        } else if (F::SWIMMER && slot == s.CLOCK) {
          clock_event<F>(s);
        }
        continue;
      }
      switch (e.type) {
        case EV_PAIR:
          if (s.disk[e.partner].count != e.pcount) {
            ++s.n_invalid;
            advance<F>(s, slot);
            predict<F>(s, slot);
          } else {
            collide_pair<F>(s, slot, e.partner);
          }
          break;
        case EV_REBUILD:
          rebuild<F>(s, slot);
          break;
        case EV_WALL:
          if (F::WALLS) collide_wall<F>(s, slot);
          break;
        case EV_LID:
          if (F::WALLS) {
            if (s.scount[0] != e.pcount) {
              ++s.n_invalid;
              advance<F>(s, slot);
              predict<F>(s, slot);
            } else {
              collide_lid<F>(s, slot);
            }
          }
          break;
        default:
          // no event: park it far away
          s.heap.update(slot, NEVER);
          break;
      }
    }
    if (tend > s.now) s.now = tend;
  }

}    // namespace edmd
}    // namespace sandswim

#endif
