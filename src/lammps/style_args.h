/* -*- c++ -*- ----------------------------------------------------------
   sandswim - swimmers in granular media
   the keyword arguments of a style command ("fix ID group STYLE ...
   keyword value ..."): the one home of the checks every style of ours makes
   on them, a keyword given twice and a value that must be a finite number,
   with messages that name the command, the keyword and the value, e.g.
     Fix swimmer: keyword dplus given twice (dplus 4 and dplus 5)
     Fix wall/lid: pressure 1e400 must be a finite number
   Used by fix swimmer, fix wall/lid, fix check/timestep/gran and compute
   packing/grid.
------------------------------------------------------------------------- */

#ifndef LMP_SANDSWIM_STYLE_ARGS_H
#define LMP_SANDSWIM_STYLE_ARGS_H

#include "error.h"
#include "lammps.h"
#include "utils.h"

#include <cmath>
#include <map>
#include <string>
#include <utility>

namespace sandswim {

class StyleArgs {
 public:
  // command: the style as messages name it, e.g. "Fix swimmer"
  StyleArgs(LAMMPS_NS::LAMMPS *lmp, const std::string &command) : lmp(lmp), command(command) {}

  /* ----------------------------------------------------------------------
     keyword key (spelled as given; name is its canonical name, the same
     unless key is an alias) with value once only: a second time, by either
     spelling, is an error naming both
  ------------------------------------------------------------------------- */

  void once(const std::string &key, const char *value) { once(key, key, value); }

  void once(const std::string &name, const std::string &key, const char *value)
  {
    const auto seen = given.find(name);
    if (seen != given.end()) {
      const std::string &first = seen->second.first;
      const std::string &first_value = seen->second.second;
      if (first == key)
        lmp->error->all(FLERR, "{}: keyword {} given twice ({} {} and {} {})", command, key, first,
                        first_value, key, value);
      const std::string &alias = first == name ? key : first;
      lmp->error->all(FLERR, "{}: keyword {} given twice ({} {} and {} {}; {} is an alias of {})",
                      command, name, first, first_value, key, value, alias, name);
    }
    given[name] = {key, value};
  }

  // 1 if keyword name (canonical) was given
  int has(const std::string &name) const { return given.count(name) ? 1 : 0; }

  /* ----------------------------------------------------------------------
     the value of keyword key as a finite number (utils::numeric: a
     non-number is LAMMPS' own error), or an error naming keyword and value
  ------------------------------------------------------------------------- */

  double finite(const std::string &key, const char *value) const
  {
    const double v = LAMMPS_NS::utils::numeric(FLERR, value, false, lmp);
    if (!std::isfinite(v))
      lmp->error->all(FLERR, "{}: {} {} must be a finite number", command, key, value);
    return v;
  }

  // as finite(), but a non-number is our error too: "{command}: KEY VALUE
  // must be a number"
  double number(const std::string &key, const char *value) const
  {
    if (!LAMMPS_NS::utils::is_double(value) && !LAMMPS_NS::utils::is_integer(value))
      lmp->error->all(FLERR, "{}: {} {} must be a number", command, key, value);
    return finite(key, value);
  }

 private:
  LAMMPS_NS::LAMMPS *lmp;
  std::string command;
  // canonical name -> the spelling and value it was given with
  std::map<std::string, std::pair<std::string, std::string>> given;
};

}    // namespace sandswim

#endif
