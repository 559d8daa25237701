/* ----------------------------------------------------------------------
   sandswim - swimmers in granular media
   fix swimmer: the exact resume of a damped bed (docs/fix_swimmer.rst,
   "Restart")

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

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "memory.h"
#include "output.h"
#include "update.h"

#include <cstring>

using namespace LAMMPS_NS;

namespace {
// per atom: [0..2] v(n-1/2), [3..5] v(n), [6] valid flag
constexpr int VHALF = 0, VFULL = 3, VALID = 6;
// a restart record per atom: its length, the flag, v(n-1/2)
constexpr int NRECORD = 5;
}    // namespace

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
