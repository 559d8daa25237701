/* ----------------------------------------------------------------------
   sandswim - swimmers in granular media
   fix swimmer: see fix_swimmer.h and docs/fix_swimmer.rst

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
#include "fix_wall_lid.h"

#include "contact.h"
#include "contact_time.h"
#include "ledger.h"
#include "outputs.h"
#include "paper.h"
#include "restart_fields.h"
#include "style_args.h"
#include "stroke.h"
#include "stroke_file.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "group.h"
#include "memory.h"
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
using namespace FixConst;
using sandswim::StrokeParams;
using sandswim::SwimmerMass;

namespace {

// restart data: 2 = one table of fields (visit_restart), the ledger's included
constexpr double RESTART_VERSION = 2.0;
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

double dot3(const double *a, const double *b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* ----------------------------------------------------------------------
   the orthogonal minimum image, one period at most (every position is
   within a box length of the box): the one rule of every site (candidate
   lists, contacts, the bond's step, the disks' roles); inline, so the
   contact loop tests one flag and two bounds per component
------------------------------------------------------------------------- */

struct MinimumImage {
  int periodic[3];
  double prd[3], half[3];

  explicit MinimumImage(const Domain *domain) :
      periodic{domain->xperiodic, domain->yperiodic,
               domain->dimension == 3 ? domain->zperiodic : 0},
      prd{domain->prd[0], domain->prd[1], domain->prd[2]}, half{domain->prd_half[0],
                                                                domain->prd_half[1],
                                                                domain->prd_half[2]}
  {
  }

  double operator()(int k, double d) const
  {
    if (!periodic[k]) return d;
    return d > half[k] ? d - prd[k] : (d < -half[k] ? d + prd[k] : d);
  }

  void apply(double *del) const
  {
    for (int k = 0; k < 3; k++) del[k] = (*this)(k, del[k]);
  }
};

}    // namespace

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
  const bigint count = group->count(igroup);
  if (count != NDISK)
    error->all(FLERR,
               "Fix swimmer: group {} holds {} atoms, needs exactly 2 (the anterior and "
               "posterior disk)",
               group->names[igroup], count);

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

int FixSwimmer::setmask()
{
  int mask = 0;
  mask |= PRE_FORCE;
  mask |= POST_FORCE;
  mask |= END_OF_STEP;
  return mask;
}

/* ---------------------------------------------------------------------- */

void FixSwimmer::init()
{
  if (utils::strmatch(update->integrate_style, "^respa"))
    error->all(FLERR, "Fix swimmer does not support run_style respa");
  if (domain->triclinic) error->all(FLERR, "Fix swimmer requires an orthogonal simulation box");

  // the group still holds our two disks
  const bigint count = group->count(igroup);
  if (count != NDISK)
    error->all(FLERR,
               "Fix swimmer: group {} holds {} atoms, needs exactly 2 (the anterior and "
               "posterior disk)",
               group->names[igroup], count);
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
   1 if LAMMPS bounds every atom's displacement between reneighborings by
   skin/2: it checks every local atom's distance from xhold on every step and
   reneighbors past skin/2.  Not so with every > 1 or delay > 0 (unchecked
   steps), check no, once yes (no check at all) or include (only the include
   group is checked, see Neighbor::check_distance)
------------------------------------------------------------------------- */

int FixSwimmer::displacement_bounded() const
{
  return neighbor->every == 1 && neighbor->delay == 0 && neighbor->dist_check &&
      !neighbor->build_once && neighbor->includegroup == 0;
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
   exclude the swimmer's pairs from every pair neighbor list: the fix owns them
------------------------------------------------------------------------- */

void FixSwimmer::add_exclusion()
{
  for (int m = 0; m < neighbor->nex_group; m++)
    if (neighbor->ex1_group[m] == igroup && neighbor->ex2_group[m] == 0) return;
  neighbor->modify_params(fmt::format("exclude group {} all", group->names[igroup]));
  exclusion_added = 1;
}

/* ---------------------------------------------------------------------- */

void FixSwimmer::remove_exclusion()
{
  if (!exclusion_added || !neighbor) return;
  for (int m = 0; m < neighbor->nex_group; m++)
    if (neighbor->ex1_group[m] == igroup && neighbor->ex2_group[m] == 0) {
      neighbor->exclusion_group_group_delete(igroup, 0);
      break;
    }
  exclusion_added = 0;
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
  const auto check = sandswim::contact_timestep(kn, eta, meff, update->dt);
  const std::string masses = fmt::format(
      "of the lightest disk, mass {}, and the lightest grain, mass {}", mdisk, grain_mass_min);
  if (check.unstable())
    error->all(FLERR, "Fix swimmer: " + check.unstable_text("swimmer-grain contact", masses));
  if (check.under_resolved() && comm->me == 0)
    error->warning(FLERR,
                   "Fix swimmer: " + check.under_resolved_text("swimmer-grain contact", masses));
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

/* ----------------------------------------------------------------------
   candidate grains of each disk: every local finite-size atom of no swimmer
   within R + GROW + APPROACH + r_j.  Until the next reneighboring no atom is
   more than skin/2 from where it was at the last one, xhold (LAMMPS' own
   displacement check, see displacement_bounded()).  A list built at a
   reneighboring (positions = xhold) must allow grain and disk to close in
   by APPROACH = skin; one built in between (a disk has grown; the setup of
   run ... pre no, which does not reneighbor) sees each up to skin/2 from
   xhold already and able to move skin/2 past it on the other side:
   APPROACH = 2 skin.  A grain outside that range cannot reach a disk that
   has not grown by more than GROW = skin; the list is rebuilt on every
   reneighboring (atoms migrate, local indices change) and whenever a disk has
   grown by GROW.  Other neighbor settings give no such bound: then every
   local grain is a candidate on every step.
------------------------------------------------------------------------- */

void FixSwimmer::build_candidates()
{
  const int safe = displacement_bounded();
  const double skin = safe ? neighbor->skin : 0.0;
  const double grow = skin;
  int rebuild = !safe || neighbor->ago == 0 || candidates_step < 0 ||
      atom->nlocal != candidates_nlocal;
  for (int d = 0; d < NDISK; d++)
    if (disk[d].radius > candidate_radius[d] + grow) rebuild = 1;
  if (!rebuild) return;

  double **x = atom->x;
  const double *radius = atom->radius;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const int skip = skipbits;
  const MinimumImage image(domain);
  const double approach = neighbor->ago == 0 ? skin : 2.0 * skin;
  for (int d = 0; d < NDISK; d++) {
    ncandidate[d] = 0;
    candidate_radius[d] = disk[d].radius;
    const double reach = disk[d].radius + grow + approach;
    const double *xd = disk[d].x;
    for (int j = 0; j < nlocal; j++) {
      if (mask[j] & skip) continue;
      const double rj = radius[j];
      if (rj <= 0.0) continue;
      const double cut = reach + rj;
      const double dx = image(0, x[j][0] - xd[0]);
      if (dx >= cut || dx <= -cut) continue;
      const double dy = image(1, x[j][1] - xd[1]);
      if (dy >= cut || dy <= -cut) continue;
      const double dz = image(2, x[j][2] - xd[2]);
      if (dz >= cut || dz <= -cut) continue;
      if (dx * dx + dy * dy + dz * dz >= cut * cut) continue;
      if (ncandidate[d] == maxcandidate[d]) {
        maxcandidate[d] += 256;
        memory->grow(candidates[d], maxcandidate[d], "swimmer:candidates");
      }
      candidates[d][ncandidate[d]++] = j;
    }
  }
  candidates_step = update->ntimestep;
  candidates_nlocal = nlocal;
  ncandidate_builds++;
}

/* ----------------------------------------------------------------------
   disk-grain contacts, disk-disk contacts with other swimmers, the bond.
   The virial goes through Fix::v_tally (global and per atom): half of a
   disk-grain contact's to the grain (its rank, now), half to the disk (its
   owner, after the reduction); half of a disk-disk contact's to each disk,
   by its own fix; half of the bond's to each disk's owner.
------------------------------------------------------------------------- */

void FixSwimmer::compute_forces(int /*vflag*/)
{
  double **x = atom->x;
  double **v = atom->v;
  double **f = atom->f;
  const double *radius = atom->radius;
  const double *rmass = atom->rmass;
  const int vtally = evflag;    // v_init(): a virial is wanted on this step
  const MinimumImage image(domain);

  // local sums: per disk force on the bed (3), sum fn, energy, count; mass
  // term; with vtally, per disk the disk's half of its contacts' virial (6)
  constexpr int NR = 6, NV = 6;
  constexpr int NBUF = NDISK * NR + 1 + NDISK * NV;
  double buf[NBUF] = {0.0}, all[NBUF];
  double *vdisk_local = buf + NDISK * NR + 1;

  const sandswim::HookeContact law{kn, eta};
  build_candidates();
  for (int d = 0; d < NDISK; d++) {
    const double xd0 = disk[d].x[0], xd1 = disk[d].x[1], xd2 = disk[d].x[2];
    const double rd = disk[d].radius, rdot = disk[d].radius_rate, md = disk[d].mass;
    const double *vd = disk[d].v;
    double fx = 0.0, fy = 0.0, fz = 0.0, fsum = 0.0, esum = 0.0, nsum = 0.0;
    double *vdisk = vdisk_local + NV * d;

    // every local grain that can touch the disk before the next rebuild of the
    // candidates (all local finite-size atoms of no swimmer); bounding box first
    const int ncand = ncandidate[d];
    const int *cand = candidates[d];
    for (int jj = 0; jj < ncand; jj++) {
      const int j = cand[jj];
      const double rj = radius[j];
      const double cut = rd + rj;
      const double dx = image(0, x[j][0] - xd0);
      if (dx >= cut || dx <= -cut) continue;
      const double dy = image(1, x[j][1] - xd1);
      if (dy >= cut || dy <= -cut) continue;
      const double dz = image(2, x[j][2] - xd2);
      if (dz >= cut || dz <= -cut) continue;
      const double rsq = dx * dx + dy * dy + dz * dz;
      if (rsq >= cut * cut) continue;
      if (rsq == 0.0)
        error->one(FLERR, "Fix swimmer: atom {} sits at the centre of disk {}", atom->tag[j],
                   tags[d]);

      // normal from the disk to the grain; the disk surface moves at dR/dt
      const double r = sqrt(rsq);
      const double rinv = 1.0 / r;
      const double nx = dx * rinv, ny = dy * rinv, nz = dz * rinv;
      const double delta = cut - r;
      const double vn =
          rdot + (vd[0] - v[j][0]) * nx + (vd[1] - v[j][1]) * ny + (vd[2] - v[j][2]) * nz;
      const double fn = law.force(delta, vn, sandswim::effective_mass(md, rmass[j]));
      f[j][0] += fn * nx;
      f[j][1] += fn * ny;
      f[j][2] += fn * nz;
      fx += fn * nx;
      fy += fn * ny;
      fz += fn * nz;
      fsum += fn;
      esum += law.energy(delta);
      nsum += 1.0;
      if (vtally) {
        const double fr = 0.5 * fn * r;
        double vhalf[NV] = {fr * nx * nx, fr * ny * ny, fr * nz * nz,
                            fr * nx * ny, fr * nx * nz, fr * ny * nz};
        v_tally(j, vhalf);
        for (int m = 0; m < NV; m++) vdisk[m] += vhalf[m];
      }
    }
    buf[NR * d + 0] = fx;
    buf[NR * d + 1] = fy;
    buf[NR * d + 2] = fz;
    buf[NR * d + 3] = fsum;
    buf[NR * d + 4] = esum;
    buf[NR * d + 5] = nsum;
  }
  buf[NDISK * NR] = mass_change_step;
  MPI_Allreduce(buf, all, vtally ? NBUF : NDISK * NR + 1, MPI_DOUBLE, MPI_SUM, world);

  energy_contact = 0.0;
  double count = 0.0;
  for (int d = 0; d < NDISK; d++) {
    for (int k = 0; k < 3; k++) fdisk[d][k] = all[NR * d + k];
    fnsum[d] = all[NR * d + 3];
    energy_contact += all[NR * d + 4];
    count += all[NR * d + 5];
  }
  mass_change_step = all[NDISK * NR];
  double *vdisk_all = all + NDISK * NR + 1;

  // disk-disk contacts with other swimmers: computed alike on every rank, from
  // the shared states; each fix applies the force to its own disks only
  for (int o = 0; o < nother; o++) {
    const double okn = other_law_mine[o] ? kn : other[o]->contact_kn();
    const double oeta = other_law_mine[o] ? eta : other[o]->contact_eta();
    const sandswim::HookeContact olaw{okn, oeta};
    for (int d = 0; d < NDISK; d++)
      for (int e = 0; e < NDISK; e++) {
        const DiskState &de = other[o]->disk_state(e);
        double del[3] = {de.x[0] - disk[d].x[0], de.x[1] - disk[d].x[1], de.x[2] - disk[d].x[2]};
        image.apply(del);
        const double cut = disk[d].radius + de.radius;
        const double rsq = dot3(del, del);
        if (rsq >= cut * cut || rsq == 0.0) continue;
        const double r = sqrt(rsq);
        double n[3] = {del[0] / r, del[1] / r, del[2] / r};
        const double delta = cut - r;
        const double vn = disk[d].radius_rate + de.radius_rate + (disk[d].v[0] - de.v[0]) * n[0] +
            (disk[d].v[1] - de.v[1]) * n[1] + (disk[d].v[2] - de.v[2]) * n[2];
        const double fn = olaw.force(delta, vn, sandswim::effective_mass(disk[d].mass, de.mass));
        for (int k = 0; k < 3; k++) fdisk[d][k] += fn * n[k];
        fnsum[d] += fn;
        energy_contact += 0.5 * olaw.energy(delta);
        count += 1.0;
        if (vtally) {
          const double fr = 0.5 * fn * r;
          double *vd = vdisk_all + NV * d;
          vd[0] += fr * n[0] * n[0];
          vd[1] += fr * n[1] * n[1];
          vd[2] += fr * n[2] * n[2];
          vd[3] += fr * n[0] * n[1];
          vd[4] += fr * n[0] * n[2];
          vd[5] += fr * n[1] * n[2];
        }
      }
  }
  ncontact = static_cast<int>(count);

  // the bond: central linear spring of natural length L0(t), along the
  // unwrapped disk positions (each disk's step is small: minimum image)
  for (int d = 0; d < NDISK; d++) {
    for (int k = 0; k < 3; k++) dxstep[d][k] = disk[d].x[k] - xprev[d][k];
    image.apply(dxstep[d]);
  }
  double del[3];
  for (int k = 0; k < 3; k++)
    del[k] = (xunwrap[0][k] + dxstep[0][k]) - (xunwrap[1][k] + dxstep[1][k]);
  length = sqrt(dot3(del, del));
  if (!(length > 0.0))
    error->all(FLERR, "Fix swimmer: disks {} and {} are at the same position", tags[0], tags[1]);
  tension = bond_k * (length - l0_now);
  energy_bond = 0.5 * bond_k * (length - l0_now) * (length - l0_now);
  double fbond[3];
  for (int k = 0; k < 3; k++) fbond[k] = -tension * del[k] / length;    // on the anterior
  double vbond[NV] = {del[0] * fbond[0], del[1] * fbond[1], del[2] * fbond[2],
                      del[0] * fbond[1], del[0] * fbond[2], del[1] * fbond[2]};

  // the owners apply reactions and the bond, and tally their disk's virial
  for (int d = 0; d < NDISK; d++) {
    int i = ilocal[d];
    if (i < 0) continue;
    const double sign = d == 0 ? 1.0 : -1.0;
    for (int k = 0; k < 3; k++) f[i][k] += -fdisk[d][k] + sign * fbond[k];
    if (vtally) {
      v_tally(i, vdisk_all + NV * d);
      v_tally(1, &i, 2.0, vbond);
    }
  }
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
  const char *names[6] = {"dplus", "dminus", "lminus", "lplus", "period", "deflate"};
  for (int m = 0; m < 6; m++)
    if (restart_params[m] != now[m] && comm->me == 0)
      error->warning(FLERR, "Fix swimmer: {} {} differs from the restart file's {}", names[m],
                     now[m], restart_params[m]);
  find_local();
  restored = 1;
  // the per-atom half-step velocities of this step, for the next setup
  capture_step = update->ntimestep;
  resume_pending = 1;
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
