/* ----------------------------------------------------------------------
   sandswim - swimmers in granular media
   fix swimmer: its keywords and every check of its input (docs/
   fix_swimmer.rst, "Restrictions"): the arguments, init (the group, the
   other swimmers, the box, the neighbor settings, the pair cutoffs), the
   timestep against the bond and the swimmer-grain contact, and the first
   run's start (the disks' diameters, the bond's length, grains overlapping
   the disks, the gap to fix wall/lid)
------------------------------------------------------------------------- */

#include "fix_swimmer.h"
#include "fix_wall_lid.h"

#include "contact.h"
#include "contact_time.h"
#include "paper.h"
#include "stroke.h"
#include "style_args.h"
#include "swimmer_geometry.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "group.h"
#include "modify.h"
#include "neighbor.h"
#include "pair.h"
#include "update.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <utility>
#include <vector>

using namespace LAMMPS_NS;
using sandswim::dot3;
using sandswim::MinimumImage;
using sandswim::StrokeParams;
using sandswim::SwimmerMass;

namespace {

constexpr double BOND_WARN_FRACTION = 0.1;     // warn above this fraction of 2/omega
constexpr double MIN_STEPS_PER_PHASE = 4.0;    // a phase of fewer timesteps is refused
constexpr double CUTOFF_WARN_FACTOR = 1.05;    // warn if disk pair cutoffs exceed the bed's by more
// the first run's start: a bond length off L0 by more than this fraction
// warns; beyond this factor outside [L0-, L0+] it is refused
constexpr double BOND_START_WARN = 0.05;
constexpr double BOND_START_FACTOR = 1.5;
// a grain overlapping a disk at the start by more than this fraction of its
// diameter warns (a loaded contact of the medium preset: about 3 %)
constexpr double OVERLAP_WARN_FRACTION = 0.05;
// a disk diameter this close to the stroke's start shape (relative) matches it
constexpr double DIAMETER_MATCH = 1.0e-6;
// swimmer-grain stiffness when kn is not given: kn_swimmer of the medium
// preset (potentials/medium.lmp), not a number of the paper
constexpr double DEFAULT_KN = 1.0e4;
constexpr double NOT_SET = std::numeric_limits<double>::quiet_NaN();

// the documented aliases of the canonical keywords (one name per concept in
// both engines: the canonical ones are the EDMD scene keys)
constexpr std::pair<const char *, const char *> ALIASES[] = {{"K", "bond_k"},
                                                             {"density", "swimmer_density"},
                                                             {"mass", "swimmer_mass"},
                                                             {"restitution", "restitution_swimmer"},
                                                             {"file", "strokes"}};

}    // namespace

/* ----------------------------------------------------------------------
   fix ID group swimmer dplus D period T [keyword value ...]
------------------------------------------------------------------------- */

void FixSwimmer::parse_args(int narg, char **arg)
{
  dplus = period = -1.0;
  dminus_set = lminus_set = lplus_set = NOT_SET;
  deflate = 1.0;
  bond_k = sandswim::PaperDefaults::BOND_K;
  density = sandswim::PaperDefaults::SWIMMER_DENSITY;
  kn = DEFAULT_KN;
  restitution = sandswim::PaperDefaults::SWIMMER_RESTITUTION;
  mass_rule = SwimmerMass::AREA;
  start_time = 0.0;
  start_set = 0;
  anterior_tag = 0;
  posterior_tag = 0;
  sandswim::StyleArgs args(lmp, "Fix swimmer");
  int iarg = 3;
  while (iarg < narg) {
    const std::string key = arg[iarg];
    if (iarg + 1 >= narg) error->all(FLERR, "Fix swimmer: keyword {} needs a value", key);
    const char *val = arg[iarg + 1];
    std::string name = key;
    for (const auto &alias : ALIASES)
      if (key == alias.first) name = alias.second;

    // a keyword (or its alias) once only; a finite number for this keyword
    args.once(name, key, val);
    auto finite = [&]() {
      return args.finite(key, val);
    };
    auto positive = [&]() {
      const double v = finite();
      if (!(v > 0.0)) error->all(FLERR, "Fix swimmer: {} {} must be positive", key, v);
      return v;
    };
    if (name == "dplus") {
      dplus = positive();
    } else if (name == "period") {
      period = positive();
    } else if (name == "dminus") {
      dminus_set = positive();
    } else if (name == "lminus") {
      lminus_set = positive();
    } else if (name == "lplus") {
      lplus_set = positive();
    } else if (name == "bond_k") {
      bond_k = positive();
    } else if (name == "swimmer_density") {
      density = positive();
    } else if (name == "swimmer_mass") {
      SwimmerMass rule;
      if (!sandswim::parse_swimmer_mass(val, rule))
        error->all(FLERR, "Fix swimmer: {} {} must be area or fixed", key, val);
      mass_rule = rule;
    } else if (name == "deflate") {
      deflate = finite();
      if (!(deflate > 0.0 && deflate <= 1.0))
        error->all(FLERR, "Fix swimmer: deflate {} must be in (0, 1]", deflate);
    } else if (name == "anterior") {
      anterior_tag = utils::tnumeric(FLERR, val, false, lmp);
      if (anterior_tag <= 0)
        error->all(FLERR, "Fix swimmer: anterior {} must be a positive atom ID", anterior_tag);
    } else if (name == "posterior") {
      posterior_tag = utils::tnumeric(FLERR, val, false, lmp);
      if (posterior_tag <= 0)
        error->all(FLERR, "Fix swimmer: posterior {} must be a positive atom ID", posterior_tag);
    } else if (name == "kn") {
      kn = positive();
    } else if (name == "restitution_swimmer") {
      restitution = utils::numeric(FLERR, val, false, lmp);
      const std::string why = sandswim::restitution_problem(key, restitution);
      if (!why.empty()) error->all(FLERR, "Fix swimmer: {}", why);
    } else if (name == "strokes") {
      delete[] filename;
      filename = utils::strdup(val);
    } else if (name == "start") {
      start_time = finite();
      start_set = 1;
    } else {
      error->all(FLERR, "Fix swimmer: unknown keyword {}", key);
    }
    iarg += 2;
  }

  if (!args.has("dplus")) error->all(FLERR, "Fix swimmer: dplus is required");
  if (!args.has("period")) error->all(FLERR, "Fix swimmer: period is required");
}

/* ---------------------------------------------------------------------- */

void FixSwimmer::init()
{
  if (utils::strmatch(update->integrate_style, "^respa"))
    error->all(FLERR, "Fix swimmer does not support run_style respa");
  if (domain->triclinic) error->all(FLERR, "Fix swimmer requires an orthogonal simulation box");

  // the group still holds our two disks
  check_disk_count();
  find_local();
  int found[NDISK] = {ilocal[0] >= 0 ? 1 : 0, ilocal[1] >= 0 ? 1 : 0}, found_all[NDISK];
  MPI_Allreduce(found, found_all, NDISK, MPI_INT, MPI_SUM, world);
  for (int d = 0; d < NDISK; d++)
    if (found_all[d] != 1)
      error->all(FLERR, "Fix swimmer: disk atom {} is not in group {}", tags[d],
                 group->names[igroup]);

  // every other swimmer: its disks are not grains; the earlier fix's law governs
  delete[] other;
  delete[] other_law_mine;
  nother = 0;
  for (int i = 0; i < modify->nfix; i++)
    if (modify->fix[i] != this && strcmp(modify->fix[i]->style, "swimmer") == 0) nother++;
  other = new FixSwimmer *[nother > 0 ? nother : 1];
  other_law_mine = new int[nother > 0 ? nother : 1];
  skipbits = groupbit;
  resume_capture = 1;    // unless an earlier swimmer fix does
  int me_index = modify->find_fix(id);
  int n = 0;
  for (int i = 0; i < modify->nfix; i++) {
    if (modify->fix[i] == this || strcmp(modify->fix[i]->style, "swimmer") != 0) continue;
    auto fs = dynamic_cast<FixSwimmer *>(modify->fix[i]);
    if (!fs)
      error->all(FLERR, "Fix swimmer: fix {} has style swimmer but another class",
                 modify->fix[i]->id);
    if (fs->igroup == igroup)
      error->all(FLERR, "Fix swimmer: group {} is already driven by fix {}", group->names[igroup],
                 fs->id);
    for (int d = 0; d < NDISK; d++)
      for (int e = 0; e < NDISK; e++)
        if (fs->tags[e] == tags[d])
          error->all(FLERR, "Fix swimmer: atom {} is a disk of fix {} and of fix {}", tags[d], id,
                     fs->id);
    other[n] = fs;
    other_law_mine[n] = me_index < i ? 1 : 0;
    if (i < me_index) resume_capture = 0;
    skipbits |= fs->groupbit;
    n++;
  }

  add_exclusion();
  const std::string odd = params().warning();
  if (!odd.empty() && comm->me == 0) error->warning(FLERR, "Fix swimmer: " + odd);
  check_timestep();
  if (comm->me == 0 && !displacement_bounded())
    error->warning(FLERR,
                   "Fix swimmer: neigh_modify every {} delay {} check {} once {} include {} "
                   "bounds no atom's displacement between reneighborings, so every local "
                   "grain is searched every step; neigh_modify every 1 delay 0 check yes "
                   "once no include all makes it cheap",
                   neighbor->every, neighbor->delay, neighbor->dist_check ? "yes" : "no",
                   neighbor->build_once ? "yes" : "no", group->names[neighbor->includegroup]);
  if (filename && comm->me == 0 && !stroke_file) open_file();

  // geometry: one image per contact and per bond in periodic directions
  const int nlocal = atom->nlocal;
  double rmax = 0.0;
  double mmin = std::numeric_limits<double>::max();
  int *type = atom->type;
  const int ntypes = atom->ntypes;
  std::vector<int> type_shared(ntypes + 1, 0), type_disk(ntypes + 1, 0), all_shared(ntypes + 1),
      all_disk(ntypes + 1);
  for (int i = 0; i < nlocal; i++) {
    if (atom->mask[i] & skipbits) {
      type_disk[type[i]] = 1;
    } else {
      rmax = MAX(rmax, atom->radius[i]);
      if (atom->radius[i] > 0.0) mmin = MIN(mmin, atom->rmass[i]);
      type_shared[type[i]] = 1;
    }
  }
  double rmax_all, mmin_all;
  MPI_Allreduce(&rmax, &rmax_all, 1, MPI_DOUBLE, MPI_MAX, world);
  MPI_Allreduce(&mmin, &mmin_all, 1, MPI_DOUBLE, MPI_MIN, world);
  grain_mass_min = mmin_all < std::numeric_limits<double>::max() ? mmin_all : 0.0;
  check_contact_timestep();
  MPI_Allreduce(type_shared.data(), all_shared.data(), ntypes + 1, MPI_INT, MPI_MAX, world);
  MPI_Allreduce(type_disk.data(), all_disk.data(), ntypes + 1, MPI_INT, MPI_MAX, world);
  const int ndim = domain->dimension;
  const char *axis = "xyz";
  for (int k = 0; k < ndim; k++) {
    if (!domain->periodicity[k]) continue;
    const double need = params().dplus + 2.0 * rmax_all;
    if (domain->prd[k] <= need)
      error->all(FLERR,
                 "Fix swimmer: periodic box length {} along {} must exceed {} (dplus plus "
                 "the largest grain diameter)",
                 domain->prd[k], axis[k], need);
  }

  // the disks must not size the bed's neighbor bins (warnings only)
  if (comm->me == 0 && force->pair && force->pair->cutsq) {
    double cut_bed = 0.0;
    for (int i = 1; i <= ntypes; i++)
      for (int j = 1; j <= ntypes; j++)
        if (!all_disk[i] && !all_disk[j]) cut_bed = MAX(cut_bed, force->pair->cutsq[i][j]);
    cut_bed = sqrt(cut_bed);
    for (int t = 1; t <= ntypes; t++) {
      if (!all_disk[t]) continue;
      if (all_shared[t]) {
        error->warning(FLERR,
                       "Fix swimmer: disk atom type {} is shared with atoms that are not "
                       "swimmer disks; the pair style sizes its neighbor bins from the disk "
                       "radius: give the disks their own atom type",
                       t);
        continue;
      }
      double cut_disk = 0.0;
      for (int j = 1; j <= ntypes; j++) cut_disk = MAX(cut_disk, force->pair->cutsq[t][j]);
      cut_disk = sqrt(cut_disk);
      if (cut_bed > 0.0 && cut_disk > CUTOFF_WARN_FACTOR * cut_bed)
        error->warning(FLERR,
                       "Fix swimmer: pair cutoff {} of disk atom type {} exceeds the "
                       "bed's largest cutoff {} and inflates the neighbor bins; set e.g. "
                       "pair_coeff * {} ... cutoff {} (the fix owns these contacts)",
                       cut_disk, t, cut_bed, t, cut_bed);
    }
  }
}

/* ----------------------------------------------------------------------
   velocity Verlet on the bond: error past dt = 2/omega, warning above a fraction
   omega = sqrt(K/mu), mu the reduced mass of the lightest disk pair
------------------------------------------------------------------------- */

void FixSwimmer::check_timestep()
{
  if (!(update->dt > 0.0))
    error->all(FLERR, "Fix swimmer: timestep {} must be positive", update->dt);
  const StrokeParams &p = params();
  const SwimmerMass rule = mass_rule;
  const int dim = domain->dimension;
  double mu;
  if (rule == SwimmerMass::FIXED)
    mu = sandswim::effective_mass(sandswim::swimmer_disk_mass(rule, density, p, 0, p.dminus, dim),
                                  sandswim::swimmer_disk_mass(rule, density, p, 1, p.dplus, dim));
  else
    mu = 0.5 * sandswim::swimmer_disk_mass(rule, density, p, 0, p.dminus, dim);
  // each phase of the stroke spans several steps (a step is booked to the
  // phase of its midpoint; a shorter phase would be skipped)
  if (p.period < MIN_STEPS_PER_PHASE * update->dt)
    error->all(FLERR,
               "Fix swimmer: period {} is shorter than {} timesteps of {}: each phase of the "
               "stroke needs several steps",
               p.period, MIN_STEPS_PER_PHASE, update->dt);
  // the bond must follow the stroke (model: stroke.h, both engines)
  const sandswim::BondFollow follow = sandswim::bond_follow(bond_k, mu, p.period);
  if (follow.refused()) error->all(FLERR, "Fix swimmer: " + follow.text(bond_k, mu));
  if (follow.lagging() && comm->me == 0)
    error->warning(FLERR, "Fix swimmer: " + follow.text(bond_k, mu));
  const double omega = sqrt(bond_k / mu);
  const double limit = 2.0 / omega;
  const double dt = update->dt;
  if (dt >= limit)
    error->all(FLERR,
               "Fix swimmer: timestep {} exceeds the bond's stability limit {} "
               "(2/omega, omega = sqrt(K/mu), K = {}, mu = {})",
               dt, limit, bond_k, mu);
  if (dt > BOND_WARN_FRACTION * limit && comm->me == 0)
    error->warning(FLERR,
                   "Fix swimmer: timestep {} is more than {}% of the bond's stability "
                   "limit {} (2/omega, omega = sqrt(K/mu), K = {}, mu = {})",
                   dt, 100.0 * BOND_WARN_FRACTION, limit, bond_k, mu);
}

/* ----------------------------------------------------------------------
   velocity Verlet on the swimmer-grain contact, as on the bond: error past
   dt = 2/omega, omega = sqrt(kn/meff), warning below MIN_STEPS_PER_CONTACT
   steps per contact time (the shared check of contact_time.h), meff of the
   lightest disk (at D-) and the lightest grain
------------------------------------------------------------------------- */

void FixSwimmer::check_contact_timestep()
{
  if (!(grain_mass_min > 0.0)) return;
  const StrokeParams &p = params();
  const double mdisk =
      sandswim::swimmer_disk_mass(mass_rule, density, p, 0, p.dminus, domain->dimension);
  const double meff = sandswim::effective_mass(mdisk, grain_mass_min);
  const std::string masses =
      fmt::format("of the lightest disk, mass {}, and the lightest grain, mass {}", mdisk,
                  grain_mass_min);
  const sandswim::ContactTimestep c = sandswim::contact_timestep(kn, eta, meff, update->dt);
  // a contact that outlasts a phase of the stroke pushes nothing: the grains
  // sink into the disks (kn far too soft for the stroke)
  if (!(c.contact_time <= p.period))
    error->all(FLERR,
               "Fix swimmer: the swimmer-grain contact time {} (kn = {}, meff = {} {}) is longer "
               "than a phase T = {}: the disks cannot push the grains within a phase; use kn "
               "of at least {} (the preset's kn_swimmer)",
               c.contact_time, kn, meff, masses, p.period,
               kn * (c.contact_time / p.period) * (c.contact_time / p.period));
  sandswim::report_contact_timestep(lmp, c, "Fix swimmer", "swimmer-grain contact", masses);
}

/* ----------------------------------------------------------------------
   the first run's start (not a restart): the diameters the data file gave
   the disks against the stroke's start shape (the fix sets them anyway)
------------------------------------------------------------------------- */

void FixSwimmer::check_start_shape(const double *given)
{
  const char *role[NDISK] = {"anterior", "posterior"};
  const StrokeParams &p = params();
  if (comm->me == 0)
    for (int d = 0; d < NDISK; d++) {
      const double want = diam_now[d];
      if (fabs(given[d] - want) <= DIAMETER_MATCH * want) continue;
      const char *name = want == p.dminus ? "D-" : (want == p.dplus ? "D+" : "D");
      error->warning(FLERR,
                     "Fix swimmer: atom {} ({} disk) has diameter {}, the stroke starts it at "
                     "{} {}; the fix sets {} at setup",
                     tags[d], role[d], given[d], name, want, want);
    }
}

/* ----------------------------------------------------------------------
   the first run's start: the bond's length against its natural length now
   (a warning) and against the stroke's range [L0-, L0+] (an error beyond a
   factor BOND_START_FACTOR)
------------------------------------------------------------------------- */

void FixSwimmer::check_start_bond()
{
  const StrokeParams &p = params();
  double del[3];
  for (int k = 0; k < 3; k++) del[k] = disk[0].x[k] - disk[1].x[k];
  MinimumImage(domain).apply(del);
  const double distance = sqrt(dot3(del, del));
  const double l0 = l0_now;
  if (distance > BOND_START_FACTOR * p.lplus || distance < p.lminus / BOND_START_FACTOR)
    error->all(FLERR,
               "Fix swimmer: disks {} and {} start {} apart, the bond's natural length is "
               "L0- {} at the start (L0+ {}); a start outside [L0-/{}, {} L0+] is refused: "
               "place the disks L0- apart",
               tags[0], tags[1], distance, p.lminus, p.lplus, BOND_START_FACTOR, BOND_START_FACTOR);
  if (fabs(distance - l0) > BOND_START_WARN * l0 && comm->me == 0)
    error->warning(FLERR,
                   "Fix swimmer: disks {} and {} start {} apart, {}% off the bond's natural "
                   "length {} at the start (L0- {}): the bond's tension K (L - L0) = {} "
                   "pulls them to it within a few bond periods",
                   tags[0], tags[1], distance, 100.0 * fabs(distance - l0) / l0, l0, p.lminus,
                   bond_k * (distance - l0));
}

/* ----------------------------------------------------------------------
   the first run's start: grains overlapping a disk of the start shape by
   more than OVERLAP_WARN_FRACTION of their diameter (a warning: a soft
   contact pushes them out, releasing kn delta^2/2 each)
------------------------------------------------------------------------- */

void FixSwimmer::check_start_overlaps()
{
  double **x = atom->x;
  const double *radius = atom->radius;
  const int *mask = atom->mask;
  const tagint *tag = atom->tag;
  const int nlocal = atom->nlocal;
  const MinimumImage image(domain);

  // local count, and the deepest relative overlap with its grain, disk and depth
  double count = 0.0, deepest = 0.0, depth = 0.0, grain = 0.0, which = 0.0, energy = 0.0;
  for (int j = 0; j < nlocal; j++) {
    if ((mask[j] & skipbits) || radius[j] <= 0.0) continue;
    for (int d = 0; d < NDISK; d++) {
      double del[3] = {x[j][0] - disk[d].x[0], x[j][1] - disk[d].x[1], x[j][2] - disk[d].x[2]};
      image.apply(del);
      const double delta = disk[d].radius + radius[j] - sqrt(dot3(del, del));
      const double relative = delta / (2.0 * radius[j]);
      if (relative <= OVERLAP_WARN_FRACTION) continue;
      count += 1.0;
      energy += 0.5 * kn * delta * delta;
      if (relative > deepest) {
        deepest = relative;
        depth = delta;
        grain = static_cast<double>(tag[j]);
        which = static_cast<double>(d);
      }
    }
  }
  double sums[2] = {count, energy}, sums_all[2], deepest_all;
  MPI_Allreduce(sums, sums_all, 2, MPI_DOUBLE, MPI_SUM, world);
  if (sums_all[0] == 0.0) return;
  MPI_Allreduce(&deepest, &deepest_all, 1, MPI_DOUBLE, MPI_MAX, world);
  double best[3] = {0.0, 0.0, 0.0}, best_all[3];
  if (deepest == deepest_all) {
    best[0] = depth;
    best[1] = grain;
    best[2] = which;
  }
  MPI_Allreduce(best, best_all, 3, MPI_DOUBLE, MPI_MAX, world);
  const int d = static_cast<int>(best_all[2]);
  if (comm->me == 0)
    error->warning(FLERR,
                   "Fix swimmer: {} grains overlap the disks at the start by more than {}% of "
                   "their diameter (elastic energy {}); the deepest, atom {}, overlaps {} disk "
                   "{} (diameter {}) by {}, {}% of the grain's diameter: carve the disks' holes in "
                   "the bed at the start shape (D_A {}, D_P {})",
                   static_cast<bigint>(sums_all[0]), 100.0 * OVERLAP_WARN_FRACTION, sums_all[1],
                   static_cast<tagint>(best_all[1]), d == 0 ? "the anterior" : "the posterior",
                   tags[d], diam_now[d], best_all[0], 100.0 * deepest_all, diam_now[0],
                   diam_now[1]);
}

/* ----------------------------------------------------------------------
   with fix wall/lid: D+ must fit between the floor (the box bottom) and the
   lid, or the inflating disk drives grains through the lid
------------------------------------------------------------------------- */

void FixSwimmer::check_lid_gap()
{
  const char *axis_name = "xyz";
  for (int i = 0; i < modify->nfix; i++) {
    auto lid = dynamic_cast<FixWallLid *>(modify->fix[i]);
    if (!lid) continue;
    const int axis = lid->vertical_axis();
    const double height = lid->start_height();
    const double gap = height - domain->boxlo[axis];
    if (params().dplus >= gap)
      error->all(FLERR,
                 "Fix swimmer: dplus {} does not fit between the floor (the box bottom, {} {}) "
                 "and the lid of fix {} at {} {}: the gap {} must exceed dplus",
                 params().dplus, axis_name[axis], domain->boxlo[axis], lid->id, axis_name[axis],
                 height, gap);
  }
}

/* ---------------------------------------------------------------------- */

void FixSwimmer::reset_dt()
{
  check_timestep();
  check_contact_timestep();
}

/* ----------------------------------------------------------------------
   the group holds the swimmer's two disks, no more, no fewer
------------------------------------------------------------------------- */

void FixSwimmer::check_disk_count()
{
  const bigint count = group->count(igroup);
  if (count != NDISK)
    error->all(FLERR,
               "Fix swimmer: group {} holds {} atoms, needs exactly 2 (the anterior and "
               "posterior disk)",
               group->names[igroup], count);
}
