/* ----------------------------------------------------------------------
   sandswim - swimmers in granular media
   fix swimmer: restart (docs/fix_swimmer.rst, "Restart"): the fields of
   the restart file (one table, visit_restart), and the exact resume of a
   damped bed:

   Velocity Verlet evaluates the forces of step n at the half-step
   velocities v(n-1/2); a restart file holds v(n).  A resumed run's setup
   evaluates the forces again, the pair style's velocity-dependent damping
   at v(n), and so starts from other forces than the single run had: a
   damped bed drifts off the uninterrupted run (an elastic one does not).
   The same holds for a second run command in one input.  The first
   swimmer fix keeps, per atom, v(n-1/2) (pre_force) and v(n) (end_of_step)
   on every step a restart file can be written at or a run ends (a restart
   step of the restart command, the last step of a run), writes v(n-1/2)
   with a valid flag into the restart file, and on the setup of a run that
   starts at that step (the next run, or the run after read_restart) puts
   v(n-1/2) in place for the force evaluation (setup_pre_force, ghosts too)
   and v(n) back at the end of its setup.  Only if every atom's velocity is
   still v(n): a velocity or set command in between, a new atom, or a
   restart file written so (or by an earlier version) leaves LAMMPS' own
   setup at v(n), with a warning after read_restart.
------------------------------------------------------------------------- */

#include "fix_swimmer.h"

#include "ledger.h"
#include "restart_fields.h"
#include "stroke.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "memory.h"
#include "output.h"
#include "update.h"

#include <cstring>
#include <string>
#include <vector>

using namespace LAMMPS_NS;
using sandswim::StrokeParams;

namespace {
// restart data: 2 = one table of fields (visit_restart), the ledger's included
constexpr double RESTART_VERSION = 2.0;
// per atom: [0..2] v(n-1/2), [3..5] v(n), [6] valid flag
constexpr int VHALF = 0, VFULL = 3, VALID = 6;
// a restart record per atom: its length, the flag, v(n-1/2)
constexpr int NRECORD = 5;
}    // namespace

/* ----------------------------------------------------------------------
   every field a restart file stores, in one order (restart_fields.h):
   the stroke parameters it was written with, the stroke clock by its base
   and its origin in simulation time, the roles, the unwrapped positions,
   the accumulators and the stroke ledger
------------------------------------------------------------------------- */

template <class V> void FixSwimmer::visit_restart(V &&v)
{
  for (double &p : restart_params) v(p);
  v(clock_set);
  v(clock_base);
  v(step_base);
  v(dt_base);
  v(clock_origin);
  v(tags[0]);
  v(tags[1]);
  v(unwrap_set);
  for (auto &xd : xunwrap)
    for (double &c : xd) v(c);
  for (double &w : work_translate) v(w);
  for (double &w : work_inflate) v(w);
  v(work_bond_actuate);
  v(work_actuator);
  v(energy_mass);
  ledger->visit(v);
}

/* ---------------------------------------------------------------------- */

void FixSwimmer::write_restart(FILE *fpr)
{
  const StrokeParams &p = params();
  const double now[6] = {p.dplus, p.dminus, p.lminus, p.lplus, p.period, p.deflate};
  for (int m = 0; m < 6; m++) restart_params[m] = now[m];
  const std::vector<double> list = sandswim::restart_pack(RESTART_VERSION, [this](auto &v) {
    visit_restart(v);
  });
  if (comm->me == 0) {
    const int size = static_cast<int>(list.size() * sizeof(double));
    fwrite(&size, sizeof(int), 1, fpr);
    fwrite(list.data(), sizeof(double), list.size(), fpr);
  }
}

/* ---------------------------------------------------------------------- */

void FixSwimmer::restart(char *buf)
{
  auto fields = [this](auto &v) {
    visit_restart(v);
  };
  const std::string why = sandswim::restart_problem(buf, RESTART_VERSION, fields);
  if (!why.empty()) error->all(FLERR, "Fix swimmer {}: {}", id, why);
  sandswim::restart_unpack(buf, fields);

  // the same base (a restarted run counts the clock as the single run did); a
  // new timestep is picked up at setup
  const StrokeParams &p = params();
  const double now[6] = {p.dplus, p.dminus, p.lminus, p.lplus, p.period, p.deflate};
  // a restart continues its run's stroke: the clock counts strokes of the
  // restart file's shape and period, so another stroke cannot resume it
  const char *names[6] = {"dplus", "dminus", "lminus", "lplus", "period", "deflate"};
  std::string differ;
  for (int m = 0; m < 6; m++)
    if (restart_params[m] != now[m])
      differ += fmt::format("{}{} {} (the restart file's: {})", differ.empty() ? "" : ", ",
                            names[m], now[m], restart_params[m]);
  if (!differ.empty())
    error->all(FLERR,
               "Fix swimmer {}: the restart file was written by another swimmer: {}; its "
               "frequency F = D+/4T was {}, this fix's is {}.  A resume continues the killed "
               "run's stroke: give it that run's values (the deck's -var knobs, e.g. -var "
               "frequency {}), or start a new run from the bed",
               id, differ, restart_params[0] / (4.0 * restart_params[4]),
               p.dplus / (4.0 * p.period), restart_params[0] / (4.0 * restart_params[4]));
  find_local();
  restored = 1;
  // the per-atom half-step velocities of this step, for the next setup
  capture_step = update->ntimestep;
  resume_pending = 1;
}

/* ---------------------------------------------------------------------- */

void FixSwimmer::grow_arrays(int nmax)
{
  memory->grow(resume_state, nmax, NRESUME, "swimmer:resume_state");
}

/* ---------------------------------------------------------------------- */

void FixSwimmer::copy_arrays(int i, int j, int /*delflag*/)
{
  memcpy(resume_state[j], resume_state[i], NRESUME * sizeof(double));
}

/* ----------------------------------------------------------------------
   a new atom has no captured velocities
------------------------------------------------------------------------- */

void FixSwimmer::set_arrays(int i)
{
  for (int m = 0; m < NRESUME; m++) resume_state[i][m] = 0.0;
}

/* ---------------------------------------------------------------------- */

int FixSwimmer::pack_exchange(int i, double *buf)
{
  for (int m = 0; m < NRESUME; m++) buf[m] = resume_state[i][m];
  return NRESUME;
}

/* ---------------------------------------------------------------------- */

int FixSwimmer::unpack_exchange(int nlocal, double *buf)
{
  for (int m = 0; m < NRESUME; m++) resume_state[nlocal][m] = buf[m];
  return NRESUME;
}

/* ----------------------------------------------------------------------
   valid if captured on this step and the velocity is still v(n)
------------------------------------------------------------------------- */

int FixSwimmer::pack_restart(int i, double *buf)
{
  const double *s = resume_state[i];
  const double *v = atom->v[i];
  const int valid = resume_capture && capture_step == update->ntimestep && s[VALID] == 1.0 &&
      v[0] == s[VFULL] && v[1] == s[VFULL + 1] && v[2] == s[VFULL + 2];
  buf[0] = NRECORD;
  buf[1] = valid ? 1.0 : 0.0;
  for (int k = 0; k < 3; k++) buf[2 + k] = s[VHALF + k];
  return NRECORD;
}

/* ---------------------------------------------------------------------- */

void FixSwimmer::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int i = 0; i < nth; i++) m += static_cast<int>(extra[nlocal][m]);
  double *s = resume_state[nlocal];
  set_arrays(nlocal);
  for (int k = 0; k < 3; k++) s[VFULL + k] = atom->v[nlocal][k];
  if (static_cast<int>(extra[nlocal][m]) == NRECORD) {
    s[VALID] = extra[nlocal][m + 1];
    for (int k = 0; k < 3; k++) s[VHALF + k] = extra[nlocal][m + 2 + k];
  }
}

/* ---------------------------------------------------------------------- */

int FixSwimmer::size_restart(int /*i*/)
{
  return NRECORD;
}

/* ---------------------------------------------------------------------- */

int FixSwimmer::maxsize_restart()
{
  return NRECORD;
}

/* ----------------------------------------------------------------------
   pre_force of a step a restart file may be written at: v(n-1/2)
------------------------------------------------------------------------- */

void FixSwimmer::capture_half_step()
{
  if (!resume_capture) return;
  const bigint step = update->ntimestep;
  if (step != update->laststep && step != output->next_restart) return;
  double **v = atom->v;
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; i++) {
    double *s = resume_state[i];
    for (int k = 0; k < 3; k++) s[VHALF + k] = v[i][k];
    s[VALID] = 1.0;
  }
  capture_step = step;
}

/* ----------------------------------------------------------------------
   end_of_step of that step (not a setup's): v(n)
------------------------------------------------------------------------- */

void FixSwimmer::capture_full_step()
{
  if (!resume_capture || update->setupflag || capture_step != update->ntimestep) return;
  double **v = atom->v;
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; i++)
    for (int k = 0; k < 3; k++) resume_state[i][VFULL + k] = v[i][k];
}

/* ----------------------------------------------------------------------
   the setup of a run that starts at the step of the last capture (on every
   rank; an atom whose restart record was missing or not valid has flag 0):
   v(n-1/2) in place, on ghosts too, if every atom still has v(n) (else
   LAMMPS' own setup, with a warning after read_restart)
------------------------------------------------------------------------- */

void FixSwimmer::swap_in_half_step()
{
  const int from_restart = resume_pending;
  resume_pending = 0;
  if (!resume_capture) return;    // the first swimmer fix swaps for the whole bed
  double **v = atom->v;
  const int nlocal = atom->nlocal;
  int valid = 1;
  for (int i = 0; i < nlocal; i++) {
    const double *s = resume_state[i];
    if (s[VALID] != 1.0 || v[i][0] != s[VFULL] || v[i][1] != s[VFULL + 1] ||
        v[i][2] != s[VFULL + 2])
      valid = 0;
  }
  int valid_all;
  MPI_Allreduce(&valid, &valid_all, 1, MPI_INT, MPI_MIN, world);
  if (!valid_all) {
    if (from_restart && comm->me == 0)
      error->warning(FLERR,
                     "Fix swimmer: the restart file holds no half-step velocities for some "
                     "atoms (written by another version, or the velocities changed after the "
                     "last step): a damped bed resumes as LAMMPS does, not exactly");
    return;
  }
  for (int i = 0; i < nlocal; i++)
    for (int k = 0; k < 3; k++) v[i][k] = resume_state[i][VHALF + k];
  comm->forward_comm();
  resume_swapped = 1;
}

/* ----------------------------------------------------------------------
   the end of that setup: v(n) back
------------------------------------------------------------------------- */

void FixSwimmer::swap_back_full_step()
{
  double **v = atom->v;
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; i++)
    for (int k = 0; k < 3; k++) v[i][k] = resume_state[i][VFULL + k];
  comm->forward_comm();
  resume_swapped = 0;
}
