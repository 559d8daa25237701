/* ----------------------------------------------------------------------
   sandswim - event-driven engine: scene parsing
------------------------------------------------------------------------- */

#include "scene.h"

#include "contact.h"

#include <algorithm>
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
                                "bed_info",
                                "mass_rule",
                                "boundary_y",
                                "wall_bottom",
                                "gravity",
                                "restitution_grain",
                                "restitution_swimmer",
                                "restitution_wall",
                                "lid_restitution",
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
                                "start",
                                "driven",
                                "driven_vx",
                                "driven_vy",
                                "driven_shell",
                                "momentum_every",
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

    // documented aliases (docs/edmd.md): alias -> canonical key
    const char *const ALIASES[][2] = {{"swimmer_start", "start"},
                                      {"restitution_lid", "lid_restitution"}};

  }    // namespace

  /* ---------------------------------------------------------------------- */

  std::string Scene::canonical(const std::string &key)
  {
    for (const auto &a : ALIASES)
      if (key == a[0]) return a[1];
    return key;
  }

  bool Scene::has(const std::string &key) const
  {
    return std::find(given.begin(), given.end(), canonical(key)) != given.end();
  }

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
    // dispatch on the canonical name; messages name the key as given
    const std::string ckey = canonical(key);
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
    // the model's one range of a restitution, (0, 1] (contact.h)
    auto restitution = [&]() {
      const double v = number();
      const std::string why = restitution_problem(key, v);
      if (!why.empty()) throw InputError("key '" + key + "': " + why);
      return v;
    };

    if (ckey == "data")
      data_file = value;
    else if (ckey == "bed_info")
      bed_info = value;
    else if (ckey == "mass_rule") {
      if (!parse_data_density(value, mass_rule))
        throw InputError("key 'mass_rule' is area or volume, got '" + value + "'");
    } else if (ckey == "boundary_y") {
      if (value == "periodic")
        periodic_y = true;
      else if (value == "wall")
        periodic_y = false;
      else
        throw InputError("key 'boundary_y' is periodic or wall, got '" + value + "'");
    } else if (ckey == "wall_bottom") {
      wall_bottom = number();
      wall_bottom_set = true;
    } else if (ckey == "gravity")
      gravity = nonnegative();
    else if (ckey == "restitution_grain")
      restitution_grain = restitution();
    else if (ckey == "restitution_swimmer")
      restitution_swimmer = restitution();
    else if (ckey == "restitution_wall")
      restitution_wall = restitution();
    else if (ckey == "lid_restitution")
      lid_restitution = restitution();
    else if (ckey == "tc")
      tc = nonnegative();
    else if (ckey == "lid")
      lid = to_switch(key, value);
    else if (ckey == "lid_density")
      lid_density = positive();
    else if (ckey == "lid_height") {
      lid_height = number();
      lid_height_set = true;
    } else if (ckey == "lid_velocity")
      lid_velocity = number();
    else if (ckey == "swimmer")
      swimmer = to_switch(key, value);
    else if (ckey == "anterior")
      anterior = to_integer(key, value);
    else if (ckey == "posterior")
      posterior = to_integer(key, value);
    else if (ckey == "dplus")
      stroke.dplus = positive();
    else if (ckey == "dminus") {
      stroke.dminus = positive();
      dminus_set = true;
    } else if (ckey == "lminus") {
      stroke.lminus = positive();
      lminus_set = true;
    } else if (ckey == "lplus") {
      stroke.lplus = positive();
      lplus_set = true;
    } else if (ckey == "period")
      stroke.period = positive();
    else if (ckey == "deflate") {
      stroke.deflate = number();
      if (!(stroke.deflate > 0.0 && stroke.deflate <= 1.0))
        throw InputError("key 'deflate' must be in (0, 1], got " + value);
    } else if (ckey == "bond_k")
      bond_k = positive();
    else if (ckey == "swimmer_density")
      swimmer_density = positive();
    else if (ckey == "swimmer_mass") {
      if (!parse_swimmer_mass(value, swimmer_mass))
        throw InputError("key 'swimmer_mass' is area or fixed, got '" + value + "'");
    } else if (ckey == "bond_dt")
      bond_dt = nonnegative();
    else if (ckey == "start")
      start = number();
    else if (ckey == "driven") {
      driven = to_integer(key, value);
      if (driven < 1)
        throw InputError("key 'driven' is the atom ID of the driven disk (a positive integer), "
                         "got " +
                         value);
    } else if (ckey == "driven_vx")
      driven_vx = number();
    else if (ckey == "driven_vy")
      driven_vy = number();
    else if (ckey == "driven_shell")
      driven_shell = nonnegative();
    else if (ckey == "momentum_every")
      momentum_every = nonnegative();
    else if (ckey == "shell")
      shell = nonnegative();
    else if (ckey == "swimmer_shell")
      swimmer_shell = nonnegative();
    else if (ckey == "lid_shell")
      lid_shell = nonnegative();
    else if (ckey == "watchdog_window")
      watchdog_window = positive();
    else if (ckey == "watchdog_rate")
      watchdog_rate = positive();
    else if (ckey == "watchdog_stall")
      watchdog_stall = nonnegative();
    else if (ckey == "watchdog_block") {
      watchdog_block = to_integer(key, value);
      if (watchdog_block != 0 && watchdog_block < 100)
        throw InputError("key 'watchdog_block' is 0 (automatic) or at least 100, got " + value);
    } else if (ckey == "watchdog_events") {
      watchdog_events = to_integer(key, value);
      if (watchdog_events < 2)
        throw InputError("key 'watchdog_events' must be at least 2, got " + value);
    } else if (ckey == "initial_overlap") {
      if (value != "error" && value != "shrink" && value != "relax")
        throw InputError("key 'initial_overlap' is error, shrink or relax, got '" + value + "'");
      initial_overlap = value;
    } else if (ckey == "overlap_tolerance")
      overlap_tolerance = nonnegative();
    else if (ckey == "temperature")
      temperature = nonnegative();
    else if (ckey == "seed") {
      const long v = to_integer(key, value);
      if (v < 0) throw InputError("key 'seed' must not be negative, got " + value);
      seed = static_cast<uint64_t>(v);
    } else if (ckey == "run_time")
      run_time = nonnegative();
    else if (ckey == "dump_every")
      dump_every = nonnegative();
    else if (ckey == "dump")
      dump_file = value;
    else if (ckey == "strokes")
      strokes_file = value;
    else if (ckey == "thermo_every")
      thermo_every = nonnegative();
    else if (ckey == "thermo")
      thermo_file = value;
    else if (ckey == "checkpoint_every")
      checkpoint_every = nonnegative();
    else if (ckey == "checkpoint")
      checkpoint_file = value;
    else
      throw InputError("unknown key '" + key + "' (the keys are listed in docs/edmd.md)");
    if (!has(ckey)) given.push_back(ckey);
  }

  /* ----------------------------------------------------------------------
   the bed tool's info file: "variable NAME equal VALUE" and "variable NAME
   string VALUE" lines ('#' comments); the numbers the scene does not set
------------------------------------------------------------------------- */

  void Scene::apply_bed_info()
  {
    if (bed_info.empty()) return;
    const std::string path = resolve(bed_info);
    std::ifstream in(path);
    if (!in)
      throw InputError((bed_info_origin.empty() ? std::string() : bed_info_origin + ": ") +
                       "bed_info: cannot open bed info file '" + path + "'");
    // bed variable -> scene key
    const char *const TAKEN[][2] = {{"bed_lid_height", "lid_height"},
                                    {"bed_lid_density", "lid_density"},
                                    {"swimmer_anterior", "anterior"},
                                    {"swimmer_posterior", "posterior"},
                                    {"swimmer_dplus", "dplus"}};
    std::vector<std::pair<std::string, std::string>> found;    // key, value text
    std::string line;
    int lineno = 0;
    while (std::getline(in, line)) {
      ++lineno;
      const std::string where = path + ":" + std::to_string(lineno) + ": ";
      const auto hash = line.find('#');
      if (hash != std::string::npos) line.erase(hash);
      std::istringstream words(line);
      std::string command, name, style, value, extra;
      if (!(words >> command)) continue;
      if (command != "variable" || !(words >> name >> style >> value) || (words >> extra))
        throw InputError(where +
                         "expected 'variable NAME equal VALUE' or 'variable NAME "
                         "string VALUE', got '" +
                         line + "'");
      if (style != "equal" && style != "string")
        throw InputError(where + "variable " + name + ": style '" + style +
                         "' is not equal or string");
      double v = 0.0;
      if (style == "equal") {
        const char *s = value.c_str();
        char *end = nullptr;
        errno = 0;
        v = std::strtod(s, &end);
        if (end == s || *end != '\0' || errno == ERANGE || !std::isfinite(v))
          throw InputError(where + "variable " + name + " needs a number, got '" + value + "'");
      }
      for (const auto &nk : TAKEN) {
        if (name != nk[0]) continue;
        if (style != "equal")
          throw InputError(where + "variable " + name + " needs a number (equal style)");
        std::string text = value;
        if (name == "swimmer_anterior" || name == "swimmer_posterior") {
          if (v != std::floor(v) || std::fabs(v) > 9.0e15)
            throw InputError(where + "variable " + name + " is an atom ID, got '" + value + "'");
          text = std::to_string(static_cast<long>(v));
        }
        found.emplace_back(nk[1], text);
        try {
          if (!has(nk[1])) {
            Scene probe;    // range checks of the key, without touching this scene yet
            probe.set(nk[1], text);
          }
        } catch (const InputError &e) {
          throw InputError(where + "variable " + name + ": " + e.what());
        }
      }
    }
    for (const auto &kv : found)
      if (!has(kv.first)) set(kv.first, kv.second);
  }

  /* ---------------------------------------------------------------------- */

  StrokeParams Scene::stroke_params() const
  {
    StrokeParams::Overrides o;
    if (dminus_set) o.dminus = stroke.dminus;
    if (lminus_set) o.lminus = stroke.lminus;
    if (lplus_set) o.lplus = stroke.lplus;
    o.deflate = stroke.deflate;
    return StrokeParams::derive(stroke.dplus, stroke.period, o);
  }

  /* ---------------------------------------------------------------------- */

  std::string Scene::problem() const
  {
    // the model's range of every restitution (also for values set directly)
    const std::pair<const char *, double> es[] = {{"restitution_grain", restitution_grain},
                                                  {"restitution_swimmer", restitution_swimmer},
                                                  {"restitution_wall", restitution_wall},
                                                  {"lid_restitution", lid_restitution}};
    for (const auto &e : es) {
      const std::string why = restitution_problem(e.first, e.second);
      if (!why.empty()) return why;
    }
    if (periodic_y && lid) return "a lid needs boundary_y wall, not periodic";
    if (periodic_y && gravity > 0.0)
      return "gravity " + fmt(gravity) + " needs boundary_y wall (a floor), not periodic";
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
    if (driven < 0) {
      for (const char *k : {"driven_vx", "driven_vy", "driven_shell"})
        if (has(k))
          return std::string(k) + " is set but no 'driven ID' (the driven disk's atom ID)";
    } else if (swimmer) {
      return "driven " + std::to_string(driven) +
          ": a scene has a driven disk or a swimmer, not both";
    }
    if (momentum_every > 0.0 && swimmer)
      return "momentum_every " + fmt(momentum_every) + ": not with a swimmer";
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
    kv("bed_info", bed_info);
    kv("mass_rule", data_density_name(mass_rule));
    kv("boundary_y", periodic_y ? "periodic" : "wall");
    if (wall_bottom_set) kv("wall_bottom", fmt(wall_bottom));
    kv("gravity", fmt(gravity));
    kv("restitution_grain", fmt(restitution_grain));
    kv("restitution_swimmer", fmt(restitution_swimmer));
    kv("restitution_wall", fmt(restitution_wall));
    kv("lid_restitution", fmt(lid_restitution));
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
    kv("swimmer_mass", swimmer_mass_name(swimmer_mass));
    kv("bond_dt", fmt(bond_dt));
    kv("start", fmt(start));
    if (driven >= 0) {
      kv("driven", std::to_string(driven));
      kv("driven_vx", fmt(driven_vx));
      kv("driven_vy", fmt(driven_vy));
      kv("driven_shell", fmt(driven_shell));
    }
    if (momentum_every > 0.0) kv("momentum_every", fmt(momentum_every));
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
    struct Seen {
      std::string canonical, as_given;
      int line;
    };
    std::vector<Seen> seen;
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
      // a key twice in one file is a mistake (the CLI's --set and Python may
      // override a file's value: that is deliberate)
      const std::string ckey = canonical(key);
      for (const Seen &k : seen)
        if (k.canonical == ckey)
          throw InputError(name + ":" + std::to_string(lineno) + ": key '" + key +
                           "' given twice (line " + std::to_string(k.line) + " sets it already" +
                           (k.as_given == key ? std::string() : " as '" + k.as_given + "'") + ")");
      seen.push_back({ckey, key, lineno});
      try {
        s.set(key, value);
      } catch (const InputError &e) {
        throw InputError(name + ":" + std::to_string(lineno) + ": " + e.what());
      }
      if (ckey == "bed_info") s.bed_info_origin = name + ":" + std::to_string(lineno);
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
