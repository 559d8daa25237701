/* ----------------------------------------------------------------------
   sandswim - the paper's numbers, one home for both engines, the LAMMPS
   styles and the Python package (through sandswim._model).
   Shimada, Kadau, Shinbrot and Herrmann, "Swimming in granular media",
   the text around Eq. (1) and the description of the bulk case.
------------------------------------------------------------------------- */

#ifndef SANDSWIM_MODEL_PAPER_H
#define SANDSWIM_MODEL_PAPER_H

namespace sandswim {

struct PaperDefaults {
  static constexpr double DIAMETER_RATIO = 2.0;         // D+/D- = 2
  static constexpr double LENGTH_RATIO = 2.0;           // L0+/L0- = 2
  static constexpr double LMINUS_PER_DMINUS = 2.5;      // L0- = 2.5 D-
  static constexpr double BOND_K = 1.0e4;               // K ~ 1e4
  static constexpr double SWIMMER_DENSITY = 0.68;       // rho_swimmer
  static constexpr double SAND_DENSITY = 1.0;           // rho_sand
  static constexpr double SAND_RESTITUTION = 0.7;       // epsilon_sand
  static constexpr double SWIMMER_RESTITUTION = 1.0;    // swimmer-sand collisions elastic
  static constexpr double TC = 1.0e-3;                  // TC model window t_c
  static constexpr double LID_LINE_DENSITY = 100.0;     // rho_wall, mass per unit width
  static constexpr double GRAIN_DIAMETER = 1.0;         // mean; uniform on 1 +- 0.15
  static constexpr double GRAIN_POLYDISPERSITY = 0.15;
  static constexpr double GRAVITY = 1.0;
  static constexpr double NO_SLIP_VELOCITY_PER_F = 1.25;    // V = dx/4T = (L0+ - L0-)/4T = 1.25 F
};

}    // namespace sandswim

#endif
