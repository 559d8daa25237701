/* ----------------------------------------------------------------------
   sandswim - swimmers in granular media
   fix wall/lid: the heavy top wall of Shimada et al., "Swimming in
   granular media" ("a rigid and horizontal wall with specular reflection
   on the top with line density rho_wall = 100").

   The lid is a plane normal to the vertical axis (y in 2D, z in 3D) with
   one degree of freedom, its height.  It touches every finite-size atom of
   the group from above with the Hooke law of src/model/contact.h, at the
   atom's radius of this step, and moves by velocity Verlet in step with
   LAMMPS' own integrator:
     initial_integrate  v += dt/2 F/M ; h += dt v
     post_force         contacts at the new positions -> F
     final_integrate    v += dt/2 F/M
   One MPI_Allreduce per step sums the contact force, energy and counts.
------------------------------------------------------------------------- */

#include "fix_wall_lid.h"

#include "contact.h"
#include "contact_time.h"
#include "paper.h"
#include "restart_fields.h"
#include "style_args.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "group.h"
#include "input.h"
#include "modify.h"
#include "update.h"
#include "variable.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

using namespace LAMMPS_NS;
using namespace FixConst;

static constexpr double DEFAULT_DENSITY = sandswim::PaperDefaults::LID_LINE_DENSITY;
// restart data: 1 = [version, field count, height, velocity, dissipated, height set]
// (before: the four fields alone, which this version refuses)
static constexpr double RESTART_VERSION = 1.0;
static constexpr double BIG_TOP = 1.0e300;    // "no atom" marker in max reductions

/* ---------------------------------------------------------------------- */

FixWallLid::FixWallLid(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), pressure_str(nullptr), gravity_id(nullptr), gvec(nullptr)
{
  restart_global = 1;
  scalar_flag = 1;
  vector_flag = 1;
  size_vector = NOUTPUT;
  global_freq = 1;
  extscalar = 1;
  extvector = -1;
  energy_global_flag = 1;
  // fix_modify virial yes adds the lid's contact forces to the virial
  // (pressure and stress/atom), as the stock walls do; off by default
  virial_global_flag = virial_peratom_flag = 1;

  // energies and forces are extensive, the rest intensive
  extlist = new int[NOUTPUT];
  for (int m = 0; m < NOUTPUT; m++) extlist[m] = 0;
  extlist[CONTACT_FORCE] = extlist[KINETIC] = extlist[POTENTIAL] = 1;
  extlist[CONTACT_ENERGY] = extlist[DISSIPATED] = extlist[TOTAL_ENERGY] = 1;
  extlist[APPLIED_FORCE] = 1;

  mode = DYNAMIC;
  axis = domain->dimension == 2 ? 1 : 2;
  kn = 0.0;
  restitution = 1.0;    // the paper's lid reflects specularly: elastic
  eta = 0.0;
  density = DEFAULT_DENSITY;
  area = mass = 0.0;
  height = velocity = 0.0;
  height_set = 0;
  warned_far = 0;
  pressure = 0.0;
  pressure_var = -1;
  gravity_source = GRAVITY_AUTO;
  gravity_value = 0.0;
  force_contact = force_applied = energy_contact = energy_dissipated = ncontact = 0.0;
  drag = force_drag = 0.0;
  dtv = dtf = 0.0;

  // parse keywords
  sandswim::StyleArgs args(lmp, "Fix wall/lid");
  int iarg = 3;
  while (iarg < narg) {
    const std::string key = arg[iarg];
    if (iarg + 1 >= narg) error->all(FLERR, "Fix wall/lid: keyword {} needs a value", key);
    const char *value = arg[iarg + 1];
    args.once(key, value);
    if (key == "kn") {
      kn = args.finite(key, value);
      if (!(kn > 0.0)) error->all(FLERR, "Fix wall/lid: kn {} must be positive", kn);
      iarg += 2;
    } else if (key == "density") {
      density = args.finite(key, value);
      if (!(density > 0.0)) error->all(FLERR, "Fix wall/lid: density {} must be positive", density);
      iarg += 2;
    } else if (key == "restitution") {
      restitution = utils::numeric(FLERR, value, false, lmp);
      const std::string why = sandswim::restitution_problem(key, restitution);
      if (!why.empty()) error->all(FLERR, "Fix wall/lid: {}", why);
      iarg += 2;
    } else if (key == "height") {
      height = args.finite(key, value);
      height_set = 1;
      iarg += 2;
    } else if (key == "damp") {
      drag = args.finite(key, value);
      if (!(drag >= 0.0)) error->all(FLERR, "Fix wall/lid: damp {} must not be negative", drag);
      iarg += 2;
    } else if (key == "velocity") {
      velocity = args.finite(key, value);
      iarg += 2;
    } else if (key == "mode") {
      const std::string m = value;
      if (m == "dynamic") {
        mode = DYNAMIC;
        iarg += 2;
      } else if (m == "fixed") {
        mode = FIXED;
        iarg += 2;
      } else if (m == "pressure") {
        if (iarg + 2 >= narg) error->all(FLERR, "Fix wall/lid: mode pressure needs a value P");
        mode = PRESSURE_MODE;
        if (utils::strmatch(arg[iarg + 2], "^v_")) {
          pressure_str = utils::strdup(arg[iarg + 2] + 2);
        } else {
          pressure = args.finite("pressure", arg[iarg + 2]);
          if (!(pressure > 0.0))
            error->all(FLERR, "Fix wall/lid: pressure {} must be positive", pressure);
        }
        iarg += 3;
      } else {
        error->all(FLERR, "Fix wall/lid: unknown mode {}; use dynamic, pressure P or fixed", m);
      }
    } else if (key == "gravity") {
      if (strcmp(value, "auto") == 0) {
        gravity_source = GRAVITY_AUTO;
        iarg += 2;
      } else if (strcmp(value, "fix") == 0) {
        if (iarg + 2 >= narg) error->all(FLERR, "Fix wall/lid: gravity fix needs a fix ID");
        gravity_source = GRAVITY_FIX;
        delete[] gravity_id;
        gravity_id = utils::strdup(arg[iarg + 2]);
        iarg += 3;
      } else {
        gravity_source = GRAVITY_VALUE;
        gravity_value = args.finite(key, value);
        if (!(gravity_value > 0.0))
          error->all(FLERR, "Fix wall/lid: gravity {} must be positive (it acts along -{})",
                     gravity_value, axis == 1 ? "y" : "z");
        iarg += 2;
      }
    } else {
      error->all(FLERR, "Fix wall/lid: unknown keyword {}", key);
    }
  }

  // error checks that need no run
  if (!args.has("kn"))
    error->all(FLERR, "Fix wall/lid: keyword kn is required (the preset's kn_wall)");
  if (args.has("velocity") && mode == FIXED)
    error->all(FLERR,
               "Fix wall/lid: keyword velocity {} cannot be used with mode fixed (a fixed "
               "lid does not move)",
               velocity);
  if (!atom->radius_flag || !atom->rmass_flag)
    error->all(FLERR, "Fix wall/lid requires atom attributes radius and rmass (atom_style sphere)");
  if (domain->periodicity[axis])
    error->all(FLERR,
               "Fix wall/lid: the box is periodic along {}; the lid needs a non-periodic "
               "vertical boundary",
               axis == 1 ? "y" : "z");
  if (height_set && (height < domain->boxlo[axis]))
    error->all(FLERR, "Fix wall/lid: height {} is below the box bottom {}", height,
               domain->boxlo[axis]);
  // a fixed top boundary ('f') loses atoms that reach it: the lid belongs inside
  if (height_set && domain->boundary[axis][1] == 1 && height > domain->boxhi[axis])
    error->all(FLERR,
               "Fix wall/lid: height {} is above the box top {} of a fixed boundary ('f' "
               "along {}): atoms would leave the box before they reach the lid; use a "
               "height inside the box, or a shrink-wrapped top (boundary ... fm ...)",
               height, domain->boxhi[axis], axis == 1 ? "y" : "z");

  eta = sandswim::hooke_eta_for_restitution(restitution);
}

/* ---------------------------------------------------------------------- */

FixWallLid::~FixWallLid()
{
  delete[] pressure_str;
  delete[] gravity_id;
  delete[] extlist;
}

/* ---------------------------------------------------------------------- */

int FixWallLid::setmask()
{
  int mask = 0;
  mask |= INITIAL_INTEGRATE;
  mask |= POST_FORCE;
  mask |= FINAL_INTEGRATE;
  mask |= MIN_POST_FORCE;
  return mask;
}

/* ---------------------------------------------------------------------- */

void FixWallLid::init()
{
  dtv = update->dt;
  dtf = 0.5 * update->dt * force->ftm2v;

  // the lid spans the box across the horizontal directions
  area = domain->xprd;
  if (domain->dimension == 3) area *= domain->yprd;
  mass = density * area;
  if (mode == FIXED) velocity = 0.0;

  // pressure variable
  if (pressure_str) {
    pressure_var = input->variable->find(pressure_str);
    if (pressure_var < 0)
      error->all(FLERR, "Fix wall/lid: variable {} for the pressure does not exist", pressure_str);
    if (!input->variable->equalstyle(pressure_var))
      error->all(FLERR, "Fix wall/lid: variable {} for the pressure is not equal-style",
                 pressure_str);
  }

  // gravity: only mode dynamic uses it
  gvec = nullptr;
  if (mode == DYNAMIC && gravity_source != GRAVITY_VALUE) {
    // the scene's gravity: a fix gravity, or fix nve/disk with its gravity keyword
    auto gives_gravity = [](Fix *f) {
      if (utils::strmatch(f->style, "^gravity")) return true;
      if (strcmp(f->style, "nve/disk") != 0) return false;
      int dim;
      const auto *g = static_cast<const double *>(f->extract("gravity", dim));
      return g && *g > 0.0;
    };
    int ifix = -1;
    if (gravity_source == GRAVITY_FIX) {
      ifix = modify->find_fix(gravity_id);
      if (ifix < 0) error->all(FLERR, "Fix wall/lid: gravity fix {} does not exist", gravity_id);
      if (!gives_gravity(modify->fix[ifix]))
        error->all(FLERR, "Fix wall/lid: fix {} is style {}, not gravity", gravity_id,
                   modify->fix[ifix]->style);
    } else {
      int nfound = 0;
      for (int i = 0; i < modify->nfix; i++)
        if (gives_gravity(modify->fix[i])) {
          if (ifix < 0) ifix = i;
          nfound++;
        }
      if (nfound == 0)
        error->all(FLERR,
                   "Fix wall/lid: mode dynamic needs gravity: define a fix gravity or "
                   "give the keyword gravity G");
      if (nfound > 1)
        error->all(FLERR, "Fix wall/lid: {} fix gravity found; name one with gravity fix ID",
                   nfound);
    }
    int dim;
    gvec = static_cast<double *>(modify->fix[ifix]->extract("gvec", dim));
    if (!gvec)
      error->all(FLERR, "Fix wall/lid: fix {} gives no gravity vector", modify->fix[ifix]->id);
  }
  check_other_lids();
  check_timestep();
}

/* ----------------------------------------------------------------------
   one lid per atom: another fix wall/lid on atoms of this group would put
   two lids on them (each pushing, each loaded by its own weight)
------------------------------------------------------------------------- */

void FixWallLid::check_other_lids()
{
  // each pair once, by the later fix: the earlier is named first
  const int me = modify->find_fix(id);
  for (int i = 0; i < me; i++) {
    Fix *other = modify->fix[i];
    if (strcmp(other->style, style) != 0) continue;
    bigint both = 0;
    for (int k = 0; k < atom->nlocal; k++)
      if ((atom->mask[k] & groupbit) && (atom->mask[k] & other->groupbit)) both++;
    bigint both_all = 0;
    MPI_Allreduce(&both, &both_all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
    if (both_all > 0)
      error->all(FLERR,
                 "Fix wall/lid: fix {} (group {}) and fix {} (group {}) are two lids on the "
                 "same {} atoms: one fix wall/lid per atom",
                 other->id, group->names[other->igroup], id, group->names[igroup], both_all);
  }
}

/* ----------------------------------------------------------------------
   mode dynamic: the gravity the lid falls under must point down the
   vertical axis (an upward one lifts the lid off the bed, a sideways one
   gives it no weight); a horizontal part warns (the lid moves only
   vertically: it feels only the vertical part).  At setup, once every
   fix's init has set its vector
------------------------------------------------------------------------- */

void FixWallLid::check_gravity_direction()
{
  if (mode != DYNAMIC || !gvec) return;
  const char *names = "xyz";
  const std::string vec = fmt::format("({}, {}, {})", gvec[0], gvec[1], gvec[2]);
  if (!(gvec[axis] < 0.0))
    error->all(FLERR,
               "Fix wall/lid: the gravity {} points {} along {}: the lid needs gravity "
               "pointing down (-{}) to rest on the bed; fix gravity ... vector 0 -1 0",
               vec, gvec[axis] > 0.0 ? "up" : "sideways, with no part", names[axis], names[axis]);
  double horizontal = 0.0;
  for (int k = 0; k < 3; k++)
    if (k != axis) horizontal += gvec[k] * gvec[k];
  if (horizontal > 1.0e-12 * gvec[axis] * gvec[axis] && comm->me == 0)
    error->warning(FLERR,
                   "Fix wall/lid: the gravity {} has a horizontal part: the lid moves along "
                   "{} only and feels {} of it; the grains feel all of it",
                   vec, names[axis], gvec[axis]);
}

/* ----------------------------------------------------------------------
   velocity Verlet on the lid-atom contact: error past dt = 2/omega,
   omega = sqrt(kn/meff), warning below MIN_STEPS_PER_CONTACT steps per
   contact time (the shared check of contact_time.h), meff of the lightest atom of
   the group and the lid (the atom's mass alone for a fixed lid)
------------------------------------------------------------------------- */

void FixWallLid::check_timestep()
{
  const double dt = update->dt;
  if (!(dt > 0.0)) error->all(FLERR, "Fix wall/lid: timestep {} must be positive", dt);
  const double mmin = sandswim::lightest_atom_mass(lmp, groupbit);
  if (!(mmin > 0.0)) return;
  const double meff = mode == FIXED ? mmin : sandswim::effective_mass(mmin, mass);
  sandswim::report_contact_timestep(
      lmp, sandswim::contact_timestep(kn, eta, meff, dt), "Fix wall/lid", "lid contact",
      fmt::format("of the lightest atom, mass {}, and the lid", mmin));
}

/* ---------------------------------------------------------------------- */

void FixWallLid::setup(int vflag)
{
  check_gravity_direction();
  start_height();
  check_atoms_below();
  post_force(vflag);
}

/* ----------------------------------------------------------------------
   the lid's height at the start of a run; on the first run without a
   height, the lid rests on the highest atom (fix swimmer asks for it too)
------------------------------------------------------------------------- */

double FixWallLid::start_height()
{
  if (!height_set) {
    double *const *x = atom->x;
    const double *radius = atom->radius;
    const int *mask = atom->mask;
    const int nlocal = atom->nlocal;
    double top = -BIG_TOP;
    for (int i = 0; i < nlocal; i++)
      if ((mask[i] & groupbit) && radius[i] > 0.0) top = std::max(top, x[i][axis] + radius[i]);
    double top_all;
    MPI_Allreduce(&top, &top_all, 1, MPI_DOUBLE, MPI_MAX, world);
    if (top_all == -BIG_TOP)
      error->all(FLERR, "Fix wall/lid: group {} has no finite-size atoms", group->names[igroup]);
    height = top_all;
    height_set = 1;
  }
  return height;
}

/* ---------------------------------------------------------------------- */

void FixWallLid::min_setup(int vflag)
{
  setup(vflag);
}

/* ----------------------------------------------------------------------
   first half kick and drift of the lid
------------------------------------------------------------------------- */

void FixWallLid::initial_integrate(int /*vflag*/)
{
  if (mode == FIXED) return;
  velocity += dtf * (force_contact + force_applied + force_drag) / mass;
  height += dtv * velocity;
}

/* ---------------------------------------------------------------------- */

void FixWallLid::post_force(int vflag)
{
  const int accumulate = update->setupflag ? 0 : 1;
  v_init(vflag);
  lid_contacts(accumulate);
  force_applied = applied_force();

  // optional drag on the lid (bed preparation): -damp M v at the half-step velocity
  force_drag = 0.0;
  if (drag > 0.0 && mode != FIXED) {
    force_drag = -drag * mass * velocity;
    if (accumulate) energy_dissipated -= update->dt * force_drag * velocity;
  }
}

/* ----------------------------------------------------------------------
   during minimization the lid is a wall at its height
------------------------------------------------------------------------- */

void FixWallLid::min_post_force(int vflag)
{
  v_init(vflag);
  lid_contacts(0);
  force_applied = applied_force();
  force_drag = 0.0;
}

/* ----------------------------------------------------------------------
   second half kick
------------------------------------------------------------------------- */

void FixWallLid::final_integrate()
{
  if (mode == FIXED) return;
  velocity += dtf * (force_contact + force_applied + force_drag) / mass;
}

/* ---------------------------------------------------------------------- */

void FixWallLid::reset_dt()
{
  dtv = update->dt;
  dtf = 0.5 * update->dt * force->ftm2v;
  check_timestep();
}

/* ----------------------------------------------------------------------
   contacts of the lid with every finite-size atom of the group, at the
   atom's current radius; one reduction of force, energy, dissipation and
   counts.  accumulate = 0 (setup, minimizer) tallies no dissipation.
------------------------------------------------------------------------- */

void FixWallLid::lid_contacts(int accumulate)
{
  double *const *x = atom->x;
  double *const *v = atom->v;
  double **f = atom->f;
  const double *radius = atom->radius;
  const double *rmass = atom->rmass;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;

  const sandswim::HookeContact contact{kn, eta};
  const double lid_velocity = mode == FIXED ? 0.0 : velocity;

  // local sums: force, elastic energy, dashpot power, contacts, atoms above the lid
  double local[5] = {0.0, 0.0, 0.0, 0.0, 0.0};
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit) || radius[i] <= 0.0) continue;
    const double gap = height - x[i][axis];
    if (gap <= 0.0) {
      local[4] += 1.0;
      continue;
    }
    const double delta = radius[i] - gap;
    if (delta <= 0.0) continue;

    // approach rate of atom and lid; a fixed lid has infinite mass
    const double vn = v[i][axis] - lid_velocity;
    const double meff = mode == FIXED ? rmass[i] : sandswim::effective_mass(rmass[i], mass);
    const double fn = contact.force(delta, vn, meff);
    f[i][axis] -= fn;
    // virial of the contact force about the lid: (-fn) (x - height) = fn gap
    if (evflag) v_tally(axis, i, fn * gap);
    local[0] += fn;
    local[1] += contact.energy(delta);
    local[2] += (fn - kn * delta) * vn;
    local[3] += 1.0;
  }

  double sum[5];
  MPI_Allreduce(local, sum, 5, MPI_DOUBLE, MPI_SUM, world);
  if (sum[4] > 0.0)
    error->all(FLERR,
               "Fix wall/lid: {} atoms at or above the lid at height {} on step {} "
               "(timestep too large for kn, or the lid started below the grains)",
               static_cast<bigint>(sum[4]), height, update->ntimestep);

  force_contact = sum[0];
  energy_contact = sum[1];
  ncontact = sum[3];
  if (accumulate) energy_dissipated += update->dt * sum[2];
}

/* ----------------------------------------------------------------------
   the lid must start above every atom centre of its group
------------------------------------------------------------------------- */

void FixWallLid::check_atoms_below()
{
  double *const *x = atom->x;
  const double *radius = atom->radius;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  double top = -BIG_TOP;
  for (int i = 0; i < nlocal; i++)
    if ((mask[i] & groupbit) && radius[i] > 0.0) top = std::max(top, x[i][axis]);
  double top_all;
  MPI_Allreduce(&top, &top_all, 1, MPI_DOUBLE, MPI_MAX, world);
  if (top_all >= height)
    error->all(FLERR,
               "Fix wall/lid: the lid at height {} is below the grains: an atom centre "
               "is at {} {}",
               height, axis == 1 ? "y" : "z", top_all);
  // legal, but surely a mistake: a lid that starts a box height above the bed
  const double gap = height - top_all;
  if (gap > domain->prd[axis] && !warned_far && comm->me == 0)
    error->warning(FLERR,
                   "Fix wall/lid: the lid at height {} starts {} above the highest atom centre "
                   "({} {}), more than the box height {}: it falls freely before it loads "
                   "the bed (a height typed for another bed?)",
                   height, gap, axis == 1 ? "y" : "z", top_all, domain->prd[axis]);
  warned_far = 1;
}

/* ----------------------------------------------------------------------
   external vertical force on the lid, upward positive
------------------------------------------------------------------------- */

double FixWallLid::applied_force()
{
  if (mode == FIXED) return 0.0;
  if (mode == PRESSURE_MODE) {
    if (pressure_str) {
      modify->clearstep_compute();
      pressure = input->variable->compute_equal(pressure_var);
      modify->addstep_compute(update->ntimestep + 1);
      // zero is no load (a ramp may start there); a negative load would pull the lid up
      if (pressure < 0.0)
        error->all(FLERR,
                   "Fix wall/lid: variable {} for the pressure is {} on step {}; it must "
                   "not be negative",
                   pressure_str, pressure, update->ntimestep);
    }
    return -pressure * area;
  }
  if (gvec) return mass * gvec[axis];
  return -mass * gravity_value;
}

/* ----------------------------------------------------------------------
   potential energy of the applied load, zero at height 0: M g h in mode
   dynamic, P A h in mode pressure (exact for constant g and P)
------------------------------------------------------------------------- */

double FixWallLid::external_potential() const
{
  return -force_applied * height;
}

/* ----------------------------------------------------------------------
   the lid's potential energy: applied load + contact (what fix_modify
   energy yes adds to thermo pe; the kinetic part is vector element 5 and
   the total element 9)
------------------------------------------------------------------------- */

double FixWallLid::compute_scalar()
{
  return external_potential() + energy_contact;
}

/* ---------------------------------------------------------------------- */

double FixWallLid::compute_vector(int n)
{
  const double kinetic = 0.5 * force->mvv2e * mass * velocity * velocity;
  switch (n) {
    case HEIGHT:
      return height;
    case VELOCITY:
      return velocity;
    case CONTACT_FORCE:
      return force_contact;
    case PRESSURE:
      return area > 0.0 ? force_contact / area : 0.0;
    case KINETIC:
      return kinetic;
    case POTENTIAL:
      return external_potential();
    case CONTACT_ENERGY:
      return energy_contact;
    case DISSIPATED:
      return energy_dissipated;
    case TOTAL_ENERGY:
      return kinetic + external_potential() + energy_contact;
    case NCONTACT:
      return ncontact;
    case MASS:
      return mass;
    case APPLIED_FORCE:
      return force_applied;
    default:
      return 0.0;
  }
}

/* ----------------------------------------------------------------------
   every field a restart file stores, in one order (restart_fields.h)
------------------------------------------------------------------------- */

template <class V> void FixWallLid::visit_restart(V &&v)
{
  v(height);
  v(velocity);
  v(energy_dissipated);
  v(height_set);
}

/* ----------------------------------------------------------------------
   the lid's state survives write_restart / read_restart
------------------------------------------------------------------------- */

void FixWallLid::write_restart(FILE *fp)
{
  const std::vector<double> list = sandswim::restart_pack(RESTART_VERSION, [this](auto &v) {
    visit_restart(v);
  });
  if (comm->me == 0) {
    const int size = static_cast<int>(list.size() * sizeof(double));
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(list.data(), sizeof(double), list.size(), fp);
  }
}

/* ---------------------------------------------------------------------- */

void FixWallLid::restart(char *buf)
{
  auto fields = [this](auto &v) {
    visit_restart(v);
  };
  const std::string why = sandswim::restart_problem(buf, RESTART_VERSION, fields);
  if (!why.empty()) error->all(FLERR, "Fix wall/lid {}: {}", id, why);
  sandswim::restart_unpack(buf, fields);
  if (comm->me == 0)
    utils::logmesg(lmp, "fix wall/lid {}: restored height {} velocity {}\n", id, height, velocity);
}

/* ---------------------------------------------------------------------- */

void *FixWallLid::extract(const char *name, int &dim)
{
  dim = 0;
  if (strcmp(name, "height") == 0) return &height;
  if (strcmp(name, "velocity") == 0) return &velocity;
  if (strcmp(name, "mass") == 0) return &mass;
  if (strcmp(name, "kn") == 0) return &kn;
  if (strcmp(name, "force") == 0) return &force_contact;
  return nullptr;
}
