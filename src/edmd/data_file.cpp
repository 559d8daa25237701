/* ----------------------------------------------------------------------
   sandswim - event-driven engine: LAMMPS data file reader and writer
------------------------------------------------------------------------- */

#include "data_file.h"

#include "scene.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include <sys/stat.h>

namespace sandswim {
namespace edmd {

  namespace {

    // the section names LAMMPS data files use; any of them ends the one before
    const char *const SECTIONS[] = {
        "Atoms",           "Velocities",     "Masses",        "Bonds",       "Angles",
        "Dihedrals",       "Impropers",      "Ellipsoids",    "Lines",       "Triangles",
        "Bodies",          "Pair Coeffs",    "PairIJ Coeffs", "Bond Coeffs", "Angle Coeffs",
        "Dihedral Coeffs", "Improper Coeffs"};

    std::string strip(const std::string &s)
    {
      const auto hash = s.find('#');
      std::string t = hash == std::string::npos ? s : s.substr(0, hash);
      const auto a = t.find_first_not_of(" \t\r");
      if (a == std::string::npos) return {};
      const auto b = t.find_last_not_of(" \t\r");
      return t.substr(a, b - a + 1);
    }

    std::vector<std::string> split(const std::string &s)
    {
      std::istringstream in(s);
      std::vector<std::string> w;
      std::string x;
      while (in >> x) w.push_back(x);
      return w;
    }

    bool section_name(const std::string &s)
    {
      for (const char *name : SECTIONS)
        if (s == name) return true;
      return false;
    }

  }    // namespace

  /* ---------------------------------------------------------------------- */

  DataFile DataFile::read(const std::string &path)
  {
    struct stat st;
    if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
      throw InputError("data file '" + path + "' is a folder, not a file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError("cannot open data file '" + path + "'");
    std::stringstream buf;
    buf << in.rdbuf();
    const std::string text = buf.str();
    if (text.empty()) throw InputError("data file '" + path + "' is empty");
    const auto nul = text.find('\0');
    if (nul != std::string::npos)
      throw InputError("data file '" + path + "' is not a text file (a NUL byte at offset " +
                       std::to_string(nul) + ")");
    return parse(text, path);
  }

  /* ----------------------------------------------------------------------
   header, then sections; every number is checked
------------------------------------------------------------------------- */

  DataFile DataFile::parse(const std::string &text, const std::string &name)
  {
    DataFile d;
    std::vector<std::string> lines;
    {
      std::istringstream in(text);
      std::string line;
      while (std::getline(in, line)) lines.push_back(line);
    }
    auto fail = [&](std::size_t i, const std::string &why) -> InputError {
      return InputError(name + ":" + std::to_string(i + 1) + ": " + why);
    };
    auto num = [&](std::size_t i, const std::string &w) {
      const char *s = w.c_str();
      char *end = nullptr;
      errno = 0;
      const double v = std::strtod(s, &end);
      if (end == s || *end != '\0' || !std::isfinite(v))
        throw fail(i, "expected a number, got '" + w + "'");
      return v;
    };
    auto inum = [&](std::size_t i, const std::string &w) {
      const char *s = w.c_str();
      char *end = nullptr;
      errno = 0;
      const long v = std::strtol(s, &end, 10);
      if (end == s || *end != '\0' || errno == ERANGE)
        throw fail(i, "expected an integer, got '" + w + "'");
      return v;
    };

    long natoms = -1;
    bool have_x = false, have_y = false;
    std::size_t i = 1;    // line 1 is the title
    // header
    for (; i < lines.size(); ++i) {
      const std::string s = strip(lines[i]);
      if (s.empty()) continue;
      if (section_name(s)) break;
      const auto w = split(s);
      if (w.size() == 2 && w[1] == "atoms")
        natoms = inum(i, w[0]);
      else if (w.size() == 3 && w[1] == "atom" && w[2] == "types")
        (void) inum(i, w[0]);
      else if (w.size() == 4 && w[2] == "xlo" && w[3] == "xhi") {
        d.xlo = num(i, w[0]);
        d.xhi = num(i, w[1]);
        have_x = true;
      } else if (w.size() == 4 && w[2] == "ylo" && w[3] == "yhi") {
        d.ylo = num(i, w[0]);
        d.yhi = num(i, w[1]);
        have_y = true;
      } else if (w.size() == 4 && w[2] == "zlo" && w[3] == "zhi") {
        d.zlo = num(i, w[0]);
        d.zhi = num(i, w[1]);
      } else if (w.size() == 6 && w[3] == "xy") {
        if (num(i, w[0]) != 0.0 || num(i, w[1]) != 0.0 || num(i, w[2]) != 0.0)
          throw fail(i, "a triclinic box is not supported (tilt factors must be 0)");
      } else if (w.size() >= 2 &&
                 (w.back() == "types" || w.back() == "bonds" || w.back() == "angles" ||
                  w.back() == "dihedrals" || w.back() == "impropers" || w.back() == "ellipsoids" ||
                  w.back() == "lines" || w.back() == "triangles" || w.back() == "bodies" ||
                  w.back() == "atoms" || w.back() == "type")) {
        // counts we do not need
      } else
        throw fail(i, "not a LAMMPS data file header line: '" + s + "'");
    }
    if (natoms < 0) throw InputError(name + ": the header has no 'N atoms' line");
    if (!have_x || !have_y) throw InputError(name + ": the header needs 'xlo xhi' and 'ylo yhi'");
    if (!(d.xhi > d.xlo)) throw InputError(name + ": xhi must exceed xlo");
    if (!(d.yhi > d.ylo)) throw InputError(name + ": yhi must exceed ylo");

    std::map<long, std::size_t> index;
    bool have_atoms = false;
    while (i < lines.size()) {
      const std::string title = strip(lines[i]);
      if (title.empty()) {
        ++i;
        continue;
      }
      if (!section_name(title)) throw fail(i, "expected a section name, got '" + title + "'");
      const std::size_t title_line = i;
      ++i;
      // body: after one blank line, until the next section name
      std::vector<std::size_t> body;
      for (; i < lines.size(); ++i) {
        const std::string s = strip(lines[i]);
        if (s.empty()) continue;
        if (section_name(s)) break;
        body.push_back(i);
      }
      if (title == "Atoms") {
        // an "Atoms # style" comment must say sphere if it says anything
        const auto hash = lines[title_line].find('#');
        if (hash != std::string::npos) {
          const auto w = split(lines[title_line].substr(hash + 1));
          if (!w.empty() && w[0] != "sphere")
            throw fail(title_line, "atom style '" + w[0] + "' is not supported, need sphere");
        }
        if (static_cast<long>(body.size()) != natoms)
          throw fail(title_line,
                     "the header says " + std::to_string(natoms) +
                         " atoms but the Atoms section has " + std::to_string(body.size()) +
                         " lines");
        for (std::size_t k : body) {
          const auto w = split(strip(lines[k]));
          if (w.size() != 7 && w.size() != 10)
            throw fail(k,
                       "an atom_style sphere line is 'id type diameter density x y z [ix iy iz]', "
                       "got " +
                           std::to_string(w.size()) + " words");
          const long aid = inum(k, w[0]);
          if (index.count(aid)) throw fail(k, "atom ID " + w[0] + " appears twice");
          index[aid] = d.id.size();
          d.id.push_back(aid);
          d.type.push_back(static_cast<int>(inum(k, w[1])));
          const double dia = num(k, w[2]);
          if (!(dia > 0.0))
            throw fail(
                k, "atom " + w[0] + " has diameter " + w[2] + "; point particles are not disks");
          const double rho = num(k, w[3]);
          if (!(rho > 0.0))
            throw fail(k, "atom " + w[0] + " has density " + w[3] + ", must be positive");
          d.diameter.push_back(dia);
          d.density.push_back(rho);
          double xx = num(k, w[4]);
          double yy = num(k, w[5]);
          int imx = 0, imy = 0;
          if (w.size() == 10) {
            imx = static_cast<int>(inum(k, w[7]));
            imy = static_cast<int>(inum(k, w[8]));
            (void) inum(k, w[9]);
          }
          d.ix.push_back(imx);
          d.iy.push_back(imy);
          (void) num(k, w[6]);
          d.x.push_back(xx);
          d.y.push_back(yy);
        }
        d.vx.assign(d.id.size(), 0.0);
        d.vy.assign(d.id.size(), 0.0);
        have_atoms = true;
      } else if (title == "Velocities") {
        if (!have_atoms) throw fail(title_line, "Velocities must come after Atoms");
        // as LAMMPS' read_data: one line per atom (a file cut inside the
        // section would otherwise leave the missing atoms at rest)
        if (static_cast<long>(body.size()) != natoms)
          throw fail(title_line,
                     "the header says " + std::to_string(natoms) +
                         " atoms but the Velocities section has " + std::to_string(body.size()) +
                         " lines");
        std::vector<char> seen(d.id.size(), 0);
        for (std::size_t k : body) {
          const auto w = split(strip(lines[k]));
          if (w.size() != 4 && w.size() != 7)
            throw fail(k,
                       "a Velocities line is 'id vx vy vz [wx wy wz]', got " +
                           std::to_string(w.size()) + " words");
          const long aid = inum(k, w[0]);
          const auto it = index.find(aid);
          if (it == index.end())
            throw fail(k, "Velocities names atom ID " + w[0] + " not in Atoms");
          if (seen[it->second]++) throw fail(k, "Velocities names atom ID " + w[0] + " twice");
          d.vx[it->second] = num(k, w[1]);
          d.vy[it->second] = num(k, w[2]);
          (void) num(k, w[3]);
        }
        d.has_velocities = true;
      }
      // other sections: skipped
    }
    if (!have_atoms) throw InputError(name + ": no Atoms section");
    return d;
  }

  /* ---------------------------------------------------------------------- */

  void DataFile::write(const std::string &path, const std::string &title) const
  {
    std::FILE *fp = std::fopen(path.c_str(), "w");
    if (!fp) throw InputError("cannot write data file '" + path + "'");
    int ntypes = 1;
    for (int t : type) ntypes = t > ntypes ? t : ntypes;
    std::fprintf(fp, "%s\n\n%zu atoms\n%d atom types\n\n", title.c_str(), size(), ntypes);
    std::fprintf(fp, "%.17g %.17g xlo xhi\n%.17g %.17g ylo yhi\n%.17g %.17g zlo zhi\n\n", xlo, xhi,
                 ylo, yhi, zlo, zhi);
    std::fprintf(fp, "Atoms # sphere\n\n");
    for (std::size_t i = 0; i < size(); ++i)
      std::fprintf(fp, "%ld %d %.17g %.17g %.17g %.17g 0 %d %d 0\n", id[i], type[i], diameter[i],
                   density[i], x[i], y[i], i < ix.size() ? ix[i] : 0, i < iy.size() ? iy[i] : 0);
    std::fprintf(fp, "\nVelocities\n\n");
    for (std::size_t i = 0; i < size(); ++i)
      std::fprintf(fp, "%ld %.17g %.17g 0 0 0 0\n", id[i], vx[i], vy[i]);
    std::fclose(fp);
  }

}    // namespace edmd
}    // namespace sandswim
