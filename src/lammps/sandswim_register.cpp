/* ----------------------------------------------------------------------
   sandswim - registration of the sandswim styles

   Styles are found the LAMMPS way: each src/lammps/fix_*.h declares
   FixStyle(name,Class) under FIX_CLASS, and CMake lists those headers in
   style_sandswim_fix.h (compute_*.h: ComputeStyle under COMPUTE_CLASS,
   style_sandswim_compute.h; pair_*.h: PairStyle under PAIR_CLASS,
   style_sandswim_pair.h).  Registration inserts creators into
   lmp->modify->fix_map and compute_map and lmp->force->pair_map, as
   LAMMPS' own PLUGIN package does.
------------------------------------------------------------------------- */

#include "sandswim.h"

#include "force.h"
#include "lammps.h"
#include "lammpsplugin.h"
#include "modify.h"

#include "style_sandswim_compute.h"    // IWYU pragma: keep
#include "style_sandswim_fix.h"        // IWYU pragma: keep
#include "style_sandswim_pair.h"       // IWYU pragma: keep

#include <cstring>
#include <string>
#include <vector>

using namespace LAMMPS_NS;

namespace {

// one creator and one table entry for every kind of style (Fix, Compute;
// a Pair's constructor takes no arguments)
template <typename Base, typename T> Base *creator(LAMMPS *lmp, int narg, char **arg)
{
  return new T(lmp, narg, arg);
}

template <typename T> Pair *pair_creator(LAMMPS *lmp)
{
  return new T(lmp);
}

template <typename Base> struct StyleEntry {
  const char *name;
  Base *(*creator)(LAMMPS *, int, char **);
};

const std::vector<StyleEntry<Fix>> &fix_styles()
{
  static const std::vector<StyleEntry<Fix>> styles = [] {
    std::vector<StyleEntry<Fix>> list;
#define FIX_CLASS
#define FixStyle(key, Class) list.push_back({#key, &creator<Fix, Class>})
#include "style_sandswim_fix.h"
#undef FixStyle
#undef FIX_CLASS
    return list;
  }();
  return styles;
}

const std::vector<StyleEntry<Compute>> &compute_styles()
{
  static const std::vector<StyleEntry<Compute>> styles = [] {
    std::vector<StyleEntry<Compute>> list;
#define COMPUTE_CLASS
#define ComputeStyle(key, Class) list.push_back({#key, &creator<Compute, Class>})
#include "style_sandswim_compute.h"
#undef ComputeStyle
#undef COMPUTE_CLASS
    return list;
  }();
  return styles;
}

struct PairEntry {
  const char *name;
  Pair *(*creator)(LAMMPS *);
};

const std::vector<PairEntry> &pair_styles()
{
  static const std::vector<PairEntry> styles = [] {
    std::vector<PairEntry> list;
#define PAIR_CLASS
#define PairStyle(key, Class) list.push_back({#key, &pair_creator<Class>})
#include "style_sandswim_pair.h"
#undef PairStyle
#undef PAIR_CLASS
    return list;
  }();
  return styles;
}

}    // namespace

/* ---------------------------------------------------------------------- */

void sandswim::register_styles(LAMMPS *lmp)
{
  for (const auto &style : fix_styles()) (*lmp->modify->fix_map)[style.name] = style.creator;
  for (const auto &style : compute_styles())
    (*lmp->modify->compute_map)[style.name] = style.creator;
  for (const auto &style : pair_styles()) (*lmp->force->pair_map)[style.name] = style.creator;
}

/* ---------------------------------------------------------------------- */

extern "C" int sandswim_register(void *lmp)
{
  if (!lmp) return 1;
  sandswim::register_styles(static_cast<LAMMPS *>(lmp));
  return 0;
}

/* ---------------------------------------------------------------------- */

extern "C" const char *sandswim_styles()
{
  static std::string list;
  if (list.empty()) {
    for (const auto &style : fix_styles()) {
      list += "fix ";
      list += style.name;
      list.push_back('\0');
    }
    for (const auto &style : compute_styles()) {
      list += "compute ";
      list += style.name;
      list.push_back('\0');
    }
    for (const auto &style : pair_styles()) {
      list += "pair ";
      list += style.name;
      list.push_back('\0');
    }
    list.push_back('\0');
  }
  return list.c_str();
}

/* ---------------------------------------------------------------------- */

extern "C" void lammpsplugin_init(void *lmp, void *handle, void *regfunc)
{
  auto register_plugin = reinterpret_cast<lammpsplugin_regfunc>(regfunc);
  // fix and compute creators take (lmp, narg, arg): v2; pair creators (lmp): v1
  auto add = [&](const char *kind, const char *info, const char *name, void *factory) {
    lammpsplugin_t plugin;
    plugin.version = static_cast<LAMMPS *>(lmp)->version;
    plugin.style = kind;
    plugin.name = name;
    plugin.info = info;
    plugin.author = "sandswim developers";
    if (strcmp(kind, "pair") == 0)
      plugin.creator.v1 = reinterpret_cast<lammpsplugin_factory1 *>(factory);
    else
      plugin.creator.v2 = reinterpret_cast<lammpsplugin_factory2 *>(factory);
    plugin.handle = handle;
    (*register_plugin)(&plugin, lmp);
  };
  for (const auto &style : fix_styles())
    add("fix", "sandswim fix style: swimmers in granular media", style.name,
        reinterpret_cast<void *>(style.creator));
  for (const auto &style : compute_styles())
    add("compute", "sandswim compute style: the packing field of granular media", style.name,
        reinterpret_cast<void *>(style.creator));
  for (const auto &style : pair_styles())
    add("pair", "sandswim pair style: frictionless 2d disks", style.name,
        reinterpret_cast<void *>(style.creator));
}
