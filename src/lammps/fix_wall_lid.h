/* -*- c++ -*- ----------------------------------------------------------
   sandswim - swimmers in granular media
   fix wall/lid: the paper's heavy, frictionless, horizontal top wall that
   moves only vertically and is integrated by velocity Verlet.
   See docs/fix_wall_lid.rst.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(wall/lid,FixWallLid);
// clang-format on
#else

#ifndef LMP_FIX_WALL_LID_H
#define LMP_FIX_WALL_LID_H

#include "fix.h"

namespace LAMMPS_NS {

class FixWallLid : public Fix {
 public:
  FixWallLid(class LAMMPS *, int, char **);
  ~FixWallLid() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void min_setup(int) override;
  void initial_integrate(int) override;
  void post_force(int) override;
  void min_post_force(int) override;
  void final_integrate() override;
  void reset_dt() override;
  double compute_scalar() override;
  double compute_vector(int) override;
  void write_restart(FILE *) override;
  void restart(char *) override;
  void *extract(const char *, int &) override;

  int vertical_axis() const { return axis; }
  double start_height();

  // layout of the global vector (0-based here, f_ID[n] = index + 1)
  enum Output {
    HEIGHT,
    VELOCITY,
    CONTACT_FORCE,
    PRESSURE,
    KINETIC,
    POTENTIAL,
    CONTACT_ENERGY,
    DISSIPATED,
    TOTAL_ENERGY,
    NCONTACT,
    MASS,
    APPLIED_FORCE,
    NOUTPUT
  };

 private:
  enum Mode { DYNAMIC, PRESSURE_MODE, FIXED };
  enum GravitySource { GRAVITY_AUTO, GRAVITY_VALUE, GRAVITY_FIX };

  int mode;
  int axis;              // vertical dimension: y in 2D, z in 3D
  double kn;             // lid-atom normal stiffness
  double restitution;    // lid-atom restitution (1 = elastic)
  double eta;            // dimensionless dashpot of that restitution
  double density;        // line density (2D) or area density (3D)
  double area;           // box width (2D) or box area (3D)
  double mass;           // density * area

  double height;      // lid position along the vertical axis
  double velocity;    // its vertical velocity
  int height_set;     // 1 once height is known (keyword, restart or first setup)
  int warned_far;     // the lid far above the bed was warned about (once per fix)

  double pressure;       // applied pressure (mode pressure)
  char *pressure_str;    // v_name of an equal-style variable, or nullptr
  int pressure_var;

  int gravity_source;
  double gravity_value;    // magnitude along -vertical (gravity G)
  char *gravity_id;        // fix gravity ID (gravity fix ID)
  double *gvec;            // that fix's acceleration vector

  double force_contact;        // force of the atoms on the lid, upward positive
  double force_applied;        // weight or pressure load, upward positive
  double drag;                 // damp keyword: drag rate on the lid (1/time), 0 = none
  double force_drag;           // -drag * mass * velocity
  double energy_contact;       // sum of kn delta^2 / 2 over lid contacts
  double energy_dissipated;    // cumulative work of the lid's dashpots
  double ncontact;

  double dtv, dtf;

  double applied_force();
  double external_potential() const;
  void lid_contacts(int accumulate);
  void check_atoms_below();
  void check_gravity_direction();
  void check_other_lids();
  void check_timestep();
  template <class V> void visit_restart(V &&);
};

}    // namespace LAMMPS_NS

#endif
#endif
