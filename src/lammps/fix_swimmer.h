/* -*- c++ -*- ----------------------------------------------------------
   sandswim - swimmers in granular media
   fix swimmer: the Pushme-Pullyou swimmer of Shimada, Kadau, Shinbrot
   and Herrmann, "Swimming in granular media" (Eq. 1), with its bond and
   its contacts with the bed owned by the fix and exact work accounting.
   See docs/fix_swimmer.rst.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(swimmer,FixSwimmer);
// clang-format on
#else

#ifndef LMP_FIX_SWIMMER_H
#define LMP_FIX_SWIMMER_H

#include "fix.h"

namespace sandswim {
class Stroke;
struct StrokeParams;
enum class SwimmerMass;
class StrokeLedger;
class StrokeFileWriter;
}    // namespace sandswim

namespace LAMMPS_NS {

class FixSwimmer : public Fix {
 public:
  static constexpr int NDISK = 2;    // 0 = anterior, 1 = posterior

  // one disk as every rank sees it after pre_force (read by other swimmers)
  struct DiskState {
    double x[3];           // position (wrapped as the owner holds it)
    double v[3];           // velocity at the time of the force evaluation
    double radius;         // R(t)
    double radius_rate;    // dR/dt
    double mass;
  };

  FixSwimmer(class LAMMPS *, int, char **);
  ~FixSwimmer() override;
  int setmask() override;
  void init() override;
  void setup_pre_force(int) override;
  void setup(int) override;
  void pre_force(int) override;
  void post_force(int) override;
  void end_of_step() override;
  void reset_dt() override;
  double compute_scalar() override;
  double compute_vector(int) override;
  void write_restart(FILE *) override;
  void restart(char *) override;
  void *extract(const char *, int &) override;
  double memory_usage() override;

  // per atom: the half-step velocities of the step a restart file is written
  // at, so that a resumed run's setup sees what the single run saw
  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;

  const DiskState &disk_state(int d) const { return disk[d]; }
  double contact_kn() const { return kn; }
  double contact_eta() const { return eta; }

 private:
  sandswim::Stroke *stroke;
  sandswim::StrokeLedger *ledger;             // direction, origin, work per phase, records
  sandswim::StrokeFileWriter *stroke_file;    // rank 0, with the strokes keyword
  double dplus, period;
  double dminus_set, lminus_set, lplus_set, deflate;    // NaN = the paper's proportion
  double bond_k, density, kn, restitution, eta;
  sandswim::SwimmerMass mass_rule;    // area or fixed
  double start_time;                  // simulation time at which the stroke clock is zero (keyword)
  int start_set;                      // 1 if the start keyword was given
  // stroke clock = clock_base + (step - step_base) * dt_base, rebased when dt changes
  int clock_set;
  double clock_base, dt_base;
  bigint step_base;
  double clock_origin;    // simulation time at stroke-clock zero: time = clock_origin + clock
  tagint tags[NDISK];     // atom IDs of the anterior and posterior disk
  tagint anterior_tag;    // from the anterior keyword, 0 if not given
  tagint posterior_tag;   // from the posterior keyword, 0 if not given
  char *filename;
  int restored;    // 1 if restart() restored this fix's state

  // an exact resume (fix_swimmer_resume.cpp): per atom v(n-1/2), v(n) and a
  // valid flag, captured at the steps a restart file may be written at
  static constexpr int NRESUME = 7;
  double **resume_state;
  int resume_capture;     // 1 if this fix captures (the first swimmer fix)
  bigint capture_step;    // the step of the last capture, -1 if none
  int resume_pending;     // 1 from restart() to the next setup
  int resume_swapped;     // 1 while v holds v(n-1/2) during a setup

  // disk state shared by all ranks, and the local index on the owner (-1 elsewhere)
  DiskState disk[NDISK];
  int ilocal[NDISK];

  // other swimmers in this bed, their disks handled through their shared state
  int nother;
  FixSwimmer **other;
  int *other_law_mine;    // 1 if this fix's contact law governs the disk-disk contacts
  int skipbits;           // group bits of every swimmer: never treated as grains
  int exclusion_added;

  // grains that may touch each disk before the next rebuild of this list
  int *candidates[NDISK];
  int ncandidate[NDISK], maxcandidate[NDISK];
  double candidate_radius[NDISK];    // disk radius at the last rebuild
  bigint candidates_step;            // -1: rebuild at the next evaluation
  int candidates_nlocal;
  double ncandidate_builds;    // how often the lists were built (extract)
  double time_spent;           // wall time in this fix's per-step methods (extract)
  double extracted;            // the value extract() returns for an output name

  // the swimmer's shape now and its evaluation time
  double clock_now, clock_prev;
  double l0_now, l0_prev, diam_now[NDISK], radius_prev[NDISK];
  int phase_now;
  long stroke_now;
  double mass_change_step;    // 0.5 dm v^2 of this step (owner part before the reduction)

  // forces and accounting at the current and previous evaluation
  double fdisk[NDISK][3], fdisk_prev[NDISK][3];    // force each disk exerts on the bed
  double fnsum[NDISK], fnsum_prev[NDISK];          // sum of normal force magnitudes
  double xprev[NDISK][3];
  double dxstep[NDISK][3];    // minimum-image displacement of each disk over the step
  double tension, tension_prev, length;
  double energy_contact, energy_bond;
  int ncontact;
  double vend[NDISK][3], power[NDISK];    // end-of-step velocity and instantaneous power

  // cumulative accounting (stored in restart files; the strokes' is in the ledger)
  int unwrap_set;
  double xunwrap[NDISK][3];
  double work_translate[NDISK], work_inflate[NDISK];
  double work_bond_actuate;
  double work_actuator;    // since the first run, before the clock start included
  double energy_mass;
  double grain_mass_min;       // lightest grain (init), 0 if there is none
  double restart_params[6];    // the stroke parameters a restart file was written with

  void parse_args(int, char **);
  const sandswim::StrokeParams &params() const;
  double simulation_time() const;
  double clock_at(bigint) const;
  void set_shape(double, int);
  void find_local();
  void share_state();
  void build_candidates();
  void compute_forces(int);
  void account_step();
  void remember_step();
  void start_origin();
  void close_stroke(double);
  void midpoint(double *) const;
  void check_timestep();
  void check_contact_timestep();
  void check_start_shape(const double *);
  void check_start_overlaps();
  void check_start_bond();
  void check_lid_gap();
  void check_disk_count();    // the group holds exactly the two disks
  int displacement_bounded() const;
  void open_file();
  void add_exclusion();
  void remove_exclusion();
  template <class V> void visit_restart(V &&);
  void capture_half_step();
  void capture_full_step();
  void swap_in_half_step();
  void swap_back_full_step();
};

}    // namespace LAMMPS_NS

#endif
#endif
