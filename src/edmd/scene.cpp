/* ----------------------------------------------------------------------
   sandswim - event-driven engine: scene parsing
------------------------------------------------------------------------- */

#include "scene.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace sandswim {
namespace edmd {

  namespace {

    /* ---------------------------------------------------------------------- */

    double to_number(const std::string &key, const std::string &value)
    {
      const char *s = value.c_str();
      char *end = nullptr;
      errno = 0;
      const double v = std::strtod(s, &end);
      if (end == s || *end != '\0' || errno == ERANGE || !std::isfinite(v))
        throw InputError("key '" + key + "' needs a number, got '" + value + "'");
      return v;
    }

    long to_integer(const std::string &key, const std::string &value)
    {
      const char *s = value.c_str();
      char *end = nullptr;
      errno = 0;
      const long v = std::strtol(s, &end, 10);
      if (end == s || *end != '\0' || errno == ERANGE)
        throw InputError("key '" + key + "' needs an integer, got '" + value + "'");
      return v;
    }

    bool to_switch(const std::string &key, const std::string &value)
    {
      if (value == "on" || value == "yes" || value == "true" || value == "1") return true;
      if (value == "off" || value == "no" || value == "false" || value == "0") return false;
      throw InputError("key '" + key + "' needs on or off, got '" + value + "'");
    }

    std::string fmt(double v)
    {
      char buf[64];
      std::snprintf(buf, sizeof(buf), "%.17g", v);
      return buf;
    }

    const char *const KEYS[] = {"data",
                                "mass_rule",
                                "boundary_y",
                                "wall_bottom",
                                "gravity",
                                "restitution_grain",
                                "restitution_swimmer",
                                "restitution_wall",
                                "restitution_lid",
                                "tc",
                                "lid",
                                "lid_density",
                                "lid_height",
                                "lid_velocity",
                                "swimmer",
                                "anterior",
                                "posterior",
                                "dplus",
                                "dminus",
                                "lminus",
                                "lplus",
                                "period",
                                "deflate",
                                "bond_k",
                                "swimmer_density",
                                "swimmer_mass",
                                "bond_dt",
                                "swimmer_start",
                                "shell",
                                "swimmer_shell",
                                "lid_shell",
                                "watchdog_window",
                                "watchdog_events",
                                "watchdog_block",
                                "watchdog_rate",
                                "watchdog_stall",
                                "initial_overlap",
                                "overlap_tolerance",
                                "temperature",
                                "seed",
                                "run_time",
                                "dump_every",
                                "dump",
                                "strokes",
                                "thermo_every",
                                "thermo",
                                "checkpoint_every",
                                "checkpoint"};

  }    // namespace

  /* ---------------------------------------------------------------------- */

  std::vector<std::string> Scene::keys()
  {
    return std::vector<std::string>(std::begin(KEYS), std::end(KEYS));
  }

  /* ----------------------------------------------------------------------
   one key; range checks that need no other key happen here
------------------------------------------------------------------------- */

  void Scene::set(const std::string &key, const std::string &value)
  {
    auto number = [&]() {
      return to_number(key, value);
    };
    auto positive = [&]() {
      const double v = number();
      if (!(v > 0.0)) throw InputError("key '" + key + "' must be positive, got " + value);
      return v;
    };
    auto nonnegative = [&]() {
      const double v = number();
      if (v < 0.0) throw InputError("key '" + key + "' must not be negative, got " + value);
      return v;
    };
    auto restitution = [&]() {
      const double v = number();
      if (v < 0.0 || v > 1.0)
        throw InputError("key '" + key + "' is a restitution coefficient in [0, 1], got " + value);
      return v;
    };

    if (key == "data")
      data_file = value;
    else if (key == "mass_rule") {
      if (value != "area" && value != "volume")
        throw InputError("key 'mass_rule' is area or volume, got '" + value + "'");
      mass_rule = value;
    } else if (key == "boundary_y") {
      if (value == "periodic")
        periodic_y = true;
      else if (value == "wall")
        periodic_y = false;
      else
        throw InputError("key 'boundary_y' is periodic or wall, got '" + value + "'");
    } else if (key == "wall_bottom") {
      wall_bottom = number();
      wall_bottom_set = true;
    } else if (key == "gravity")
      gravity = nonnegative();
    else if (key == "restitution_grain")
      restitution_grain = restitution();
    else if (key == "restitution_swimmer")
      restitution_swimmer = restitution();
    else if (key == "restitution_wall")
      restitution_wall = restitution();
    else if (key == "restitution_lid")
      restitution_lid = restitution();
    else if (key == "tc")
      tc = nonnegative();
    else if (key == "lid")
      lid = to_switch(key, value);
    else if (key == "lid_density")
      lid_density = positive();
    else if (key == "lid_height") {
      lid_height = number();
      lid_height_set = true;
    } else if (key == "lid_velocity")
      lid_velocity = number();
    else if (key == "swimmer")
      swimmer = to_switch(key, value);
    else if (key == "anterior")
      anterior = to_integer(key, value);
    else if (key == "posterior")
      posterior = to_integer(key, value);
    else if (key == "dplus")
      stroke.dplus = positive();
    else if (key == "dminus") {
      stroke.dminus = positive();
      dminus_set = true;
    } else if (key == "lminus") {
      stroke.lminus = positive();
      lminus_set = true;
    } else if (key == "lplus") {
      stroke.lplus = positive();
      lplus_set = true;
    } else if (key == "period")
      stroke.period = positive();
    else if (key == "deflate") {
      stroke.deflate = number();
      if (!(stroke.deflate > 0.0 && stroke.deflate <= 1.0))
        throw InputError("key 'deflate' must be in (0, 1], got " + value);
    } else if (key == "bond_k")
      bond_k = positive();
    else if (key == "swimmer_density")
      swimmer_density = positive();
    else if (key == "swimmer_mass") {
      if (value == "area")
        swimmer_mass_area = true;
      else if (value == "fixed")
        swimmer_mass_area = false;
      else
        throw InputError("key 'swimmer_mass' is area or fixed, got '" + value + "'");
    } else if (key == "bond_dt")
      bond_dt = nonnegative();
    else if (key == "swimmer_start")
      swimmer_start = number();
    else if (key == "shell")
      shell = nonnegative();
    else if (key == "swimmer_shell")
      swimmer_shell = nonnegative();
    else if (key == "lid_shell")
      lid_shell = nonnegative();
    else if (key == "watchdog_window")
      watchdog_window = positive();
    else if (key == "watchdog_rate")
      watchdog_rate = positive();
    else if (key == "watchdog_stall")
      watchdog_stall = nonnegative();
    else if (key == "watchdog_block") {
      watchdog_block = to_integer(key, value);
      if (watchdog_block != 0 && watchdog_block < 100)
        throw InputError("key 'watchdog_block' is 0 (automatic) or at least 100, got " + value);
    } else if (key == "watchdog_events") {
      watchdog_events = to_integer(key, value);
      if (watchdog_events < 2)
        throw InputError("key 'watchdog_events' must be at least 2, got " + value);
    } else if (key == "initial_overlap") {
      if (value != "error" && value != "shrink" && value != "relax")
        throw InputError("key 'initial_overlap' is error, shrink or relax, got '" + value + "'");
      initial_overlap = value;
    } else if (key == "overlap_tolerance")
      overlap_tolerance = nonnegative();
    else if (key == "temperature")
      temperature = nonnegative();
    else if (key == "seed") {
      const long v = to_integer(key, value);
      if (v < 0) throw InputError("key 'seed' must not be negative, got " + value);
      seed = static_cast<uint64_t>(v);
    } else if (key == "run_time")
      run_time = nonnegative();
    else if (key == "dump_every")
      dump_every = nonnegative();
    else if (key == "dump")
      dump_file = value;
    else if (key == "strokes")
      strokes_file = value;
    else if (key == "thermo_every")
      thermo_every = nonnegative();
    else if (key == "thermo")
      thermo_file = value;
    else if (key == "checkpoint_every")
      checkpoint_every = nonnegative();
    else if (key == "checkpoint")
      checkpoint_file = value;
    else
      throw InputError("unknown key '" + key + "' (the keys are listed in docs/edmd.md)");
  }

  /* ---------------------------------------------------------------------- */

  StrokeParams Scene::stroke_params() const
  {
    StrokeParams p = StrokeParams::paper(stroke.dplus, stroke.period);
    if (dminus_set) p.dminus = stroke.dminus;
    if (lminus_set)
      p.lminus = stroke.lminus;
    else
      p.lminus = PaperDefaults::LMINUS_PER_DMINUS * p.dminus;
    if (lplus_set)
      p.lplus = stroke.lplus;
    else
      p.lplus = PaperDefaults::LENGTH_RATIO * p.lminus;
    p.deflate = stroke.deflate;
    return p;
  }

  /* ---------------------------------------------------------------------- */

  std::string Scene::problem() const
  {
    if (periodic_y && lid) return "a lid needs boundary_y wall, not periodic";
    if (periodic_y && gravity > 0.0)
      return "gravity " + fmt(gravity) + " needs boundary_y wall (a floor), not periodic";
    // a disk that stops dead on the floor under gravity rests there, which no
    // sequence of hard-disk events can represent (it meets the floor again
    // at once, for ever; the TC model cannot help a contact that is not closing)
    if (gravity > 0.0 && restitution_wall == 0.0)
      return "restitution_wall 0 under gravity " + fmt(gravity) +
          " would stop disks dead on the floor, where hard disks cannot rest; use a "
          "restitution_wall above 0";
    if (swimmer) {
      if (anterior < 0 || posterior < 0)
        return "the swimmer needs 'anterior ID' and 'posterior ID' (atom IDs of the data file)";
      if (anterior == posterior)
        return "anterior and posterior must be different atoms, both are " +
            std::to_string(anterior);
      if (!(stroke.dplus > 0.0)) return "the swimmer needs 'dplus D' (its maximum diameter)";
      if (!(stroke.period > 0.0)) return "the swimmer needs 'period T' (one phase of the stroke)";
      const std::string why = stroke_params().problem();
      if (!why.empty()) return "stroke: " + why;
    }
    if (dump_every > 0.0 && dump_file.empty()) return "dump_every is set but no 'dump FILE'";
    if (checkpoint_every > 0.0 && checkpoint_file.empty())
      return "checkpoint_every is set but no 'checkpoint FILE'";
    return {};
  }

  /* ---------------------------------------------------------------------- */

  std::string Scene::to_text() const
  {
    std::ostringstream o;
    auto kv = [&](const char *k, const std::string &v) {
      if (!v.empty()) o << k << ' ' << v << '\n';
    };
    kv("data", data_file);
    kv("mass_rule", mass_rule);
    kv("boundary_y", periodic_y ? "periodic" : "wall");
    if (wall_bottom_set) kv("wall_bottom", fmt(wall_bottom));
    kv("gravity", fmt(gravity));
    kv("restitution_grain", fmt(restitution_grain));
    kv("restitution_swimmer", fmt(restitution_swimmer));
    kv("restitution_wall", fmt(restitution_wall));
    kv("restitution_lid", fmt(restitution_lid));
    kv("tc", fmt(tc));
    kv("lid", lid ? "on" : "off");
    kv("lid_density", fmt(lid_density));
    if (lid_height_set) kv("lid_height", fmt(lid_height));
    kv("lid_velocity", fmt(lid_velocity));
    kv("swimmer", swimmer ? "on" : "off");
    if (anterior >= 0) kv("anterior", std::to_string(anterior));
    if (posterior >= 0) kv("posterior", std::to_string(posterior));
    if (stroke.dplus > 0.0) kv("dplus", fmt(stroke.dplus));
    if (dminus_set) kv("dminus", fmt(stroke.dminus));
    if (lminus_set) kv("lminus", fmt(stroke.lminus));
    if (lplus_set) kv("lplus", fmt(stroke.lplus));
    if (stroke.period > 0.0) kv("period", fmt(stroke.period));
    kv("deflate", fmt(stroke.deflate));
    kv("bond_k", fmt(bond_k));
    kv("swimmer_density", fmt(swimmer_density));
    kv("swimmer_mass", swimmer_mass_area ? "area" : "fixed");
    kv("bond_dt", fmt(bond_dt));
    kv("swimmer_start", fmt(swimmer_start));
    kv("shell", fmt(shell));
    kv("swimmer_shell", fmt(swimmer_shell));
    kv("lid_shell", fmt(lid_shell));
    kv("watchdog_window", fmt(watchdog_window));
    kv("watchdog_events", std::to_string(watchdog_events));
    kv("watchdog_block", std::to_string(watchdog_block));
    kv("watchdog_rate", fmt(watchdog_rate));
    kv("watchdog_stall", fmt(watchdog_stall));
    kv("initial_overlap", initial_overlap);
    kv("overlap_tolerance", fmt(overlap_tolerance));
    if (temperature >= 0.0) kv("temperature", fmt(temperature));
    kv("seed", std::to_string(seed));
    kv("run_time", fmt(run_time));
    kv("dump_every", fmt(dump_every));
    kv("dump", dump_file);
    kv("strokes", strokes_file);
    kv("thermo_every", fmt(thermo_every));
    kv("thermo", thermo_file);
    kv("checkpoint_every", fmt(checkpoint_every));
    kv("checkpoint", checkpoint_file);
    return o.str();
  }

  /* ---------------------------------------------------------------------- */

  std::string Scene::resolve(const std::string &path) const
  {
    if (path.empty() || path[0] == '/' || base_dir.empty()) return path;
    return base_dir + "/" + path;
  }

  /* ----------------------------------------------------------------------
   "key value" lines; errors carry name:line
------------------------------------------------------------------------- */

  Scene Scene::from_text(const std::string &text, const std::string &name)
  {
    Scene s;
    std::istringstream in(text);
    std::string line;
    int lineno = 0;
    while (std::getline(in, line)) {
      ++lineno;
      const auto hash = line.find('#');
      if (hash != std::string::npos) line.erase(hash);
      std::istringstream words(line);
      std::string key, value, extra;
      if (!(words >> key)) continue;
      if (!(words >> value))
        throw InputError(name + ":" + std::to_string(lineno) + ": key '" + key + "' has no value");
      if (words >> extra)
        throw InputError(name + ":" + std::to_string(lineno) + ": key '" + key +
                         "' takes one value, got also '" + extra + "'");
      try {
        s.set(key, value);
      } catch (const InputError &e) {
        throw InputError(name + ":" + std::to_string(lineno) + ": " + e.what());
      }
    }
    return s;
  }

  Scene Scene::from_file(const std::string &path)
  {
    std::ifstream in(path);
    if (!in) throw InputError("cannot open scene file '" + path + "'");
    std::stringstream buf;
    buf << in.rdbuf();
    Scene s = from_text(buf.str(), path);
    const auto slash = path.rfind('/');
    s.base_dir = slash == std::string::npos ? std::string(".") : path.substr(0, slash);
    return s;
  }

}    // namespace edmd
}    // namespace sandswim
