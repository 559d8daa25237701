/* ----------------------------------------------------------------------
   sandswim - event-driven engine: scene parsing
------------------------------------------------------------------------- */

#include "scene.h"

#include "bed_info.h"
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

    // a key's value as given, with the parsers of its kinds; each message
    // names the key as given (an alias or the canonical name)
    struct Given {
      const std::string &key;
      const std::string &value;

      double number() const { return to_number(key, value); }
      double positive() const
      {
        const double v = number();
        if (!(v > 0.0)) throw InputError("key '" + key + "' must be positive, got " + value);
        return v;
      }
      double nonnegative() const
      {
        const double v = number();
        if (v < 0.0) throw InputError("key '" + key + "' must not be negative, got " + value);
        return v;
      }
      // the model's one range of a restitution, (0, 1] (contact.h)
      double restitution() const
      {
        const double v = number();
        const std::string why = restitution_problem(key, v);
        if (!why.empty()) throw InputError("key '" + key + "': " + why);
        return v;
      }
      long integer() const { return to_integer(key, value); }
      bool on_off() const { return to_switch(key, value); }
    };

    /* ----------------------------------------------------------------------
   one scene key: the one table below is the parser (Scene::set), the
   writer (Scene::to_text, in this order), the key list (Scene::keys,
   Python's scene_keys) and what Scene::problem checks for every key
   (restitution ranges, the driven disk's keys)
------------------------------------------------------------------------- */

    struct SceneKey {
      const char *name;                                  // canonical
      void (*set)(Scene &, const Given &);               // parse and store, or throw InputError
      std::string (*text)(const Scene &);                // the value to_text writes; "" = none
      const char *alias = nullptr;                       // a documented alias (docs/edmd.md)
      double (*restitution)(const Scene &) = nullptr;    // a restitution: its range is checked
      bool of_driven = false;    // only with 'driven ID': written with it, refused without
    };

    // the kinds of key, each a member of Scene
    template <double Scene::*M, double (Given::*PARSE)() const>
    constexpr SceneKey double_key(const char *name)
    {
      return {name,
              [](Scene &s, const Given &g) {
                s.*M = (g.*PARSE)();
              },
              [](const Scene &s) {
                return fmt(s.*M);
              }};
    }
    template <double Scene::*M> constexpr SceneKey number(const char *name)
    {
      return double_key<M, &Given::number>(name);
    }
    template <double Scene::*M> constexpr SceneKey positive(const char *name)
    {
      return double_key<M, &Given::positive>(name);
    }
    template <double Scene::*M> constexpr SceneKey nonnegative(const char *name)
    {
      return double_key<M, &Given::nonnegative>(name);
    }
    template <double Scene::*M>
    constexpr SceneKey restitution(const char *name, const char *alias = nullptr)
    {
      SceneKey k = double_key<M, &Given::restitution>(name);
      k.alias = alias;
      k.restitution = [](const Scene &s) {
        return s.*M;
      };
      return k;
    }
    // a file name; an empty one is not written
    template <std::string Scene::*M> constexpr SceneKey text(const char *name)
    {
      return {name,
              [](Scene &s, const Given &g) {
                s.*M = g.value;
              },
              [](const Scene &s) {
                return s.*M;
              }};
    }
    template <bool Scene::*M> constexpr SceneKey on_off(const char *name)
    {
      return {name,
              [](Scene &s, const Given &g) {
                s.*M = g.on_off();
              },
              [](const Scene &s) {
                return std::string(s.*M ? "on" : "off");
              }};
    }
    // a number written only once set (SET: whether it was)
    template <double Scene::*M, bool Scene::*SET> constexpr SceneKey number_if_set(const char *name)
    {
      return {name,
              [](Scene &s, const Given &g) {
                s.*M = g.number();
                s.*SET = true;
              },
              [](const Scene &s) {
                return s.*SET ? fmt(s.*M) : std::string();
              }};
    }
    // a stroke parameter (positive) the scene may leave to the paper's proportions
    template <double StrokeParams::*M, bool Scene::*SET>
    constexpr SceneKey stroke_override(const char *name)
    {
      return {name,
              [](Scene &s, const Given &g) {
                s.stroke.*M = g.positive();
                s.*SET = true;
              },
              [](const Scene &s) {
                return s.*SET ? fmt(s.stroke.*M) : std::string();
              }};
    }
    // a required stroke parameter (positive), written once given
    template <double StrokeParams::*M> constexpr SceneKey stroke_required(const char *name)
    {
      return {name,
              [](Scene &s, const Given &g) {
                s.stroke.*M = g.positive();
              },
              [](const Scene &s) {
                return s.stroke.*M > 0.0 ? fmt(s.stroke.*M) : std::string();
              }};
    }
    // an atom ID of the data file, written once given
    template <long Scene::*M> constexpr SceneKey atom_id(const char *name)
    {
      return {name,
              [](Scene &s, const Given &g) {
                s.*M = g.integer();
              },
              [](const Scene &s) {
                return s.*M >= 0 ? std::to_string(s.*M) : std::string();
              }};
    }
    // a key of the driven disk (written only with 'driven ID', refused without)
    constexpr SceneKey of_driven(SceneKey k)
    {
      k.of_driven = true;
      return k;
    }

    constexpr SceneKey KEYS[] = {
        text<&Scene::data_file>("data"),
        text<&Scene::bed_info>("bed_info"),
        {"mass_rule",
         [](Scene &s, const Given &g) {
           if (!parse_data_density(g.value, s.mass_rule))
             throw InputError("key 'mass_rule' is area or volume, got '" + g.value + "'");
         },
         [](const Scene &s) {
           return std::string(data_density_name(s.mass_rule));
         }},
        {"boundary_y",
         [](Scene &s, const Given &g) {
           if (g.value == "periodic")
             s.periodic_y = true;
           else if (g.value == "wall")
             s.periodic_y = false;
           else
             throw InputError("key 'boundary_y' is periodic or wall, got '" + g.value + "'");
         },
         [](const Scene &s) {
           return std::string(s.periodic_y ? "periodic" : "wall");
         }},
        number_if_set<&Scene::wall_bottom, &Scene::wall_bottom_set>("wall_bottom"),
        nonnegative<&Scene::gravity>("gravity"),
        restitution<&Scene::restitution_grain>("restitution_grain"),
        restitution<&Scene::restitution_swimmer>("restitution_swimmer"),
        restitution<&Scene::restitution_wall>("restitution_wall"),
        restitution<&Scene::lid_restitution>("lid_restitution", "restitution_lid"),
        nonnegative<&Scene::tc>("tc"),
        nonnegative<&Scene::elastic_below>("elastic_below"),
        on_off<&Scene::lid>("lid"),
        positive<&Scene::lid_density>("lid_density"),
        number_if_set<&Scene::lid_height, &Scene::lid_height_set>("lid_height"),
        number<&Scene::lid_velocity>("lid_velocity"),
        on_off<&Scene::swimmer>("swimmer"),
        atom_id<&Scene::anterior>("anterior"),
        atom_id<&Scene::posterior>("posterior"),
        stroke_required<&StrokeParams::dplus>("dplus"),
        stroke_override<&StrokeParams::dminus, &Scene::dminus_set>("dminus"),
        stroke_override<&StrokeParams::lminus, &Scene::lminus_set>("lminus"),
        stroke_override<&StrokeParams::lplus, &Scene::lplus_set>("lplus"),
        stroke_required<&StrokeParams::period>("period"),
        {"deflate",
         [](Scene &s, const Given &g) {
           s.stroke.deflate = g.number();
           if (!(s.stroke.deflate > 0.0 && s.stroke.deflate <= 1.0))
             throw InputError("key 'deflate' must be in (0, 1], got " + g.value);
         },
         [](const Scene &s) {
           return fmt(s.stroke.deflate);
         }},
        positive<&Scene::bond_k>("bond_k"),
        positive<&Scene::swimmer_density>("swimmer_density"),
        {"swimmer_mass",
         [](Scene &s, const Given &g) {
           if (!parse_swimmer_mass(g.value, s.swimmer_mass))
             throw InputError("key 'swimmer_mass' is area or fixed, got '" + g.value + "'");
         },
         [](const Scene &s) {
           return std::string(swimmer_mass_name(s.swimmer_mass));
         }},
        nonnegative<&Scene::bond_dt>("bond_dt"),
        [] {
          SceneKey k = number<&Scene::start>("start");
          k.alias = "swimmer_start";
          return k;
        }(),
        {"driven",
         [](Scene &s, const Given &g) {
           s.driven = g.integer();
           if (s.driven < 1)
             throw InputError(
                 "key 'driven' is the atom ID of the driven disk (a positive integer), got " +
                 g.value);
         },
         [](const Scene &s) {
           return s.driven >= 0 ? std::to_string(s.driven) : std::string();
         }},
        of_driven(number<&Scene::driven_vx>("driven_vx")),
        of_driven(number<&Scene::driven_vy>("driven_vy")),
        of_driven(nonnegative<&Scene::driven_shell>("driven_shell")),
        {"momentum_every",
         [](Scene &s, const Given &g) {
           s.momentum_every = g.nonnegative();
         },
         [](const Scene &s) {
           return s.momentum_every > 0.0 ? fmt(s.momentum_every) : std::string();
         }},
        nonnegative<&Scene::shell>("shell"),
        nonnegative<&Scene::swimmer_shell>("swimmer_shell"),
        nonnegative<&Scene::lid_shell>("lid_shell"),
        positive<&Scene::watchdog_window>("watchdog_window"),
        {"watchdog_events",
         [](Scene &s, const Given &g) {
           s.watchdog_events = g.integer();
           if (s.watchdog_events < 2)
             throw InputError("key 'watchdog_events' must be at least 2, got " + g.value);
         },
         [](const Scene &s) {
           return std::to_string(s.watchdog_events);
         }},
        {"watchdog_block",
         [](Scene &s, const Given &g) {
           s.watchdog_block = g.integer();
           if (s.watchdog_block != 0 && s.watchdog_block < 100)
             throw InputError("key 'watchdog_block' is 0 (automatic) or at least 100, got " +
                              g.value);
         },
         [](const Scene &s) {
           return std::to_string(s.watchdog_block);
         }},
        positive<&Scene::watchdog_rate>("watchdog_rate"),
        nonnegative<&Scene::watchdog_stall>("watchdog_stall"),
        {"initial_overlap",
         [](Scene &s, const Given &g) {
           if (g.value != "error" && g.value != "shrink" && g.value != "relax")
             throw InputError("key 'initial_overlap' is error, shrink or relax, got '" + g.value +
                              "'");
           s.initial_overlap = g.value;
         },
         [](const Scene &s) {
           return s.initial_overlap;
         }},
        nonnegative<&Scene::overlap_tolerance>("overlap_tolerance"),
        {"temperature",
         [](Scene &s, const Given &g) {
           s.temperature = g.nonnegative();
         },
         [](const Scene &s) {
           return s.temperature >= 0.0 ? fmt(s.temperature) : std::string();
         }},
        {"seed",
         [](Scene &s, const Given &g) {
           const long v = g.integer();
           if (v < 0) throw InputError("key 'seed' must not be negative, got " + g.value);
           s.seed = static_cast<uint64_t>(v);
         },
         [](const Scene &s) {
           return std::to_string(s.seed);
         }},
        nonnegative<&Scene::run_time>("run_time"),
        nonnegative<&Scene::dump_every>("dump_every"),
        text<&Scene::dump_file>("dump"),
        text<&Scene::strokes_file>("strokes"),
        nonnegative<&Scene::thermo_every>("thermo_every"),
        text<&Scene::thermo_file>("thermo"),
        nonnegative<&Scene::checkpoint_every>("checkpoint_every"),
        text<&Scene::checkpoint_file>("checkpoint"),
    };

    // the row of a canonical key, or nullptr
    const SceneKey *find_key(const std::string &name)
    {
      for (const SceneKey &k : KEYS)
        if (name == k.name) return &k;
      return nullptr;
    }

  }    // namespace

  /* ---------------------------------------------------------------------- */

  std::string Scene::canonical(const std::string &key)
  {
    for (const SceneKey &k : KEYS)
      if (k.alias && key == k.alias) return k.name;
    return key;
  }

  bool Scene::has(const std::string &key) const
  {
    return std::find(given.begin(), given.end(), canonical(key)) != given.end();
  }

  /* ---------------------------------------------------------------------- */

  std::vector<std::string> Scene::keys()
  {
    std::vector<std::string> out;
    for (const SceneKey &k : KEYS) out.emplace_back(k.name);
    return out;
  }

  /* ----------------------------------------------------------------------
   one key; range checks that need no other key happen here
------------------------------------------------------------------------- */

  void Scene::set(const std::string &key, const std::string &value)
  {
    // dispatch on the canonical name; messages name the key as given
    const std::string ckey = canonical(key);
    const SceneKey *k = find_key(ckey);
    if (!k) throw InputError("unknown key '" + key + "' (the keys are listed in docs/edmd.md)");
    k->set(*this, Given{key, value});
    if (!has(ckey)) given.push_back(ckey);
  }

  /* ----------------------------------------------------------------------
   the bed tool's info file (model: bed_info.h, its one reader): the
   numbers the scene does not set, by the one map BED_INFO_SCENE_KEYS
------------------------------------------------------------------------- */

  void Scene::apply_bed_info()
  {
    if (bed_info.empty()) return;
    const std::string path = resolve(bed_info);
    std::ifstream in(path);
    if (!in)
      throw InputError((bed_info_origin.empty() ? std::string() : bed_info_origin + ": ") +
                       "bed_info: cannot open bed info file '" + path + "'");
    BedInfo info;
    try {
      info = parse_bed_info(in, path);
    } catch (const BedInfoError &e) {
      throw InputError(e.what());
    }
    std::vector<std::pair<std::string, std::string>> found;    // key, value text
    for (const BedInfoVariable &v : info.variables)            // in the file's order
      for (const BedInfoSceneKey &nk : BED_INFO_SCENE_KEYS) {
        if (v.name != nk.variable) continue;
        const std::string where = path + ":" + std::to_string(v.line) + ": ";
        if (v.is_string)
          throw InputError(where + "variable " + v.name + " needs a number (equal style)");
        std::string text = v.text;
        if (nk.atom_id) {
          if (v.number != std::floor(v.number) || std::fabs(v.number) > 9.0e15)
            throw InputError(where + "variable " + v.name + " is an atom ID, got '" + v.text + "'");
          text = std::to_string(static_cast<long>(v.number));
        }
        found.emplace_back(nk.scene_key, text);
        try {
          if (!has(nk.scene_key)) {
            Scene probe;    // range checks of the key, without touching this scene yet
            probe.set(nk.scene_key, text);
          }
        } catch (const InputError &e) {
          throw InputError(where + "variable " + v.name + ": " + e.what());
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
    for (const SceneKey &k : KEYS)
      if (k.restitution) {
        const std::string why = restitution_problem(k.name, k.restitution(*this));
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
      for (const SceneKey &k : KEYS)
        if (k.of_driven && has(k.name))
          return std::string(k.name) + " is set but no 'driven ID' (the driven disk's atom ID)";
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
    for (const SceneKey &k : KEYS) {
      if (k.of_driven && driven < 0) continue;
      const std::string v = k.text(*this);
      if (!v.empty()) o << k.name << ' ' << v << '\n';
    }
    return o.str();
  }

  /* ---------------------------------------------------------------------- */

  std::string Scene::differences(const Scene &other, const std::string &other_name,
                                 const std::vector<std::string> &ignore) const
  {
    std::string out;
    for (const SceneKey &k : KEYS) {
      if (std::find(ignore.begin(), ignore.end(), k.name) != ignore.end()) continue;
      const std::string mine = k.of_driven && driven < 0 ? std::string() : k.text(*this);
      const std::string theirs = k.of_driven && other.driven < 0 ? std::string() : k.text(other);
      if (mine == theirs) continue;
      if (!out.empty()) out += "; ";
      out += std::string(k.name) + " " + (mine.empty() ? "(not set)" : mine) + " (" + other_name +
          ": " + (theirs.empty() ? "not set" : theirs) + ")";
    }
    return out;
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
