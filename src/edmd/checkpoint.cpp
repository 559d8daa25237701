/* ----------------------------------------------------------------------
   sandswim - event-driven engine: checkpoints, every field of the state
   bit for bit (the stroke ledger through its visit()), and the layouts
   before it (v4, v3, v2) read into it
------------------------------------------------------------------------- */

#include "edmd.h"

#include "core.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

namespace sandswim {
namespace edmd {

  /* ----------------------------------------------------------------------
   checkpoints: every field of the state, bit for bit, so that a resumed
   run pops the same events in the same order as an uninterrupted one
------------------------------------------------------------------------- */

  namespace {

    // v6 adds the slow-impact rule (elastic_below) and its count; v5 adds
    // the driven disk (its state, tallies and member list); v4
    // stores the stroke ledger (model: ledger.h) through its visit(); v3
    // adds the global watchdog's running average; v2, v3 and v4 files still
    // load (no driven disk; their ledger fields converted; v2's average
    // restarts on resume, which changes no trajectory; v5 and older have no
    // slow-impact rule: it is off)
    static constexpr int CHECKPOINT_VERSION = 6;
    static constexpr const char *CHECKPOINT_MAGIC = "sandswim-edmd-checkpoint v6";
    static constexpr const char *CHECKPOINT_MAGIC_V5 = "sandswim-edmd-checkpoint v5";
    static constexpr const char *CHECKPOINT_MAGIC_V4 = "sandswim-edmd-checkpoint v4";
    static constexpr const char *CHECKPOINT_MAGIC_V3 = "sandswim-edmd-checkpoint v3";
    static constexpr const char *CHECKPOINT_MAGIC_V2 = "sandswim-edmd-checkpoint v2";

    // FNV-1a, 64 bit: v4 files end in the hash of every byte before it, so
    // a corrupted or truncated file is refused before anything is parsed
    uint64_t checksum(const char *p, std::size_t n)
    {
      uint64_t h = 1469598103934665603ull;
      for (std::size_t k = 0; k < n; ++k) {
        h ^= static_cast<unsigned char>(p[k]);
        h *= 1099511628211ull;
      }
      return h;
    }

    struct Writer {
      std::ostringstream out;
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
      std::istringstream in;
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
      s.calendar.serialize(ar);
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
      if (version >= 5) {
        DrivenState &d = s.drv;
        ar.pod(d.on);
        ar.pod(d.disk);
        ar.pod(d.vx);
        ar.pod(d.vy);
        ar.pod(d.bx);
        ar.pod(d.by);
        ar.pod(d.bR);
        ar.pod(d.shell);
        ar.pod(d.impulse);
        ar.pod(d.work);
        ar.pod(d.collisions);
        ar.vec(s.drvlist.members);
        ar.vec(s.drvlist.slot);
        ar.pod(s.drvlist.bit);
        ar.pod(s.next_sink);
        ar.pod(s.sink_momentum);
        ar.pod(s.sink_energy);
      } else {
        s.drv = DrivenState();
        s.drvlist.init(s.n, NEAR_D);
      }
      if (version >= 6) {
        // the slow-impact rule (elastic_below) and its count
        ar.pod(s.v_elastic);
        ar.pod(s.n_slow);
      }
    }

  }    // namespace

  void Engine::save_checkpoint(const std::string &path) const
  {
    Writer w;
    std::string magic = CHECKPOINT_MAGIC;
    w.str(magic);
    std::string scene = s_->scene.to_text();
    std::string base = s_->scene.base_dir;
    w.str(scene);
    w.str(base);
    serialize(w, *s_, CHECKPOINT_VERSION);
    const std::string payload = w.out.str();
    const uint64_t sum = checksum(payload.data(), payload.size());
    const std::string tmp = path + ".tmp";
    {
      errno = 0;
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      if (!out)
        throw IOError("cannot write checkpoint '" + path + "'" +
                      (errno ? std::string(": ") + std::strerror(errno) : std::string()));
      out.write(payload.data(), static_cast<std::streamsize>(payload.size()));
      out.write(reinterpret_cast<const char *>(&sum), sizeof sum);
      out.close();
      if (!out) {
        // a full disk: the partial file goes, the last whole checkpoint stays
        const int err = errno;
        std::remove(tmp.c_str());
        throw IOError("writing checkpoint '" + path + "' failed" +
                      (err ? std::string(": ") + std::strerror(err) : std::string()) +
                      " (the last complete checkpoint, if any, is kept; the partial '" + tmp +
                      "' is removed)");
      }
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
      const int err = errno;
      std::remove(tmp.c_str());
      throw IOError("cannot move checkpoint into place at '" + path + "': " + std::strerror(err));
    }
  }

  Engine Engine::load_checkpoint(const std::string &path)
  {
    std::string bytes;
    {
      std::ifstream file(path, std::ios::binary);
      if (!file) throw InputError("cannot open checkpoint '" + path + "'");
      bytes.assign(std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>());
      if (file.bad()) throw InputError("checkpoint '" + path + "' is unreadable");
    }
    Reader r;
    r.name = path;
    r.in.str(bytes);
    std::string magic, scene_text, base;
    r.str(magic);
    const int version = magic == CHECKPOINT_MAGIC ? CHECKPOINT_VERSION
        : magic == CHECKPOINT_MAGIC_V5            ? 5
        : magic == CHECKPOINT_MAGIC_V4            ? 4
        : magic == CHECKPOINT_MAGIC_V3            ? 3
        : magic == CHECKPOINT_MAGIC_V2            ? 2
                                                  : 0;
    if (version == 0) {
      if (magic.rfind("sandswim-edmd-checkpoint ", 0) == 0)
        throw InputError("checkpoint '" + path + "' has format '" + magic +
                         "'; this build reads '" + CHECKPOINT_MAGIC + "', v5, v4, v3 and v2 only");
      throw InputError("'" + path + "' is not a sandswim-edmd checkpoint");
    }
    if (version >= 4) {
      // the checksum first: nothing of a damaged file is parsed
      uint64_t sum = 0;
      if (bytes.size() < sizeof sum)
        throw InputError("checkpoint '" + path + "' is truncated or unreadable");
      const std::size_t n = bytes.size() - sizeof sum;
      std::memcpy(&sum, bytes.data() + n, sizeof sum);
      if (sum != checksum(bytes.data(), n))
        throw InputError("checkpoint '" + path +
                         "' is corrupt or truncated: its checksum does not match its contents");
      const std::streampos at = r.in.tellg();
      bytes.resize(n);
      r.in.str(bytes);
      r.in.clear();
      r.in.seekg(at);
    }
    r.str(scene_text);
    r.str(base);
    Engine e;
    e.s_->scene = Scene::from_text(scene_text, path + " (scene)");
    e.s_->scene.base_dir = base;
    State &st = *e.s_;
    serialize(r, st, version);
    if (r.in.peek() != std::char_traits<char>::eof())
      throw InputError("checkpoint '" + path + "' is corrupt: bytes left over after its state");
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

}    // namespace edmd
}    // namespace sandswim
