/* ----------------------------------------------------------------------
   sandswim - event-driven engine: the kernel table, the public API,
   outputs (thermo, dumps, the stroke file) and the accessors; the setup is
   in setup.cpp, checkpoints in checkpoint.cpp
------------------------------------------------------------------------- */

#include "edmd.h"

#include "core.h"
#include "intervals.h"
#include "messages.h"
#include "near_pairs.h"

#include <array>
#include <cerrno>
#include <cinttypes>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <type_traits>
#include <utility>

#include <unistd.h>

namespace sandswim {
namespace edmd {

  namespace {

    std::string num(double v)
    {
      return message_number(v);
    }

  }    // namespace

  /* ----------------------------------------------------------------------
   kernels by features
------------------------------------------------------------------------- */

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
    if (s.drv.on) {
      run_driven_kernel(s, t);    // driven.cpp
      return;
    }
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

  void Engine::check(const Scene &scene, const DataFile &data)
  {
    Engine e;    // the constructor's steps but open_outputs
    e.s_->scene = scene;
    e.s_->scene.apply_bed_info();
    e.setup(data);
  }

  Engine Engine::from_scene_file(const std::string &path)
  {
    Scene sc = Scene::from_file(path);
    if (sc.data_file.empty()) throw InputError(path + ": no data file: set 'data FILE'");
    const DataFile d = DataFile::read(sc.resolve(sc.data_file));
    return Engine(sc, d);
  }

  /* ----------------------------------------------------------------------
   what a resumed run keeps of its dump and thermo files: the bytes before
   frame `frames` (0-based; frames start with an "ITEM: TIME" line), and
   before data row `rows` (0-based; '#' lines are comments) or a torn last
   line
------------------------------------------------------------------------- */

  namespace {

    std::size_t dump_keep(const std::string &text, long frames)
    {
      long seen = 0;
      for (std::size_t pos = 0; pos < text.size();) {
        const std::size_t nl = text.find('\n', pos);
        const bool frame = text.compare(pos, 10, "ITEM: TIME") == 0 &&
            (pos + 10 == text.size() || text[pos + 10] == '\n');    // not ITEM: TIMESTEP
        if (frame && seen++ == frames) return pos;
        // a torn line after the kept frames starts a frame a kill cut short
        if (nl == std::string::npos) return seen == frames ? pos : text.size();
        pos = nl + 1;
      }
      return text.size();
    }

    std::size_t thermo_keep(const std::string &text, long rows)
    {
      long seen = 0;
      for (std::size_t pos = 0; pos < text.size();) {
        const std::size_t nl = text.find('\n', pos);
        if (nl == std::string::npos) return pos;    // torn by a kill
        if (text[pos] != '#' && seen++ == rows) return pos;
        pos = nl + 1;
      }
      return text.size();
    }

    void empty_output(const std::string &path, const char *what)
    {
      std::FILE *fp = std::fopen(path.c_str(), "w");
      if (!fp || std::fclose(fp) != 0)
        throw IOError(std::string("cannot write ") + what + " file '" + path +
                      "': " + std::strerror(errno));
    }

    template <class Keep> void cut_output(const std::string &path, const char *what, Keep keep)
    {
      std::ifstream in(path, std::ios::binary);
      if (!in) return;    // nothing written yet
      std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      in.close();
      const std::size_t n = keep(text);
      if (n < text.size() && ::truncate(path.c_str(), static_cast<off_t>(n)) != 0)
        throw IOError(std::string("cannot cut ") + what + " file '" + path +
                      "': " + std::strerror(errno));
    }

  }    // namespace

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
    // a fresh run empties the dump and thermo files; a resumed one cuts
    // them back to what the run had written at its checkpoint (the frames
    // and rows after it, written by a run that went on, and a frame or
    // line torn by a kill), so they continue as one history, byte for byte
    // the uninterrupted run's
    if (!sc.dump_file.empty() && sc.dump_every > 0.0) {
      const std::string path = sc.resolve(sc.dump_file);
      if (append)
        cut_output(path, "dump", [&](const std::string &text) {
          // the scene's own frames (next_dump counts them; dump_frames also
          // counts write_dump calls of the API to other files)
          return dump_keep(text, s.next_dump - 1);
        });
      else
        empty_output(path, "dump");
    }
    if (!sc.thermo_file.empty() && sc.thermo_every > 0.0) {
      const std::string path = sc.resolve(sc.thermo_file);
      if (append)
        cut_output(path, "thermo", [&](const std::string &text) {
          return thermo_keep(text, s.next_thermo - 1);
        });
      else
        empty_output(path, "thermo");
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
    check_run_intervals(*s_, t, false);
    dispatch_run(*s_, t);
  }

  void Engine::run(double duration)
  {
    State &s = *s_;
    const Scene &sc = s.scene;
    if (!(duration >= 0.0))
      throw InputError("run: duration " + num(duration) + " must not be negative");
    const double tend = s.now + duration;
    // every interval against this run (output_bounds.h): refused before anything is written
    check_run_intervals(s, tend);
    if (sc.thermo_every > 0.0 && s.next_thermo == 1 && s.now == 0.0) thermo_line(true);
    double last = s.now;
    int stalled = 0;
    while (true) {
      double tnext = tend;
      const double td = sc.dump_every > 0.0 ? s.next_dump * sc.dump_every : NEVER;
      const double tt = sc.thermo_every > 0.0 ? s.next_thermo * sc.thermo_every : NEVER;
      const double tk = sc.checkpoint_every > 0.0 ? s.next_checkpoint * sc.checkpoint_every : NEVER;
      const double ts = sc.momentum_every > 0.0 ? s.next_sink * sc.momentum_every : NEVER;
      tnext = std::min(std::min(tnext, td), std::min(tt, tk));
      tnext = std::min(tnext, ts);
      // an interval below the resolution of the time: the clock would stand still
      if (tnext <= last && tnext < tend && ++stalled > 2) output_clock_stalled(s, tnext);
      if (tnext > last) stalled = 0;
      last = tnext;
      dispatch_run(s, tnext);
      if (ts <= tnext) {
        remove_grain_momentum_x(s);    // driven.cpp
        ++s.next_sink;
      }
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
      // with a swimmer, four columns more: each disk's work on its surroundings
      // since t = 0 and its unwrapped x, so that the power and velocity of both
      // disks over a stroke (the paper's Fig. 3) come from a run's thermo file
      rc = std::fprintf(fp,
                        "# time events collisions kinetic potential lid_y bond dissipated "
                        "swimmer_work residual%s\n",
                        s.sw.on ? " work_A work_P x_A x_P" : "");
    } else {
      const EnergyTerms E = energy();
      rc = std::fprintf(fp,
                        "%.10g %" PRIu64 " %" PRIu64 " %.10g %.10g %.10g %.10g %.10g %.10g %.3e",
                        s.now, s.n_events, s.n_pair, E.kinetic, E.potential, lid_height(), E.bond,
                        E.dissipated, E.swimmer_work(), E.residual);
      if (rc >= 0 && s.sw.on) {
        double x[2];
        for (int k = 0; k < 2; ++k) {
          double y, vx, vy;
          const int i = s.sw.disk[k];
          s.body_at(i, s.now, x[k], y, vx, vy);
          x[k] += s.imgx[i] * s.Lx + s.xlo;
        }
        rc = std::fprintf(fp, " %.17g %.17g %.17g %.17g", s.sw.total_work[0],
                          s.sw.total_work[1], x[0], x[1]);
      }
      if (rc >= 0) rc = std::fprintf(fp, "\n");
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
      s.body_at(i, s.now, x, y, vx, vy);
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
      s.body_at(i, s.now, x, y, vx, vy);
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
      s.body_at(i, s.now, x, y, vx, vy);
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
      // the driven disk is outside the balance: the drive's work on the
      // grains stands for it (work_driven)
      if (s.aux[i].kind == DRIVEN_DISK) continue;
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
    E.work_driven = s.drv.work;
    E.momentum_sink = s.sink_energy;
    E.residual = (E.total() + E.dissipated + E.momentum_sink) -
        (E.initial + E.swimmer_work() + E.work_driven);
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
    c.slow_elastic = s.n_slow;
    c.null = s.n_null;
    c.swimmer = s.n_swimmer;
    c.max_contact_overlap = s.max_contact_overlap;
    c.driven = s.drv.collisions;
    return c;
  }

  DrivenInfo Engine::driven() const
  {
    const State &s = *s_;
    DrivenInfo info;
    info.on = s.drv.on;
    info.sink_momentum = s.sink_momentum;
    if (!info.on) return info;
    const int i = s.drv.disk;
    info.id = s.id[i];
    double x, y, vx, vy;
    s.body_at(i, s.now, x, y, vx, vy);
    if (x >= s.Lx) x -= s.Lx;
    if (x < 0.0) x += s.Lx;
    info.position[0] = x + s.xlo;
    info.position[1] = y + s.ylo;
    info.unwrapped[0] = x + s.imgx[i] * s.Lx + s.xlo;
    info.unwrapped[1] = y + s.ylo;
    info.velocity[0] = vx;
    info.velocity[1] = vy;
    info.diameter = 2.0 * s.disk[i].r;
    info.impulse[0] = s.drv.impulse[0];
    info.impulse[1] = s.drv.impulse[1];
    info.work = s.drv.work;
    info.collisions = s.drv.collisions;
    info.sink_momentum = s.sink_momentum;
    return info;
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
      s.body_at(i, s.now, x, y, vx, vy);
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
    if (!s.calendar.valid()) return "event calendar order broken";
    for (int i = 0; i < s.n; ++i) {
      if (s.calendar.time_of(i) < s.now - 1e-9)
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
      // the driven disk's list: exactly the grains whose bounding disks meet its own
      if (s.drv.on) {
        const double ddx = s.min_image_x(s.aux[i].bx - s.drv.bx);
        const double ddy = s.min_image_y(s.aux[i].by - s.drv.by);
        const double lim = s.disk[i].r + s.shell + s.drv.bR;
        if ((ddx * ddx + ddy * ddy < lim * lim) != s.drvlist.has(i) ||
            s.drvlist.has(i) != ((s.aux[i].flags & NEAR_D) != 0))
          return "atom " + std::to_string(s.id[i]) + ": driven-disk membership is wrong";
      }
    }
    if (s.drv.on) {
      double x, y, vx, vy;
      s.body_at(s.drv.disk, s.now, x, y, vx, vy);
      const double dx = s.min_image_x(x - s.drv.bx), dy = s.min_image_y(y - s.drv.by);
      if (std::sqrt(dx * dx + dy * dy) > s.drv.shell * (1.0 + 1e-9) + 1e-12)
        return "the driven disk left its shell";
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

  /* ---------------------------------------------------------------------- */

  void Engine::use_general_kernel(bool on)
  {
    s_->force_general_kernel = on;
  }

  std::string Engine::kernel() const
  {
    if (s_->drv.on) return driven_kernel_name(*s_);    // driven.cpp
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
