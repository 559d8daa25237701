/* ----------------------------------------------------------------------
   sandswim - fix wall/disk

   What fix wall/gran computes (LAMMPS 29 Sep 2021,
   src/GRANULAR/fix_wall_gran.cpp, post_force and granular()) for
     fix ID group wall/gran granular hooke KN GAMMA damping velocity &
         tangential linear_nohistory 0 0 yplane LO HI
   and 2D disks, with its expressions in its order (the terms that are 0
   left out: they add +-0 and change no bit):
     dy = y - lo (the nearer wall is lo) or -(hi - y) (the nearer is hi),
     contact while dy^2 <= r^2 (either side of the plane: an atom whose
     centre crossed the plane is pushed on through it, as wall/gran does),
     n = dy / |dy|, vnn = vy n, F = kn (r - |dy|) - GAMMA vnn,  f_y += n F
     (a centre exactly on the plane, dy = 0, where wall/gran's n is 0/0 =
     NaN, is pushed to the wall's side: n = +1 at lo, -1 at hi).
   No tangential force, no torque, no contact history, no x or z, no
   rigid-body masses (the velocity dashpot uses no mass).  Outputs: the
   force on each wall and its contact count (a global vector), the elastic
   energy of the contacts (the scalar), summed over the ranks only when
   asked for.
------------------------------------------------------------------------- */

#include "fix_wall_disk.h"

#include "contact.h"
#include "contact_time.h"
#include "style_args.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "update.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

using namespace LAMMPS_NS;
using namespace FixConst;


/* ---------------------------------------------------------------------- */

FixWallDisk::FixWallDisk(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), kn(0.0), gamma(0.0), lo(0.0), hi(0.0), has_lo(0), has_hi(0), reduced(0)
{
  if (domain->dimension != 2)
    error->all(FLERR,
               "Fix wall/disk: is for 2d disks (dimension 2), this run is dimension {}; use fix "
               "wall/gran",
               domain->dimension);
  if (!atom->radius_flag)
    error->all(FLERR, "Fix wall/disk: needs the atoms' radius (atom_style sphere)");

  scalar_flag = 1;
  vector_flag = 1;
  size_vector = NOUTPUT;
  global_freq = 1;
  extscalar = 1;
  extvector = 1;
  energy_global_flag = 1;
  for (double &s : local) s = 0.0;
  for (double &s : total) s = 0.0;

  // parse keywords
  sandswim::StyleArgs args(lmp, "Fix wall/disk");
  int iarg = 3;
  while (iarg < narg) {
    const std::string key = arg[iarg];
    if (iarg + 1 >= narg) error->all(FLERR, "Fix wall/disk: keyword {} needs a value", key);
    const char *value = arg[iarg + 1];
    if (key == "kn") {
      args.once(key, value);
      kn = args.number(key, value);
      if (!(kn > 0.0)) error->all(FLERR, "Fix wall/disk: kn {} must be positive", value);
      iarg += 2;
    } else if (key == "damping") {
      args.once(key, value);
      gamma = args.number(key, value);
      if (!(gamma >= 0.0))
        error->all(FLERR, "Fix wall/disk: damping {} must not be negative", value);
      iarg += 2;
    } else if (key == "yplane") {
      if (iarg + 2 >= narg)
        error->all(FLERR, "Fix wall/disk: yplane needs two values, lo and hi (NULL: no wall)");
      const std::string both = fmt::format("{} {}", arg[iarg + 1], arg[iarg + 2]);
      args.once(key, both.c_str());
      has_lo = strcmp(arg[iarg + 1], "NULL") != 0;
      has_hi = strcmp(arg[iarg + 2], "NULL") != 0;
      if (has_lo) lo = args.number("yplane lo", arg[iarg + 1]);
      if (has_hi) hi = args.number("yplane hi", arg[iarg + 2]);
      if (!has_lo && !has_hi)
        error->all(FLERR, "Fix wall/disk: yplane NULL NULL gives no wall; give lo, hi or both");
      if (has_lo && has_hi && !(lo < hi))
        error->all(FLERR, "Fix wall/disk: yplane lo {} must be below hi {}", arg[iarg + 1],
                   arg[iarg + 2]);
      iarg += 3;
    } else {
      error->all(FLERR,
                 "Fix wall/disk: unknown keyword {} (kn, damping or yplane; the disks are "
                 "frictionless and the walls flat: use fix wall/gran for the rest)",
                 key);
    }
  }
  if (!args.has("kn")) error->all(FLERR, "Fix wall/disk: needs kn (the wall's stiffness)");
  if (!args.has("yplane")) error->all(FLERR, "Fix wall/disk: needs yplane lo hi (NULL: no wall)");
}

/* ---------------------------------------------------------------------- */

int FixWallDisk::setmask()
{
  int mask = 0;
  mask |= POST_FORCE;
  mask |= MIN_POST_FORCE;
  return mask;
}

/* ---------------------------------------------------------------------- */

void FixWallDisk::init()
{
  if (utils::strmatch(update->integrate_style, "^respa"))
    error->all(FLERR, "Fix wall/disk: run_style {} is not supported (use run_style verlet)",
               update->integrate_style);
  check_timestep();
}

/* ----------------------------------------------------------------------
   velocity Verlet on a wall contact: an error past dt = 2/omega, a warning
   below MIN_STEPS_PER_CONTACT steps per contact time (contact_time.h),
   omega = sqrt(kn/m) of the lightest atom of the group (the wall does not
   move); the dashpot's eta = GAMMA / sqrt(m kn) of that atom
------------------------------------------------------------------------- */

void FixWallDisk::check_timestep()
{
  const double dt = update->dt;
  if (!(dt > 0.0)) error->all(FLERR, "Fix wall/disk: timestep {} must be positive", dt);
  const double mmin = sandswim::lightest_atom_mass(lmp, groupbit);
  if (!(mmin > 0.0)) return;
  sandswim::report_contact_timestep(
      lmp, sandswim::contact_timestep(kn, gamma / std::sqrt(mmin * kn), mmin, dt),
      "Fix wall/disk", "wall contact", fmt::format("of the lightest atom, mass {}", mmin));
}

/* ---------------------------------------------------------------------- */

void FixWallDisk::setup(int vflag)
{
  post_force(vflag);
}

void FixWallDisk::min_setup(int vflag)
{
  post_force(vflag);
}

void FixWallDisk::min_post_force(int vflag)
{
  post_force(vflag);
}

/* ---------------------------------------------------------------------- */

void FixWallDisk::post_force(int /*vflag*/)
{
  if (has_lo && has_hi)
    wall_contacts<1, 1>();
  else if (has_lo)
    wall_contacts<1, 0>();
  else
    wall_contacts<0, 1>();
}

/* ----------------------------------------------------------------------
   every atom of the group against its nearer wall: fix wall/gran's
   expressions (r = sqrt(dy^2), n = dy / r, as it computes them, so that
   the force is its force to the last bit), and this rank's sums
------------------------------------------------------------------------- */

template <int LO, int HI> void FixWallDisk::wall_contacts()
{
  const double *_noalias const x = atom->x[0];
  const double *_noalias const v = atom->v[0];
  double *_noalias const f = atom->f[0];
  const double *_noalias const radius = atom->radius;
  const int *const mask = atom->mask;
  const int nlocal = atom->nlocal;
  const double ylo = lo;
  const double yhi = hi;

  double force_lo = 0.0, force_hi = 0.0, count_lo = 0.0, count_hi = 0.0, energy = 0.0;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    // the signed distance from the nearer wall (wall/gran's rule)
    const double y = x[3 * i + 1];
    double dy;
    bool lower;
    if (LO && HI) {
      const double del1 = y - ylo;
      const double del2 = yhi - y;
      lower = del1 < del2;
      dy = lower ? del1 : -del2;
    } else if (LO) {
      lower = true;
      dy = y - ylo;
    } else {
      lower = false;
      dy = -(yhi - y);
    }
    const double rsq = dy * dy;
    const double rad = radius[i];
    if (rsq > rad * rad) continue;

    // a contact: F = kn delta - gamma vnn along n = dy / r (a centre on the
    // plane, r = 0, is pushed to the wall's side, where wall/gran's n is NaN)
    const double r = sqrt(rsq);
    const double rinv = 1.0 / r;
    const double ny = r > 0.0 ? dy * rinv : (lower ? 1.0 : -1.0);
    const double vnnr = v[3 * i + 1] * ny;
    const double delta = rad - r;
    const double fntot = kn * delta + (-gamma * vnnr);
    const double fy = ny * fntot;
    f[3 * i + 1] += fy;

    // the force on the wall is the reaction, -fy
    if (lower) {
      force_lo -= fy;
      count_lo += 1.0;
    } else {
      force_hi -= fy;
      count_hi += 1.0;
    }
    energy += 0.5 * kn * delta * delta;
  }
  local[FORCE_LO] = force_lo;
  local[FORCE_HI] = force_hi;
  local[NCONTACT_LO] = count_lo;
  local[NCONTACT_HI] = count_hi;
  local[NOUTPUT] = energy;
  reduced = 0;
}

/* ----------------------------------------------------------------------
   the sums over the ranks, once per force evaluation (only when an output
   is asked for: a step without output reduces nothing)
------------------------------------------------------------------------- */

void FixWallDisk::reduce()
{
  if (reduced) return;
  MPI_Allreduce(local, total, NOUTPUT + 1, MPI_DOUBLE, MPI_SUM, world);
  reduced = 1;
}

/* ----------------------------------------------------------------------
   the elastic energy of the wall contacts, sum kn delta^2 / 2
------------------------------------------------------------------------- */

double FixWallDisk::compute_scalar()
{
  reduce();
  return total[NOUTPUT];
}

/* ----------------------------------------------------------------------
   [1] [2] the force of the atoms on the lower and the upper wall, along y
   (the reaction to the force the wall applies: a bed resting on a floor
   pushes it down, f_ID[1] < 0); [3] [4] the number of atoms touching each
------------------------------------------------------------------------- */

double FixWallDisk::compute_vector(int n)
{
  reduce();
  return total[n];
}

/* ----------------------------------------------------------------------
   the contact law (dim 0): "kn" (force/distance), "gamma" (force/velocity),
   as fix wall/lid's extract("kn"); "lo", "hi" the walls' heights
------------------------------------------------------------------------- */

void *FixWallDisk::extract(const char *name, int &dim)
{
  dim = 0;
  if (strcmp(name, "kn") == 0) return &kn;
  if (strcmp(name, "gamma") == 0) return &gamma;
  if (strcmp(name, "lo") == 0) return has_lo ? &lo : nullptr;
  if (strcmp(name, "hi") == 0) return has_hi ? &hi : nullptr;
  return nullptr;
}
