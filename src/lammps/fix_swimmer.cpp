/* ----------------------------------------------------------------------
   sandswim - swimmers in granular media
   fix swimmer: see fix_swimmer.h and docs/fix_swimmer.rst

   This file: the fix's life and its step (construction, the stroke clock,
   the shape, the shared disk state, the work accounting and the strokes),
   and its outputs.  The keywords and every check of the input are in
   fix_swimmer_checks.cpp, the contacts with the bed, the bond and the
   virial in fix_swimmer_contacts.cpp, the restart file's fields and the
   exact resume of a damped bed in fix_swimmer_resume.cpp.

   Per step (velocity Verlet):
     pre_force   set D_A, D_P and the masses for t(n+1); share the disks'
                 positions and velocities with every rank (MPI_Allreduce 1)
     post_force  disk-grain contacts against every local finite-size atom
                 that can reach a disk (candidate lists, rebuilt on every
                 reneighboring and as a disk grows; see build_candidates),
                 reactions and accounting summed (MPI_Allreduce 2), the bond,
                 disk-disk contacts with other swimmers, the step's work
     end_of_step full-step disk velocities for the power output (MPI_Allreduce 3)
   The step's work is time-centred: 0.5 (F(n) + F(n+1)) . dx and
   0.5 (Fn(n) + Fn(n+1)) dR, so the energy balance closes like dt^2.
------------------------------------------------------------------------- */

#include "fix_swimmer.h"

#include "contact.h"
#include "ledger.h"
#include "outputs.h"
#include "stroke.h"
#include "stroke_file.h"
#include "swimmer_geometry.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "group.h"
#include "memory.h"
#include "neighbor.h"
#include "update.h"

#include <cmath>
#include <cstring>
#include <string>
#include <utility>

using namespace LAMMPS_NS;
using namespace FixConst;
using sandswim::dot3;
using sandswim::MinimumImage;
using sandswim::StrokeParams;
using sandswim::SwimmerMass;

/* ---------------------------------------------------------------------- */

FixSwimmer::FixSwimmer(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), stroke(nullptr), ledger(nullptr), stroke_file(nullptr), filename(nullptr),
    resume_state(nullptr), other(nullptr), other_law_mine(nullptr)
{
  if (!atom->radius_flag || !atom->rmass_flag)
    error->all(FLERR, "Fix swimmer requires atom_style sphere (per-atom radius and rmass)");
  if (!atom->tag_enable) error->all(FLERR, "Fix swimmer requires atom IDs");
  if (domain->triclinic) error->all(FLERR, "Fix swimmer requires an orthogonal simulation box");

  scalar_flag = 1;
  extscalar = 1;
  vector_flag = 1;
  size_vector = sandswim::NSWIMMER_OUTPUT;
  extvector = 0;
  global_freq = 1;
  restart_global = 1;
  time_depend = 1;
  energy_global_flag = 1;
  virial_global_flag = 1;
  virial_peratom_flag = 1;
  thermo_virial = 1;
  nevery = 1;

  parse_args(narg, arg);

  // the stroke: StrokeParams::derive is the one derivation of D-, L0-, L0+
  StrokeParams::Overrides overrides;
  overrides.dminus = dminus_set;
  overrides.lminus = lminus_set;
  overrides.lplus = lplus_set;
  overrides.deflate = deflate;
  const StrokeParams p = StrokeParams::derive(dplus, period, overrides);
  const std::string why = p.problem();
  if (!why.empty()) error->all(FLERR, "Fix swimmer: {}", why);
  stroke = new sandswim::Stroke(p);
  ledger = new sandswim::StrokeLedger;
  eta = sandswim::hooke_eta_for_restitution(restitution);

  // the two disks: exactly two atoms, both of finite size
  check_disk_count();

  const int nlocal = atom->nlocal;
  tagint tmin = MAXTAGINT, tmax = 0;
  for (int i = 0; i < nlocal; i++)
    if (atom->mask[i] & groupbit) {
      tmin = MIN(tmin, atom->tag[i]);
      tmax = MAX(tmax, atom->tag[i]);
    }
  tagint tmin_all, tmax_all;
  MPI_Allreduce(&tmin, &tmin_all, 1, MPI_LMP_TAGINT, MPI_MIN, world);
  MPI_Allreduce(&tmax, &tmax_all, 1, MPI_LMP_TAGINT, MPI_MAX, world);
  tags[0] = tmin_all;
  tags[1] = tmax_all;

  // positions and radii of both, on every rank
  double local[2 * 4] = {0.0}, all[2 * 4];
  find_local();
  for (int d = 0; d < NDISK; d++)
    if (ilocal[d] >= 0) {
      for (int k = 0; k < 3; k++) local[4 * d + k] = atom->x[ilocal[d]][k];
      local[4 * d + 3] = atom->radius[ilocal[d]];
    }
  MPI_Allreduce(local, all, 8, MPI_DOUBLE, MPI_SUM, world);
  for (int d = 0; d < NDISK; d++)
    if (!(all[4 * d + 3] > 0.0))
      error->all(FLERR,
                 "Fix swimmer: atom {} in group {} is a point particle (radius {}); "
                 "the disks need a positive diameter",
                 tags[d], group->names[igroup], all[4 * d + 3]);

  // posterior (optional, a check): the group's other atom, never the anterior
  if (posterior_tag != 0) {
    if (posterior_tag == anterior_tag)
      error->all(FLERR, "Fix swimmer: anterior and posterior must be different atoms, both are {}",
                 posterior_tag);
    if (posterior_tag != tags[0] && posterior_tag != tags[1])
      error->all(FLERR, "Fix swimmer: posterior {} is not an atom of group {} (atoms {} and {})",
                 posterior_tag, group->names[igroup], tags[0], tags[1]);
    if (anterior_tag == 0) anterior_tag = posterior_tag == tags[0] ? tags[1] : tags[0];
  }
  // anterior: the keyword, else the disk further along +x (then +y, +z)
  if (anterior_tag != 0) {
    if (anterior_tag != tags[0] && anterior_tag != tags[1])
      error->all(FLERR, "Fix swimmer: anterior {} is not an atom of group {} (atoms {} and {})",
                 anterior_tag, group->names[igroup], tags[0], tags[1]);
    if (anterior_tag == tags[1]) std::swap(tags[0], tags[1]);
  } else {
    double del[3] = {all[4] - all[0], all[5] - all[1], all[6] - all[2]};
    MinimumImage(domain).apply(del);
    int ahead = 0;    // 1 if the higher ID is ahead
    int k = 0;
    while (k < 3 && del[k] == 0.0) k++;
    if (k == 3)
      error->all(FLERR, "Fix swimmer: disks {} and {} are at the same position", tags[0], tags[1]);
    ahead = del[k] > 0.0 ? 1 : 0;
    if (ahead) std::swap(tags[0], tags[1]);
  }
  find_local();

  // the per-stroke file is opened at the first init(): only then is it known
  // whether restart() restored the state (a continued run resumes it)
  restored = 0;

  // per-atom values for an exact resume, carried with the atoms
  restart_peratom = 1;
  create_attribute = 1;
  resume_capture = 1;
  capture_step = -1;
  resume_pending = resume_swapped = 0;
  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  for (int i = 0; i < atom->nlocal; i++) set_arrays(i);

  // state
  nother = 0;
  skipbits = groupbit;
  candidates_step = -1;
  candidates_nlocal = -1;
  ncandidate_builds = 0;
  time_spent = 0.0;
  extracted = 0.0;
  for (int d = 0; d < NDISK; d++) {
    candidates[d] = nullptr;
    ncandidate[d] = maxcandidate[d] = 0;
    candidate_radius[d] = 0.0;
  }
  exclusion_added = 0;
  clock_now = clock_prev = 0.0;
  clock_set = 0;
  clock_base = 0.0;
  clock_origin = 0.0;
  step_base = 0;
  dt_base = 0.0;
  l0_now = l0_prev = p.lminus;
  phase_now = 0;
  stroke_now = 0;
  mass_change_step = 0.0;
  tension = tension_prev = length = 0.0;
  energy_contact = energy_bond = 0.0;
  ncontact = 0;
  unwrap_set = 0;
  work_bond_actuate = work_actuator = energy_mass = 0.0;
  grain_mass_min = 0.0;
  for (double &c : restart_params) c = 0.0;
  const int dim = domain->dimension;
  for (int d = 0; d < NDISK; d++) {
    diam_now[d] = d == 0 ? p.dminus : p.dplus;
    radius_prev[d] = 0.5 * diam_now[d];
    fnsum[d] = fnsum_prev[d] = 0.0;
    power[d] = 0.0;
    work_translate[d] = work_inflate[d] = 0.0;
    for (int k = 0; k < 3; k++) {
      fdisk[d][k] = fdisk_prev[d][k] = xprev[d][k] = dxstep[d][k] = 0.0;
      vend[d][k] = xunwrap[d][k] = 0.0;
      disk[d].x[k] = all[4 * (tags[d] == tmin_all ? 0 : 1) + k];
      disk[d].v[k] = 0.0;
    }
    disk[d].radius = 0.5 * diam_now[d];
    disk[d].radius_rate = 0.0;
    disk[d].mass = sandswim::swimmer_disk_mass(SwimmerMass::FIXED, density, p, d, diam_now[d], dim);
  }
}

/* ---------------------------------------------------------------------- */

FixSwimmer::~FixSwimmer()
{
  if (atom) {
    atom->delete_callback(id, Atom::GROW);
    atom->delete_callback(id, Atom::RESTART);
  }
  memory->destroy(resume_state);
  remove_exclusion();
  delete stroke;
  delete ledger;
  delete stroke_file;
  delete[] filename;
  delete[] other;
  delete[] other_law_mine;
  for (auto &c : candidates) memory->destroy(c);
}

/* ---------------------------------------------------------------------- */

const StrokeParams &FixSwimmer::params() const
{
  return stroke->params();
}

/* ---------------------------------------------------------------------- */

int FixSwimmer::setmask()
{
  int mask = 0;
  mask |= PRE_FORCE;
  mask |= POST_FORCE;
  mask |= END_OF_STEP;
  return mask;
}

/* ----------------------------------------------------------------------
   open the per-stroke file (rank 0): a fresh run writes it anew with its
   header; a run continued from a restart resumes it (StrokeFileWriter::
   resume: a torn last line and the rows of strokes after the restart point
   are cut, then "# restart after stroke K"), or writes the header if there
   is no such file yet
------------------------------------------------------------------------- */

void FixSwimmer::open_file()
{
  stroke_file = new sandswim::StrokeFileWriter;
  const std::string why = restored
      ? stroke_file->resume(filename, "lammps", params(), ledger->completed())
      : stroke_file->open(filename, "lammps", params());
  if (!why.empty()) error->one(FLERR, "Fix swimmer: {}", why);
}

/* ----------------------------------------------------------------------
   simulation time, exact across changes of the timestep (update->atime)
------------------------------------------------------------------------- */

double FixSwimmer::simulation_time() const
{
  return update->atime + static_cast<double>(update->ntimestep - update->atimestep) * update->dt;
}

/* ----------------------------------------------------------------------
   stroke clock at a timestep of the current base
------------------------------------------------------------------------- */

double FixSwimmer::clock_at(bigint step) const
{
  return clock_base + static_cast<double>(step - step_base) * dt_base;
}

/* ----------------------------------------------------------------------
   local indices of the two disks on their owner, -1 on every other rank
------------------------------------------------------------------------- */

void FixSwimmer::find_local()
{
  ilocal[0] = ilocal[1] = -1;
  const int nlocal = atom->nlocal;
  const int *mask = atom->mask;
  const tagint *tag = atom->tag;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    if (tag[i] == tags[0])
      ilocal[0] = i;
    else if (tag[i] == tags[1])
      ilocal[1] = i;
  }
}

/* ----------------------------------------------------------------------
   shape at stroke-clock time t: radii, rates and masses of both disks;
   the owner writes them into the atom (keeping the velocity) and, during a
   run, tallies the kinetic-energy change 0.5 dm v^2
------------------------------------------------------------------------- */

void FixSwimmer::set_shape(double t, int setup_flag)
{
  const sandswim::StrokeState s = stroke->at(t < 0.0 ? 0.0 : t);
  const int running = t >= 0.0;
  clock_now = t;
  l0_now = s.l0;
  phase_now = running ? s.phase : -1;
  stroke_now = running ? s.stroke : 0;
  diam_now[0] = s.da;
  diam_now[1] = s.dp;
  const double rate[NDISK] = {running ? s.da_rate : 0.0, running ? s.dp_rate : 0.0};
  const int dim = domain->dimension;
  const SwimmerMass rule = mass_rule;

  double *radius = atom->radius;
  double *rmass = atom->rmass;
  double **v = atom->v;
  for (int d = 0; d < NDISK; d++) {
    disk[d].radius = 0.5 * diam_now[d];
    disk[d].radius_rate = 0.5 * rate[d];
    disk[d].mass = sandswim::swimmer_disk_mass(rule, density, params(), d, diam_now[d], dim);
    const int i = ilocal[d];
    if (i < 0) continue;
    if (!setup_flag) mass_change_step += 0.5 * (disk[d].mass - rmass[i]) * dot3(v[i], v[i]);
    radius[i] = disk[d].radius;
    rmass[i] = disk[d].mass;
  }
}

/* ----------------------------------------------------------------------
   disk positions and velocities on every rank (MPI_Allreduce 1)
------------------------------------------------------------------------- */

void FixSwimmer::share_state()
{
  constexpr int NV = 7;
  double buf[NDISK * NV] = {0.0}, all[NDISK * NV];
  double **x = atom->x;
  double **v = atom->v;
  for (int d = 0; d < NDISK; d++) {
    const int i = ilocal[d];
    if (i < 0) continue;
    for (int k = 0; k < 3; k++) {
      buf[NV * d + k] = x[i][k];
      buf[NV * d + 3 + k] = v[i][k];
    }
    buf[NV * d + 6] = 1.0;
  }
  MPI_Allreduce(buf, all, NDISK * NV, MPI_DOUBLE, MPI_SUM, world);
  for (int d = 0; d < NDISK; d++) {
    if (all[NV * d + 6] != 1.0)
      error->all(FLERR, "Fix swimmer: disk atom {} is lost (owned by {} ranks)", tags[d],
                 all[NV * d + 6]);
    for (int k = 0; k < 3; k++) {
      disk[d].x[k] = all[NV * d + k];
      disk[d].v[k] = all[NV * d + 3 + k];
    }
  }
}

/* ---------------------------------------------------------------------- */

void FixSwimmer::setup_pre_force(int /*vflag*/)
{
  find_local();
  if (capture_step == update->ntimestep) swap_in_half_step();

  // the stroke clock: zero at simulation time start (default: now) on the
  // first run, then counted in timesteps; a changed timestep starts a new base
  if (!clock_set) {
    const double now = simulation_time();
    // a start in the past (beyond the round-off of a time counted in steps) is refused
    const double snap = sandswim::Stroke::PHASE_SNAP * MAX(1.0, fabs(now));
    if (start_set && start_time < now - snap)
      error->all(FLERR, "Fix swimmer: {}", sandswim::stroke_start_problem(start_time, now));
    clock_origin = start_set ? start_time : now;
    clock_base = start_set ? now - start_time : 0.0;
    step_base = update->ntimestep;
    dt_base = update->dt;
    clock_set = 1;
  } else if (update->dt != dt_base) {
    clock_base = clock_at(update->ntimestep);
    step_base = update->ntimestep;
    dt_base = update->dt;
  }
  mass_change_step = 0.0;

  // the first run (not one continued from a restart): the diameters the disks
  // come with, checked against the start shape once it is set
  const int first = !unwrap_set;
  double given[NDISK] = {0.0, 0.0};
  if (first) {
    double local[NDISK] = {0.0, 0.0};
    for (int d = 0; d < NDISK; d++)
      if (ilocal[d] >= 0) local[d] = 2.0 * atom->radius[ilocal[d]];
    MPI_Allreduce(local, given, NDISK, MPI_DOUBLE, MPI_SUM, world);
  }
  set_shape(clock_at(update->ntimestep), 1);
  share_state();
  if (first) {
    check_start_shape(given);
    check_start_overlaps();
  }
  check_lid_gap();
  if (first) check_start_bond();

  // unwrapped positions: the bond vector is followed continuously, never by
  // minimum image, so the bond may stretch to any length
  if (!unwrap_set) {
    double del[3];
    for (int k = 0; k < 3; k++) del[k] = disk[0].x[k] - disk[1].x[k];
    MinimumImage(domain).apply(del);
    for (int k = 0; k < 3; k++) {
      xunwrap[1][k] = disk[1].x[k];
      xunwrap[0][k] = disk[1].x[k] + del[k];
    }
    unwrap_set = 1;
  }
  for (int d = 0; d < NDISK; d++)
    for (int k = 0; k < 3; k++) xprev[d][k] = disk[d].x[k];
}

/* ----------------------------------------------------------------------
   forces at the start of a run; they become the previous step's values
------------------------------------------------------------------------- */

void FixSwimmer::setup(int vflag)
{
  v_init(vflag);
  candidates_step = -1;    // a new run: other atoms, other settings
  compute_forces(vflag);
  mass_change_step = 0.0;
  start_origin();
  remember_step();
  if (resume_swapped) swap_back_full_step();
  end_of_step();
}

/* ---------------------------------------------------------------------- */

void FixSwimmer::pre_force(int /*vflag*/)
{
  const double t0 = MPI_Wtime();
  // atoms migrate and get reordered only on reneighboring steps
  if (neighbor->ago == 0) {
    find_local();
  } else {
    const int nlocal = atom->nlocal;
    for (int d = 0; d < NDISK; d++)
      if (ilocal[d] >= nlocal || (ilocal[d] >= 0 && atom->tag[ilocal[d]] != tags[d])) {
        find_local();
        break;
      }
  }
  if (update->dt != dt_base) {    // e.g. fix dt/reset: the previous step used the old dt
    clock_base = clock_at(update->ntimestep - 1);
    step_base = update->ntimestep - 1;
    dt_base = update->dt;
  }
  set_shape(clock_at(update->ntimestep), 0);
  share_state();
  capture_half_step();
  time_spent += MPI_Wtime() - t0;
}

/* ---------------------------------------------------------------------- */

void FixSwimmer::post_force(int vflag)
{
  const double t0 = MPI_Wtime();
  v_init(vflag);
  compute_forces(vflag);
  account_step();

  remember_step();
  time_spent += MPI_Wtime() - t0;
}

/* ----------------------------------------------------------------------
   once the stroke clock has started: the swimming direction (posterior ->
   anterior) and the first stroke's midpoint
------------------------------------------------------------------------- */

void FixSwimmer::start_origin()
{
  if (ledger->started() || clock_now < 0.0) return;
  double axis[3], mid[3];
  for (int k = 0; k < 3; k++) axis[k] = xunwrap[0][k] - xunwrap[1][k];
  midpoint(mid);
  if (!ledger->start(axis, mid, stroke_now))
    error->all(FLERR, "Fix swimmer: disks {} and {} are at the same position", tags[0], tags[1]);
}

/* ----------------------------------------------------------------------
   keep this step's values: the next step's trapezoids start from them
------------------------------------------------------------------------- */

void FixSwimmer::remember_step()
{
  clock_prev = clock_now;
  l0_prev = l0_now;
  tension_prev = tension;
  for (int d = 0; d < NDISK; d++) {
    radius_prev[d] = disk[d].radius;
    fnsum_prev[d] = fnsum[d];
    for (int k = 0; k < 3; k++) {
      fdisk_prev[d][k] = fdisk[d][k];
      xprev[d][k] = disk[d].x[k];
    }
  }
}

/* ----------------------------------------------------------------------
   the step's work, time-centred, and the stroke bookkeeping
------------------------------------------------------------------------- */

void FixSwimmer::account_step()
{
  double(*dxs)[3] = dxstep;
  double wdisk[NDISK];
  double wact = 0.0;
  for (int d = 0; d < NDISK; d++) {
    double ftr[3];
    for (int k = 0; k < 3; k++) ftr[k] = 0.5 * (fdisk_prev[d][k] + fdisk[d][k]);
    const double wtr = dot3(ftr, dxs[d]);
    const double winf = 0.5 * (fnsum_prev[d] + fnsum[d]) * (disk[d].radius - radius_prev[d]);
    work_translate[d] += wtr;
    work_inflate[d] += winf;
    wdisk[d] = wtr + winf;
    wact += winf;
  }
  const double wbond = -0.5 * (tension_prev + tension) * (l0_now - l0_prev);
  work_bond_actuate += wbond;
  wact += wbond;
  work_actuator += wact;
  energy_mass += mass_change_step;
  mass_change_step = 0.0;

  // a step belongs to the phase of its midpoint
  const double tmid = 0.5 * (clock_prev + clock_now);
  const int counted = ledger->started() && tmid >= 0.0;
  long kmid = 0;
  int pmid = 0;
  if (counted) {
    const sandswim::StrokeState s = stroke->at(tmid);
    kmid = s.stroke;
    pmid = s.phase;
    if (kmid > ledger->open_stroke()) close_stroke(clock_prev);
  }
  for (int d = 0; d < NDISK; d++)
    for (int k = 0; k < 3; k++) xunwrap[d][k] += dxs[d][k];
  if (counted) {
    for (int d = 0; d < NDISK; d++) ledger->add_work(d, pmid, wdisk[d]);
    ledger->add_actuator(wact);
    // close the stroke now if the next step's midpoint lies in the next stroke
    if (stroke->at(clock_now + 0.5 * update->dt).stroke > kmid) close_stroke(clock_now);
  }

  start_origin();
}

/* ----------------------------------------------------------------------
   bond midpoint from the unwrapped disk positions
------------------------------------------------------------------------- */

void FixSwimmer::midpoint(double *mid) const
{
  for (int k = 0; k < 3; k++) mid[k] = 0.5 * (xunwrap[0][k] + xunwrap[1][k]);
}

/* ----------------------------------------------------------------------
   the open stroke is complete at stroke-clock time t: its record carries
   the simulation time clock_origin + t (exact across restarts: this LAMMPS
   restarts update->atime at read_restart)
------------------------------------------------------------------------- */

void FixSwimmer::close_stroke(double t)
{
  double mid[3];
  midpoint(mid);
  const sandswim::StrokeRecord rec = ledger->close(clock_origin + t, mid);
  if (stroke_file) {
    const std::string why = stroke_file->write(rec);
    if (!why.empty()) error->one(FLERR, "Fix swimmer: {}", why);
  }
}

/* ----------------------------------------------------------------------
   full-step velocities and the instantaneous power (MPI_Allreduce 3)
------------------------------------------------------------------------- */

void FixSwimmer::end_of_step()
{
  const double t0 = MPI_Wtime();
  double buf[NDISK * 3] = {0.0};
  double **v = atom->v;
  for (int d = 0; d < NDISK; d++) {
    const int i = ilocal[d];
    if (i < 0) continue;
    for (int k = 0; k < 3; k++) buf[3 * d + k] = v[i][k];
  }
  MPI_Allreduce(buf, &vend[0][0], NDISK * 3, MPI_DOUBLE, MPI_SUM, world);
  capture_full_step();
  for (int d = 0; d < NDISK; d++)
    power[d] = dot3(fdisk[d], vend[d]) + fnsum[d] * disk[d].radius_rate;
  time_spent += MPI_Wtime() - t0;
}

/* ----------------------------------------------------------------------
   the swimmer's potential energy: bond + its contacts (fix_modify energy yes)
------------------------------------------------------------------------- */

double FixSwimmer::compute_scalar()
{
  return energy_bond + energy_contact;
}

/* ---------------------------------------------------------------------- */

double FixSwimmer::compute_vector(int n)
{
  using namespace sandswim;
  const StrokeRecord &last = ledger->last();
  if (n >= OUT_VA && n < OUT_VA + 3) return vend[0][n - OUT_VA];
  if (n >= OUT_VP && n < OUT_VP + 3) return vend[1][n - OUT_VP];
  if (n >= OUT_WORK_A && n < OUT_WORK_A + NPHASE) return ledger->work_total(0, n - OUT_WORK_A);
  if (n >= OUT_WORK_P && n < OUT_WORK_P + NPHASE) return ledger->work_total(1, n - OUT_WORK_P);
  if (n >= OUT_LAST_WORK_A && n < OUT_LAST_WORK_A + NPHASE)
    return last.work_disk[0][n - OUT_LAST_WORK_A];
  if (n >= OUT_LAST_WORK_P && n < OUT_LAST_WORK_P + NPHASE)
    return last.work_disk[1][n - OUT_LAST_WORK_P];

  const StrokeObservables obs = stroke_observables(params(), last.dx, last.work());
  switch (n) {
    case OUT_STROKE:
      return static_cast<double>(stroke_now);
    case OUT_PHASE:
      return static_cast<double>(phase_number(phase_now));
    case OUT_L:
      return length;
    case OUT_L0:
      return l0_now;
    case OUT_DA:
      return diam_now[0];
    case OUT_DP:
      return diam_now[1];
    case OUT_PA:
      return power[0];
    case OUT_PP:
      return power[1];
    case OUT_DX:
      return last.dx;
    case OUT_W:
      return last.work();
    case OUT_V:
      return last.stroke > 0 ? obs.velocity : 0.0;
    case OUT_E:
      return last.stroke > 0 ? obs.efficiency : 0.0;
    case OUT_F:
      return obs.frequency;
    case OUT_W_ACTUATOR:
      return work_actuator;
    case OUT_E_MASS:
      return energy_mass;
    case OUT_E_BOND:
      return energy_bond;
    case OUT_E_CONTACT:
      return energy_contact;
    case OUT_CONTACTS:
      return static_cast<double>(ncontact);
    case OUT_W_TRANSLATE:
      return work_translate[0] + work_translate[1];
    case OUT_W_INFLATE:
      return work_inflate[0] + work_inflate[1];
    case OUT_W_ACTUATOR_LAST:
      return last.work_actuator;
    case OUT_TENSION:
      return tension;
    case OUT_TIME_SPENT:
      return time_spent;
    default:
      return 0.0;
  }
}

/* ----------------------------------------------------------------------
   named quantities (dim 0 = scalar)
------------------------------------------------------------------------- */

void *FixSwimmer::extract(const char *name, int &dim)
{
  dim = 0;
  if (strcmp(name, "L") == 0) return &length;
  if (strcmp(name, "L0") == 0) return &l0_now;
  if (strcmp(name, "tension") == 0) return &tension;
  if (strcmp(name, "work_actuator") == 0) return &work_actuator;
  if (strcmp(name, "energy_mass") == 0) return &energy_mass;
  if (strcmp(name, "energy_bond") == 0) return &energy_bond;
  if (strcmp(name, "energy_contact") == 0) return &energy_contact;
  if (strcmp(name, "clock") == 0) return &clock_now;
  if (strcmp(name, "kn") == 0) return &kn;
  if (strcmp(name, "candidate_builds") == 0) return &ncandidate_builds;
  if (strcmp(name, "time_spent") == 0) return &time_spent;
  if (strcmp(name, "direction") == 0) {
    dim = 1;
    return const_cast<double *>(ledger->direction());
  }
  // every output by its name in SWIMMER_OUTPUTS (outputs.h): its value now
  for (int n = 0; n < sandswim::NSWIMMER_OUTPUT; n++)
    if (strcmp(name, sandswim::SWIMMER_OUTPUTS[n]) == 0) {
      extracted = compute_vector(n);
      return &extracted;
    }
  return nullptr;
}

/* ---------------------------------------------------------------------- */

double FixSwimmer::memory_usage()
{
  return static_cast<double>(sizeof(FixSwimmer)) +
      static_cast<double>(maxcandidate[0] + maxcandidate[1]) * sizeof(int) +
      static_cast<double>(atom->nmax) * NRESUME * sizeof(double);
}
