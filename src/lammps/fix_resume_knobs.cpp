/* ----------------------------------------------------------------------
   sandswim - swimmers in granular media
   fix resume/knobs (fix_resume_knobs.h): the knobs a restart was written
   with, refused on a resume where they differ.
   Restart data: "sandswim resume/knobs 1\n" then one "NAME VALUE\n" a knob.
------------------------------------------------------------------------- */

#include "fix_resume_knobs.h"

#include "comm.h"
#include "error.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <sstream>

using namespace LAMMPS_NS;

namespace {

const char *const HEADER = "sandswim resume/knobs 1";

bool as_number(const std::string &s, double &v)
{
  if (s.empty()) return false;
  char *end = nullptr;
  errno = 0;
  v = std::strtod(s.c_str(), &end);
  return end && *end == '\0' && errno == 0 && std::isfinite(v);
}

bool same(const std::string &a, const std::string &b)
{
  double x, y;
  if (as_number(a, x) && as_number(b, y)) return x == y || std::fabs(x - y) <= 1e-12 * std::fabs(x);
  return a == b;
}

}    // namespace

/* ---------------------------------------------------------------------- */

FixResumeKnobs::FixResumeKnobs(LAMMPS *lmp, int narg, char **arg) : Fix(lmp, narg, arg)
{
  if (narg < 5 || (narg - 3) % 2 != 0)
    error->all(FLERR, "Illegal fix resume/knobs command: it needs NAME VALUE pairs, got {} "
               "word(s) after the style", narg - 3);
  for (int i = 3; i < narg; i += 2) {
    const std::string name = arg[i], value = arg[i + 1];
    if (name.find_first_of(" \t\n") != std::string::npos ||
        value.find_first_of(" \t\n") != std::string::npos || value.empty())
      error->all(FLERR, "Fix resume/knobs {}: knob '{}' value '{}': one word each", id, name,
                 value);
    knobs.emplace_back(name, value);
  }
  restart_global = 1;
}

/* ---------------------------------------------------------------------- */

void FixResumeKnobs::write_restart(FILE *fp)
{
  std::string text = std::string(HEADER) + "\n";
  for (const auto &kv : knobs) text += kv.first + " " + kv.second + "\n";
  if (comm->me == 0) {
    const int size = static_cast<int>(text.size() + 1);
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(text.c_str(), 1, text.size() + 1, fp);
  }
}

/* ----------------------------------------------------------------------
   the restart's knobs against this run's: the first that differs is an error
------------------------------------------------------------------------- */

void FixResumeKnobs::restart(char *buf)
{
  std::istringstream in(buf);
  std::string line;
  if (!std::getline(in, line) || line != HEADER)
    error->all(FLERR, "Fix resume/knobs {}: the restart file's knobs are not a resume/knobs "
               "record (a corrupted or foreign restart file)", id);
  std::string name, value;
  while (in >> name >> value)
    for (const auto &kv : knobs)
      if (kv.first == name && !same(kv.second, value))
        error->all(FLERR,
                   "-var {0}: the restart file was written with {0} {1}, this run has {0} {2}: "
                   "the resumed run would continue with other physics; resume with -var {0} {1} "
                   "(the killed run's knobs), or start a new run",
                   name, value, kv.second);
  if (comm->me == 0) utils::logmesg(lmp, "fix resume/knobs {}: the restart's knobs agree\n", id);
}
