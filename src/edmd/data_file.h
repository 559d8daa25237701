/* ----------------------------------------------------------------------
   sandswim - event-driven engine: LAMMPS data files (atom_style sphere)

   Reads the header (atoms, box), the Atoms section
   "atom-ID atom-type diameter density x y z [ix iy iz]" and an optional
   Velocities section "atom-ID vx vy vz [wx wy wz]"; other sections are
   skipped.  Errors name the file and the line.
------------------------------------------------------------------------- */

#ifndef SANDSWIM_EDMD_DATA_FILE_H
#define SANDSWIM_EDMD_DATA_FILE_H

#include <string>
#include <vector>

namespace sandswim {
namespace edmd {

  struct DataFile {
    double xlo = 0.0, xhi = 0.0, ylo = 0.0, yhi = 0.0, zlo = -0.5, zhi = 0.5;
    std::vector<long> id;
    std::vector<int> type;
    std::vector<double> diameter, density, x, y, vx, vy;
    std::vector<int> ix, iy;    // image flags (0 when the file has none)
    bool has_velocities = false;

    std::size_t size() const { return id.size(); }

    static DataFile read(const std::string &path);
    static DataFile parse(const std::string &text, const std::string &name);
    void write(const std::string &path, const std::string &title) const;
  };

}    // namespace edmd
}    // namespace sandswim

#endif
