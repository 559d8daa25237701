/* ----------------------------------------------------------------------
   sandswim - the bed tool's info file, read once for every reader

   python -m sandswim.beds writes, next to each bed's data file FILE, an
   include file FILE.lmp of LAMMPS variables (sandswim.beds._write_info):
     # comments
     variable bed_lid_height equal 21.952362228611122
     variable bed_preset string medium
   '#' starts a comment anywhere on a line; blank lines are skipped.  A
   number is an "equal" variable (a finite double as strtod reads it), a
   word a "string" variable.  The EDMD scene (bed_info, scene.cpp) and
   Python (sandswim._model.read_bed_info) read it through parse_bed_info:
   a malformed line, a style other than equal or string, a value that is
   not a finite number and a name given twice are refused, the message
   naming the file, the line, the variable and the value.
   BED_INFO_SCENE_KEYS is the one map from the file's variables to the
   scene keys (= fix keywords) they supply.
------------------------------------------------------------------------- */

#ifndef SANDSWIM_MODEL_BED_INFO_H
#define SANDSWIM_MODEL_BED_INFO_H

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <istream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace sandswim {

// a bad info file; the message names file:line, the variable and the value
class BedInfoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct BedInfoVariable {
  std::string name;
  bool is_string = false;    // "string" style; else "equal" (a number)
  double number = 0.0;       // the value of an equal variable
  std::string text;          // the value as written
  int line = 0;              // its line in the file (1-based)
};

struct BedInfo {
  std::string path;                          // the file, as messages name it
  std::vector<BedInfoVariable> variables;    // in the file's order

  // the variable of that name, or nullptr
  const BedInfoVariable *find(const std::string &name) const
  {
    for (const BedInfoVariable &v : variables)
      if (v.name == name) return &v;
    return nullptr;
  }
  // the equal variables: name -> value
  std::map<std::string, double> numbers() const
  {
    std::map<std::string, double> out;
    for (const BedInfoVariable &v : variables)
      if (!v.is_string) out[v.name] = v.number;
    return out;
  }
  // the string variables: name -> value
  std::map<std::string, std::string> strings() const
  {
    std::map<std::string, std::string> out;
    for (const BedInfoVariable &v : variables)
      if (v.is_string) out[v.name] = v.text;
    return out;
  }
};

/* ----------------------------------------------------------------------
   the variables of the bed tool's file that supply a scene key (EDMD) and
   the fix keyword of the same name (LAMMPS); atom_id: the value is an
   atom ID (an integral number)
------------------------------------------------------------------------- */

struct BedInfoSceneKey {
  const char *variable;
  const char *scene_key;
  bool atom_id;
};

inline constexpr BedInfoSceneKey BED_INFO_SCENE_KEYS[] = {{"bed_lid_height", "lid_height", false},
                                                          {"bed_lid_density", "lid_density", false},
                                                          {"swimmer_anterior", "anterior", true},
                                                          {"swimmer_posterior", "posterior", true},
                                                          {"swimmer_dplus", "dplus", false}};

/* ----------------------------------------------------------------------
   the info file's text from in; path names the file in messages
------------------------------------------------------------------------- */

inline BedInfo parse_bed_info(std::istream &in, const std::string &path)
{
  BedInfo info;
  info.path = path;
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
      throw BedInfoError(where +
                         "expected 'variable NAME equal VALUE' or 'variable NAME "
                         "string VALUE', got '" +
                         line + "'");
    if (style != "equal" && style != "string")
      throw BedInfoError(where + "variable " + name + ": style '" + style +
                         "' is not equal or string");
    if (const BedInfoVariable *first = info.find(name))
      throw BedInfoError(where + "variable " + name + " given twice ('" + value + "' here, '" +
                         first->text + "' at line " + std::to_string(first->line) + ")");
    BedInfoVariable v;
    v.name = name;
    v.is_string = style == "string";
    v.text = value;
    v.line = lineno;
    if (!v.is_string) {
      const char *s = value.c_str();
      char *end = nullptr;
      errno = 0;
      v.number = std::strtod(s, &end);
      if (end == s || *end != '\0' || errno == ERANGE || !std::isfinite(v.number))
        throw BedInfoError(where + "variable " + name + " needs a number, got '" + value + "'");
    }
    info.variables.push_back(v);
  }
  if (in.bad()) throw BedInfoError(path + ": cannot read the bed info file (a folder?)");
  return info;
}

/* ----------------------------------------------------------------------
   the info file at path; a file that cannot be opened is a BedInfoError
   "cannot open bed info file 'PATH'"
------------------------------------------------------------------------- */

inline BedInfo read_bed_info(const std::string &path)
{
  std::ifstream in(path);
  if (!in) throw BedInfoError("cannot open bed info file '" + path + "'");
  return parse_bed_info(in, path);
}

}    // namespace sandswim

#endif
