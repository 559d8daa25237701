/* ----------------------------------------------------------------------
   sandswim - fix nve/disk

   What fix nve, fix enforce2d and fix gravity G vector 0 -1 0 do to
   frictionless 2D disks, in one fix that touches only what moves:
     initial_integrate  v += dt/2 f/m ; x += dt v     (x and y)
     post_force         f_y += m (-g)                 (gravity keyword only)
     final_integrate    v += dt/2 f/m                 (x and y)
   The expressions are fix nve's and fix gravity's, in their order, and
   gravity is added in post_force, where fix gravity adds it: with this fix
   in fix gravity's place in the fix list, the trajectory is theirs bit for
   bit.  No rotation (a frictionless disk feels no torque: omega, angmom
   and torque are not touched), no z (z, vz and fz are not touched, so fix
   enforce2d is not needed when every force has fz = 0).
------------------------------------------------------------------------- */

#include "fix_nve_disk.h"

#include "style_args.h"

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "update.h"

#include <cmath>
#include <cstring>
#include <string>

using namespace LAMMPS_NS;
using namespace FixConst;

/* ---------------------------------------------------------------------- */

FixNVEDisk::FixNVEDisk(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), has_gravity(0), gravity(0.0), gvec{0.0, 0.0, 0.0}, dtv(0.0), dtf(0.0)
{
  if (domain->dimension != 2)
    error->all(FLERR,
               "Fix nve/disk: is for 2d disks (dimension 2), this run is dimension {}; use fix "
               "nve or fix nve/sphere",
               domain->dimension);

  // the gravitational energy sum m g y (0 without gravity)
  scalar_flag = 1;
  global_freq = 1;
  extscalar = 1;
  energy_global_flag = 1;
  time_integrate = 1;
  dynamic_group_allow = 1;

  // parse keywords
  sandswim::StyleArgs args(lmp, "Fix nve/disk");
  int iarg = 3;
  while (iarg < narg) {
    const std::string key = arg[iarg];
    if (key != "gravity")
      error->all(FLERR, "Fix nve/disk: unknown keyword {} (the one keyword is gravity g)", key);
    if (iarg + 1 >= narg) error->all(FLERR, "Fix nve/disk: keyword {} needs a value", key);
    const char *value = arg[iarg + 1];
    args.once(key, value);
    gravity = args.number(key, value);
    has_gravity = 1;
    iarg += 2;
  }
  // the acceleration as fix gravity G vector 0 -1 0 computes it: G * (-1 / 1)
  gvec[1] = -gravity;
}

/* ---------------------------------------------------------------------- */

int FixNVEDisk::setmask()
{
  int mask = 0;
  mask |= INITIAL_INTEGRATE;
  mask |= FINAL_INTEGRATE;
  if (has_gravity) mask |= POST_FORCE;
  return mask;
}

/* ---------------------------------------------------------------------- */

void FixNVEDisk::init()
{
  if (utils::strmatch(update->integrate_style, "^respa"))
    error->all(FLERR, "Fix nve/disk: run_style {} is not supported (use run_style verlet)",
               update->integrate_style);
  if (!atom->rmass && !atom->mass)
    error->all(FLERR, "Fix nve/disk: the atoms have no mass (per-atom rmass or per-type mass)");
  reset_dt();
}

/* ----------------------------------------------------------------------
   the setup forces include gravity, as fix gravity's setup adds it
------------------------------------------------------------------------- */

void FixNVEDisk::setup(int vflag)
{
  if (has_gravity) post_force(vflag);
}

/* ---------------------------------------------------------------------- */

void FixNVEDisk::reset_dt()
{
  dtv = update->dt;
  dtf = 0.5 * update->dt * force->ftm2v;
}

/* ---------------------------------------------------------------------- */

void FixNVEDisk::initial_integrate(int /*vflag*/)
{
  if (atom->rmass)
    initial_integrate_mass<1>();
  else
    initial_integrate_mass<0>();
}

/* ---------------------------------------------------------------------- */

void FixNVEDisk::final_integrate()
{
  if (atom->rmass)
    final_integrate_mass<1>();
  else
    final_integrate_mass<0>();
}

/* ---------------------------------------------------------------------- */

void FixNVEDisk::post_force(int /*vflag*/)
{
  if (atom->rmass)
    add_gravity<1>();
  else
    add_gravity<0>();
}

/* ----------------------------------------------------------------------
   the half kick and the drift of fix nve, x and y only
------------------------------------------------------------------------- */

template <int RMASS> void FixNVEDisk::initial_integrate_mass()
{
  double *_noalias const x = atom->x[0];
  double *_noalias const v = atom->v[0];
  const double *_noalias const f = atom->f[0];
  const double *const rmass = atom->rmass;
  const double *const mass = atom->mass;
  const int *const type = atom->type;
  const int *const mask = atom->mask;
  int nlocal = atom->nlocal;
  if (igroup == atom->firstgroup) nlocal = atom->nfirst;

  for (int i = 0; i < nlocal; i++)
    if (mask[i] & groupbit) {
      const double dtfm = dtf / (RMASS ? rmass[i] : mass[type[i]]);
      v[3 * i] += dtfm * f[3 * i];
      v[3 * i + 1] += dtfm * f[3 * i + 1];
      x[3 * i] += dtv * v[3 * i];
      x[3 * i + 1] += dtv * v[3 * i + 1];
    }
}

/* ----------------------------------------------------------------------
   the second half kick of fix nve, x and y only
------------------------------------------------------------------------- */

template <int RMASS> void FixNVEDisk::final_integrate_mass()
{
  double *_noalias const v = atom->v[0];
  const double *_noalias const f = atom->f[0];
  const double *const rmass = atom->rmass;
  const double *const mass = atom->mass;
  const int *const type = atom->type;
  const int *const mask = atom->mask;
  int nlocal = atom->nlocal;
  if (igroup == atom->firstgroup) nlocal = atom->nfirst;

  for (int i = 0; i < nlocal; i++)
    if (mask[i] & groupbit) {
      const double dtfm = dtf / (RMASS ? rmass[i] : mass[type[i]]);
      v[3 * i] += dtfm * f[3 * i];
      v[3 * i + 1] += dtfm * f[3 * i + 1];
    }
}

/* ----------------------------------------------------------------------
   gravity's force m (-g) along y, as fix gravity adds it (its x and z
   terms add m * 0 and change nothing)
------------------------------------------------------------------------- */

template <int RMASS> void FixNVEDisk::add_gravity()
{
  double *_noalias const f = atom->f[0];
  const double *const rmass = atom->rmass;
  const double *const mass = atom->mass;
  const int *const type = atom->type;
  const int *const mask = atom->mask;
  const int nlocal = atom->nlocal;
  const double yacc = gvec[1];

  for (int i = 0; i < nlocal; i++)
    if (mask[i] & groupbit) f[3 * i + 1] += (RMASS ? rmass[i] : mass[type[i]]) * yacc;
}

/* ----------------------------------------------------------------------
   the gravitational energy of the group, sum m g y (fix gravity's egrav;
   0 without the gravity keyword), summed over the ranks when asked
------------------------------------------------------------------------- */

double FixNVEDisk::compute_scalar()
{
  if (!has_gravity) return 0.0;
  double **x = atom->x;
  const double *rmass = atom->rmass;
  const double *mass = atom->mass;
  const int *type = atom->type;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  double energy = 0.0;
  for (int i = 0; i < nlocal; i++)
    if (mask[i] & groupbit) {
      const double massone = rmass ? rmass[i] : mass[type[i]];
      energy -= massone * (gvec[1] * x[i][1]);
    }
  double energy_all = 0.0;
  MPI_Allreduce(&energy, &energy_all, 1, MPI_DOUBLE, MPI_SUM, world);
  return energy_all;
}

/* ----------------------------------------------------------------------
   "gvec" (dim 1): the acceleration (0, -g, 0), as fix gravity's;
   "gravity" (dim 0): g
------------------------------------------------------------------------- */

void *FixNVEDisk::extract(const char *name, int &dim)
{
  if (strcmp(name, "gvec") == 0) {
    dim = 1;
    return gvec;
  }
  dim = 0;
  if (strcmp(name, "gravity") == 0) return &gravity;
  return nullptr;
}
