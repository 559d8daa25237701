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

#include "contact.h"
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
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {

constexpr double RESTART_VERSION = 1.0;
constexpr double BOND_WARN_FRACTION = 0.1;     // warn above this fraction of 2/omega
constexpr double CUTOFF_WARN_FACTOR = 1.05;    // warn if disk pair cutoffs exceed the bed's by more
constexpr long TAIL_BYTES = 4096;    // read back from a continued stroke file (a row is < 1 kB)

// the global vector, 1-based as f_ID[n]; see docs/fix_swimmer.rst
enum VectorIndex {
  V_STROKE = 0,
  V_PHASE,
  V_L,
  V_L0,
  V_DA,
  V_DP,
  V_VA,               // 3
  V_VP = V_VA + 3,    // 3
  V_PA = V_VP + 3,
  V_PP,
  V_WORK_A,                   // 4: anterior in phases A..D, cumulative
  V_WORK_P = V_WORK_A + 4,    // 4: posterior
  V_DX = V_WORK_P + 4,        // last completed stroke from here ...
  V_W,
  V_V,
  V_E,
  V_F,
  V_WACT,    // cumulative
  V_EMASS,
  V_EBOND,
  V_ECONTACT,
  V_NCONTACT,
  V_WTRANS,
  V_WINFL,
  V_WACT_LAST,
  V_TENSION,
  V_LAST_WORK_A,    // 4: last stroke, anterior
  V_LAST_WORK_P = V_LAST_WORK_A + 4,
  V_TIME = V_LAST_WORK_P + 4,    // diagnostic: wall time spent in the fix, this rank
  V_SIZE
};

double dot3(const double *a, const double *b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

}    // namespace

/* ---------------------------------------------------------------------- */

FixSwimmer::FixSwimmer(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), stroke(nullptr), filename(nullptr), fp(nullptr), other(nullptr),
    other_law_mine(nullptr)
{
  if (!atom->radius_flag || !atom->rmass_flag)
    error->all(FLERR, "Fix swimmer requires atom_style sphere (per-atom radius and rmass)");
  if (!atom->tag_enable) error->all(FLERR, "Fix swimmer requires atom IDs");
  if (domain->triclinic) error->all(FLERR, "Fix swimmer requires an orthogonal simulation box");

  scalar_flag = 1;
  extscalar = 1;
  vector_flag = 1;
  size_vector = V_SIZE;
  extvector = 0;
  global_freq = 1;
  restart_global = 1;
  time_depend = 1;
  energy_global_flag = 1;
  virial_global_flag = 1;
  thermo_virial = 1;
  nevery = 1;

  parse_args(narg, arg);

  sandswim::StrokeParams params;
  params.dplus = dplus;
  params.dminus = dminus;
  params.lminus = lminus;
  params.lplus = lplus;
  params.period = period;
  params.deflate = deflate;
  const std::string why = params.problem();
  if (!why.empty()) error->all(FLERR, "Fix swimmer: {}", why);
  stroke = new sandswim::Stroke(params);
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
    minimum_image(del);
    int ahead = 0;    // 1 if the higher ID is ahead
    int k = 0;
    while (k < 3 && del[k] == 0.0) k++;
    if (k == 3)
      error->all(FLERR, "Fix swimmer: disks {} and {} are at the same position", tags[0], tags[1]);
    ahead = del[k] > 0.0 ? 1 : 0;
    if (ahead) std::swap(tags[0], tags[1]);
  }
  find_local();

  const int dim = domain->dimension;
  mass_fixed_value[0] = sandswim::disk_mass(density, dminus, dim);
  mass_fixed_value[1] = sandswim::disk_mass(density, dplus, dim);

  // the per-stroke file is opened at the first init(): only then is it known
  // whether restart() restored the state (a continued run appends)
  restored = 0;

  // state
  nother = 0;
  skipbits = groupbit;
  candidates_step = -1;
  candidates_nlocal = -1;
  ncandidate_builds = 0;
  time_spent = 0.0;
  for (int d = 0; d < NDISK; d++) {
    candidates[d] = nullptr;
    ncandidate[d] = maxcandidate[d] = 0;
    candidate_radius[d] = 0.0;
  }
  exclusion_added = 0;
  clock_now = clock_prev = 0.0;
  clock_set = 0;
  clock_base = 0.0;
  step_base = 0;
  dt_base = 0.0;
  l0_now = l0_prev = lminus;
  phase_now = 0;
  stroke_now = 0;
  mass_change_step = 0.0;
  tension = tension_prev = length = 0.0;
  energy_contact = energy_bond = 0.0;
  ncontact = 0;
  origin_set = 0;
  unwrap_set = 0;
  stroke_open = 0;
  work_bond_actuate = work_actuator = work_actuator_stroke = energy_mass = 0.0;
  last_stroke = 0;
  last_dx = last_work = last_work_actuator = 0.0;
  for (int d = 0; d < NDISK; d++) {
    diam_now[d] = d == 0 ? dminus : dplus;
    radius_prev[d] = 0.5 * diam_now[d];
    mass_prev[d] = 0.0;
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
    disk[d].mass = mass_fixed_value[d];
    for (int p = 0; p < NPHASE; p++)
      work_phase[d][p] = work_stroke[d][p] = last_work_phase[d][p] = 0.0;
  }
  for (int k = 0; k < 3; k++) direction[k] = mid_start[k] = 0.0;
}

/* ---------------------------------------------------------------------- */

FixSwimmer::~FixSwimmer()
{
  remove_exclusion();
  delete stroke;
  delete[] filename;
  delete[] other;
  delete[] other_law_mine;
  for (auto &c : candidates) memory->destroy(c);
  if (fp) fclose(fp);
}

/* ----------------------------------------------------------------------
   fix ID group swimmer dplus D period T [keyword value ...]
------------------------------------------------------------------------- */

void FixSwimmer::parse_args(int narg, char **arg)
{
  dplus = period = -1.0;
  dminus = lminus = lplus = -1.0;
  deflate = 1.0;
  bond_k = sandswim::PaperDefaults::BOND_K;
  density = sandswim::PaperDefaults::SWIMMER_DENSITY;
  kn = DEFAULT_KN;
  restitution = sandswim::PaperDefaults::SWIMMER_RESTITUTION;
  mass_fixed = 0;
  start_time = 0.0;
  start_set = 0;
  anterior_tag = 0;
  int have_dplus = 0, have_period = 0;

  int iarg = 3;
  while (iarg < narg) {
    const std::string key = arg[iarg];
    if (iarg + 1 >= narg) error->all(FLERR, "Fix swimmer: keyword {} needs a value", key);
    const char *val = arg[iarg + 1];
    // a positive number for this keyword, or an error naming it and the value
    auto positive = [&]() {
      const double v = utils::numeric(FLERR, val, false, lmp);
      if (!(v > 0.0)) error->all(FLERR, "Fix swimmer: {} {} must be positive", key, v);
      return v;
    };
    if (key == "dplus") {
      dplus = positive();
      have_dplus = 1;
    } else if (key == "period") {
      period = positive();
      have_period = 1;
    } else if (key == "dminus") {
      dminus = positive();
    } else if (key == "lminus") {
      lminus = positive();
    } else if (key == "lplus") {
      lplus = positive();
    } else if (key == "K") {
      bond_k = positive();
    } else if (key == "density") {
      density = positive();
    } else if (key == "mass") {
      if (strcmp(val, "area") == 0)
        mass_fixed = 0;
      else if (strcmp(val, "fixed") == 0)
        mass_fixed = 1;
      else
        error->all(FLERR, "Fix swimmer: mass {} must be area or fixed", val);
    } else if (key == "deflate") {
      deflate = utils::numeric(FLERR, val, false, lmp);
      if (!(deflate > 0.0 && deflate <= 1.0))
        error->all(FLERR, "Fix swimmer: deflate {} must be in (0, 1]", deflate);
    } else if (key == "anterior") {
      anterior_tag = utils::tnumeric(FLERR, val, false, lmp);
      if (anterior_tag <= 0)
        error->all(FLERR, "Fix swimmer: anterior {} must be a positive atom ID", anterior_tag);
    } else if (key == "kn") {
      kn = positive();
    } else if (key == "restitution") {
      restitution = utils::numeric(FLERR, val, false, lmp);
      if (!(restitution > 0.0 && restitution <= 1.0))
        error->all(FLERR, "Fix swimmer: restitution {} must be in (0, 1]", restitution);
    } else if (key == "file") {
      delete[] filename;
      filename = utils::strdup(val);
    } else if (key == "start") {
      start_time = utils::numeric(FLERR, val, false, lmp);
      start_set = 1;
    } else {
      error->all(FLERR, "Fix swimmer: unknown keyword {}", key);
    }
    iarg += 2;
  }

  if (!have_dplus) error->all(FLERR, "Fix swimmer: dplus is required");
  if (!have_period) error->all(FLERR, "Fix swimmer: period is required");

  // defaults of the paper: D- = D+/2, L0- = 2.5 D-, L0+ = 2 L0-
  if (dminus < 0.0) dminus = dplus / sandswim::PaperDefaults::DIAMETER_RATIO;
  if (lminus < 0.0) lminus = sandswim::PaperDefaults::LMINUS_PER_DMINUS * dminus;
  if (lplus < 0.0) lplus = sandswim::PaperDefaults::LENGTH_RATIO * lminus;
  if (!(dminus < dplus))
    error->all(FLERR, "Fix swimmer: dminus {} must be smaller than dplus {}", dminus, dplus);
  if (!(lplus >= lminus))
    error->all(FLERR, "Fix swimmer: lplus {} must not be smaller than lminus {}", lplus, lminus);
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
    other[n] = fs;
    other_law_mine[n] = me_index < i ? 1 : 0;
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
  if (filename && comm->me == 0 && !fp) open_file();

  // geometry: one image per contact and per bond in periodic directions
  const int nlocal = atom->nlocal;
  double rmax = 0.0;
  int *type = atom->type;
  const int ntypes = atom->ntypes;
  std::vector<int> type_shared(ntypes + 1, 0), type_disk(ntypes + 1, 0), all_shared(ntypes + 1),
      all_disk(ntypes + 1);
  for (int i = 0; i < nlocal; i++) {
    if (atom->mask[i] & skipbits) {
      type_disk[type[i]] = 1;
    } else {
      rmax = MAX(rmax, atom->radius[i]);
      type_shared[type[i]] = 1;
    }
  }
  double rmax_all;
  MPI_Allreduce(&rmax, &rmax_all, 1, MPI_DOUBLE, MPI_MAX, world);
  MPI_Allreduce(type_shared.data(), all_shared.data(), ntypes + 1, MPI_INT, MPI_MAX, world);
  MPI_Allreduce(type_disk.data(), all_disk.data(), ntypes + 1, MPI_INT, MPI_MAX, world);
  const int ndim = domain->dimension;
  const char *axis = "xyz";
  for (int k = 0; k < ndim; k++) {
    if (!domain->periodicity[k]) continue;
    const double need = dplus + 2.0 * rmax_all;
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
   header; a run continued from a restart appends to it, first the marker
   "# restart after stroke K" (readers drop rows of later strokes written
   before it), or writes the header if there is no such file yet
------------------------------------------------------------------------- */

void FixSwimmer::open_file()
{
  std::error_code ec;
  int append = restored && std::filesystem::exists(filename, ec);

  // a killed run may have left an incomplete last line (a row is one short
  // write): cut it off, so that the marker starts a line of its own
  if (append) {
    const std::uintmax_t size = std::filesystem::file_size(filename, ec);
    FILE *in = ec ? nullptr : fopen(filename, "rb");
    if (!in)
      error->one(FLERR, "Fix swimmer: cannot read file {}: {}", filename, utils::getsyserror());
    const long tail = static_cast<long>(MIN(size, static_cast<std::uintmax_t>(TAIL_BYTES)));
    std::string buf(tail, '\0');
    if (tail > 0 && (fseek(in, -tail, SEEK_END) != 0 || fread(&buf[0], 1, tail, in) != buf.size()))
      error->one(FLERR, "Fix swimmer: cannot read file {}", filename);
    fclose(in);
    if (tail > 0 && buf.back() != '\n') {
      const size_t last = buf.rfind('\n');
      const std::uintmax_t keep = size - tail + (last == std::string::npos ? 0 : last + 1);
      std::filesystem::resize_file(filename, keep, ec);
      if (ec)
        error->one(FLERR, "Fix swimmer: cannot cut the incomplete last line of file {}: {}",
                   filename, ec.message());
      if (keep == 0) append = 0;    // not even the header was complete
    }
  }

  fp = fopen(filename, append ? "a" : "w");
  if (!fp)
    error->one(FLERR, "Fix swimmer: cannot open file {}: {}", filename, utils::getsyserror());
  const std::string text = append ? sandswim::stroke_file_restart_marker(stroke_open)
                                  : sandswim::stroke_file_header("lammps", stroke->params());
  if (!sandswim::stroke_file_write(fp, text))
    error->one(FLERR, "Fix swimmer: cannot write file {}", filename);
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
  double mu;
  if (mass_fixed)
    mu = sandswim::effective_mass(mass_fixed_value[0], mass_fixed_value[1]);
  else
    mu = 0.5 * sandswim::disk_mass(density, dminus, domain->dimension);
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

/* ---------------------------------------------------------------------- */

void FixSwimmer::reset_dt()
{
  check_timestep();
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
   orthogonal minimum image, one period at most (all positions are within a
   box length of the box)
------------------------------------------------------------------------- */

void FixSwimmer::minimum_image(double *del) const
{
  for (int k = 0; k < 3; k++) {
    if (!domain->periodicity[k]) continue;
    if (del[k] > domain->prd_half[k])
      del[k] -= domain->prd[k];
    else if (del[k] < -domain->prd_half[k])
      del[k] += domain->prd[k];
  }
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

  double *radius = atom->radius;
  double *rmass = atom->rmass;
  double **v = atom->v;
  for (int d = 0; d < NDISK; d++) {
    disk[d].radius = 0.5 * diam_now[d];
    disk[d].radius_rate = 0.5 * rate[d];
    disk[d].mass = mass_fixed ? mass_fixed_value[d]
                              : sandswim::disk_mass(density, diam_now[d], dim);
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

  // the stroke clock: zero at simulation time start (default: now) on the
  // first run, then counted in timesteps; a changed timestep starts a new base
  if (!clock_set) {
    clock_base = start_set ? simulation_time() - start_time : 0.0;
    step_base = update->ntimestep;
    dt_base = update->dt;
    clock_set = 1;
  } else if (update->dt != dt_base) {
    clock_base = clock_at(update->ntimestep);
    step_base = update->ntimestep;
    dt_base = update->dt;
  }
  mass_change_step = 0.0;
  set_shape(clock_at(update->ntimestep), 1);
  share_state();

  // unwrapped positions: the bond vector is followed continuously, never by
  // minimum image, so the bond may stretch to any length
  if (!unwrap_set) {
    double del[3];
    for (int k = 0; k < 3; k++) del[k] = disk[0].x[k] - disk[1].x[k];
    minimum_image(del);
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
  const double *prd = domain->prd;
  const double *half = domain->prd_half;
  const int per[3] = {domain->xperiodic, domain->yperiodic,
                      domain->dimension == 3 ? domain->zperiodic : 0};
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
      double dx = x[j][0] - xd[0];
      if (per[0]) dx = dx > half[0] ? dx - prd[0] : (dx < -half[0] ? dx + prd[0] : dx);
      if (dx >= cut || dx <= -cut) continue;
      double dy = x[j][1] - xd[1];
      if (per[1]) dy = dy > half[1] ? dy - prd[1] : (dy < -half[1] ? dy + prd[1] : dy);
      if (dy >= cut || dy <= -cut) continue;
      double dz = x[j][2] - xd[2];
      if (per[2]) dz = dz > half[2] ? dz - prd[2] : (dz < -half[2] ? dz + prd[2] : dz);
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
   disk-grain contacts, disk-disk contacts with other swimmers, the bond
------------------------------------------------------------------------- */

void FixSwimmer::compute_forces(int /*vflag*/)
{
  double **x = atom->x;
  double **v = atom->v;
  double **f = atom->f;
  const double *radius = atom->radius;
  const double *rmass = atom->rmass;
  const int vglobal = vflag_global;

  const double *prd = domain->prd;
  const double *half = domain->prd_half;
  const int per[3] = {domain->xperiodic, domain->yperiodic,
                      domain->dimension == 3 ? domain->zperiodic : 0};

  // local sums: per disk force on the bed (3), sum fn, energy, count; mass term
  constexpr int NR = 6;
  double buf[NDISK * NR + 1] = {0.0}, all[NDISK * NR + 1];

  const sandswim::HookeContact law{kn, eta};
  build_candidates();
  for (int d = 0; d < NDISK; d++) {
    const double xd0 = disk[d].x[0], xd1 = disk[d].x[1], xd2 = disk[d].x[2];
    const double rd = disk[d].radius, rdot = disk[d].radius_rate, md = disk[d].mass;
    const double *vd = disk[d].v;
    double fx = 0.0, fy = 0.0, fz = 0.0, fsum = 0.0, esum = 0.0, nsum = 0.0;

    // every local grain that can touch the disk before the next rebuild of the
    // candidates (all local finite-size atoms of no swimmer); bounding box first
    const int ncand = ncandidate[d];
    const int *cand = candidates[d];
    for (int jj = 0; jj < ncand; jj++) {
      const int j = cand[jj];
      const double rj = radius[j];
      const double cut = rd + rj;
      double dx = x[j][0] - xd0;
      if (per[0]) dx = dx > half[0] ? dx - prd[0] : (dx < -half[0] ? dx + prd[0] : dx);
      if (dx >= cut || dx <= -cut) continue;
      double dy = x[j][1] - xd1;
      if (per[1]) dy = dy > half[1] ? dy - prd[1] : (dy < -half[1] ? dy + prd[1] : dy);
      if (dy >= cut || dy <= -cut) continue;
      double dz = x[j][2] - xd2;
      if (per[2]) dz = dz > half[2] ? dz - prd[2] : (dz < -half[2] ? dz + prd[2] : dz);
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
      if (vglobal) {
        const double fr = fn * r;
        virial[0] += fr * nx * nx;
        virial[1] += fr * ny * ny;
        virial[2] += fr * nz * nz;
        virial[3] += fr * nx * ny;
        virial[4] += fr * nx * nz;
        virial[5] += fr * ny * nz;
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
  MPI_Allreduce(buf, all, NDISK * NR + 1, MPI_DOUBLE, MPI_SUM, world);

  energy_contact = 0.0;
  double count = 0.0;
  for (int d = 0; d < NDISK; d++) {
    for (int k = 0; k < 3; k++) fdisk[d][k] = all[NR * d + k];
    fnsum[d] = all[NR * d + 3];
    energy_contact += all[NR * d + 4];
    count += all[NR * d + 5];
  }
  mass_change_step = all[NDISK * NR];

  // disk-disk contacts with other swimmers: computed alike on every rank, from
  // the shared states; each fix applies the force to its own disks only
  const int me = comm->me;
  for (int o = 0; o < nother; o++) {
    const double okn = other_law_mine[o] ? kn : other[o]->contact_kn();
    const double oeta = other_law_mine[o] ? eta : other[o]->contact_eta();
    const sandswim::HookeContact olaw{okn, oeta};
    for (int d = 0; d < NDISK; d++)
      for (int e = 0; e < NDISK; e++) {
        const DiskState &de = other[o]->disk_state(e);
        double del[3] = {de.x[0] - disk[d].x[0], de.x[1] - disk[d].x[1], de.x[2] - disk[d].x[2]};
        minimum_image(del);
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
        if (vglobal && me == 0) {
          const double fr = 0.5 * fn * r;
          virial[0] += fr * n[0] * n[0];
          virial[1] += fr * n[1] * n[1];
          virial[2] += fr * n[2] * n[2];
          virial[3] += fr * n[0] * n[1];
          virial[4] += fr * n[0] * n[2];
          virial[5] += fr * n[1] * n[2];
        }
      }
  }
  ncontact = static_cast<int>(count);

  // the bond: central linear spring of natural length L0(t), along the
  // unwrapped disk positions (each disk's step is small: minimum image)
  for (int d = 0; d < NDISK; d++) {
    for (int k = 0; k < 3; k++) dxstep[d][k] = disk[d].x[k] - xprev[d][k];
    minimum_image(dxstep[d]);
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
  if (vglobal && me == 0) {
    virial[0] += del[0] * fbond[0];
    virial[1] += del[1] * fbond[1];
    virial[2] += del[2] * fbond[2];
    virial[3] += del[0] * fbond[1];
    virial[4] += del[0] * fbond[2];
    virial[5] += del[1] * fbond[2];
  }

  // the owners apply reactions and the bond
  for (int d = 0; d < NDISK; d++) {
    const int i = ilocal[d];
    if (i < 0) continue;
    const double sign = d == 0 ? 1.0 : -1.0;
    for (int k = 0; k < 3; k++) f[i][k] += -fdisk[d][k] + sign * fbond[k];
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
  if (!origin_set && clock_now >= 0.0) {
    double del[3];
    for (int k = 0; k < 3; k++) del[k] = xunwrap[0][k] - xunwrap[1][k];
    const double len = sqrt(dot3(del, del));
    for (int k = 0; k < 3; k++) direction[k] = del[k] / len;
    midpoint(mid_start);
    stroke_open = stroke_now;
    origin_set = 1;
  }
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
  const int counted = origin_set && tmid >= 0.0;
  long kmid = 0;
  int pmid = 0;
  if (counted) {
    const sandswim::StrokeState s = stroke->at(tmid);
    kmid = s.stroke;
    pmid = s.phase;
    if (kmid > stroke_open) close_stroke(clock_prev);
  }
  for (int d = 0; d < NDISK; d++)
    for (int k = 0; k < 3; k++) xunwrap[d][k] += dxs[d][k];
  if (counted) {
    for (int d = 0; d < NDISK; d++) {
      work_phase[d][pmid] += wdisk[d];
      work_stroke[d][pmid] += wdisk[d];
    }
    work_actuator_stroke += wact;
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
   the open stroke is complete at stroke-clock time t
------------------------------------------------------------------------- */

void FixSwimmer::close_stroke(double t)
{
  double mid[3], del[3];
  midpoint(mid);
  for (int k = 0; k < 3; k++) del[k] = mid[k] - mid_start[k];

  sandswim::StrokeRecord rec;
  rec.stroke = stroke_open + 1;
  rec.time = t;
  rec.dx = dot3(del, direction);
  for (int d = 0; d < NDISK; d++)
    for (int p = 0; p < NPHASE; p++) rec.work_disk[d][p] = work_stroke[d][p];
  rec.work_actuator = work_actuator_stroke;

  last_stroke = rec.stroke;
  last_dx = rec.dx;
  last_work = rec.work();
  last_work_actuator = rec.work_actuator;
  for (int d = 0; d < NDISK; d++)
    for (int p = 0; p < NPHASE; p++) {
      last_work_phase[d][p] = work_stroke[d][p];
      work_stroke[d][p] = 0.0;
    }
  work_actuator_stroke = 0.0;
  for (int k = 0; k < 3; k++) mid_start[k] = mid[k];
  stroke_open++;

  if (fp && !sandswim::stroke_file_write(fp, sandswim::stroke_file_row(stroke->params(), rec)))
    error->one(FLERR, "Fix swimmer: cannot write file {}", filename);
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
  if (n >= V_VA && n < V_VA + 3) return vend[0][n - V_VA];
  if (n >= V_VP && n < V_VP + 3) return vend[1][n - V_VP];
  if (n >= V_WORK_A && n < V_WORK_A + NPHASE) return work_phase[0][n - V_WORK_A];
  if (n >= V_WORK_P && n < V_WORK_P + NPHASE) return work_phase[1][n - V_WORK_P];
  if (n >= V_LAST_WORK_A && n < V_LAST_WORK_A + NPHASE)
    return last_work_phase[0][n - V_LAST_WORK_A];
  if (n >= V_LAST_WORK_P && n < V_LAST_WORK_P + NPHASE)
    return last_work_phase[1][n - V_LAST_WORK_P];

  const sandswim::StrokeObservables obs =
      sandswim::stroke_observables(stroke->params(), last_dx, last_work);
  switch (n) {
    case V_STROKE:
      return static_cast<double>(stroke_now);
    case V_PHASE:
      return static_cast<double>(phase_now + 1);
    case V_L:
      return length;
    case V_L0:
      return l0_now;
    case V_DA:
      return diam_now[0];
    case V_DP:
      return diam_now[1];
    case V_PA:
      return power[0];
    case V_PP:
      return power[1];
    case V_DX:
      return last_dx;
    case V_W:
      return last_work;
    case V_V:
      return last_stroke > 0 ? obs.velocity : 0.0;
    case V_E:
      return last_stroke > 0 ? obs.efficiency : 0.0;
    case V_F:
      return obs.frequency;
    case V_WACT:
      return work_actuator;
    case V_EMASS:
      return energy_mass;
    case V_EBOND:
      return energy_bond;
    case V_ECONTACT:
      return energy_contact;
    case V_NCONTACT:
      return static_cast<double>(ncontact);
    case V_WTRANS:
      return work_translate[0] + work_translate[1];
    case V_WINFL:
      return work_inflate[0] + work_inflate[1];
    case V_WACT_LAST:
      return last_work_actuator;
    case V_TENSION:
      return tension;
    case V_TIME:
      return time_spent;
    default:
      return 0.0;
  }
}

/* ----------------------------------------------------------------------
   restart: clock, roles, direction and every accumulator
------------------------------------------------------------------------- */

void FixSwimmer::write_restart(FILE *fpr)
{
  std::vector<double> list;
  list.push_back(RESTART_VERSION);
  for (double p : {dplus, dminus, lminus, lplus, period, deflate}) list.push_back(p);
  // the stroke clock by its base, not by simulation time: this LAMMPS restarts
  // update->atime at read_restart, the timestep number it keeps
  list.push_back(clock_set);
  list.push_back(clock_base);
  list.push_back(static_cast<double>(step_base));
  list.push_back(dt_base);
  list.push_back(static_cast<double>(tags[0]));
  list.push_back(static_cast<double>(tags[1]));
  list.push_back(origin_set);
  list.push_back(unwrap_set);
  for (double c : direction) list.push_back(c);
  for (auto &xd : xunwrap)
    for (double c : xd) list.push_back(c);
  for (double c : mid_start) list.push_back(c);
  list.push_back(static_cast<double>(stroke_open));
  for (auto &wd : work_phase)
    for (double w : wd) list.push_back(w);
  for (auto &wd : work_stroke)
    for (double w : wd) list.push_back(w);
  for (double w : work_translate) list.push_back(w);
  for (double w : work_inflate) list.push_back(w);
  list.push_back(work_bond_actuate);
  list.push_back(work_actuator);
  list.push_back(work_actuator_stroke);
  list.push_back(energy_mass);
  list.push_back(static_cast<double>(last_stroke));
  list.push_back(last_dx);
  list.push_back(last_work);
  list.push_back(last_work_actuator);
  for (auto &wd : last_work_phase)
    for (double w : wd) list.push_back(w);

  if (comm->me == 0) {
    const int size = static_cast<int>(list.size() * sizeof(double));
    fwrite(&size, sizeof(int), 1, fpr);
    fwrite(list.data(), sizeof(double), list.size(), fpr);
  }
}

/* ---------------------------------------------------------------------- */

void FixSwimmer::restart(char *buf)
{
  const auto *list = reinterpret_cast<const double *>(buf);
  int n = 0;
  if (list[n++] != RESTART_VERSION)
    error->all(FLERR, "Fix swimmer: restart data of version {} not understood", list[0]);
  const double stored[6] = {list[1], list[2], list[3], list[4], list[5], list[6]};
  const double now[6] = {dplus, dminus, lminus, lplus, period, deflate};
  const char *names[6] = {"dplus", "dminus", "lminus", "lplus", "period", "deflate"};
  n += 6;
  for (int p = 0; p < 6; p++)
    if (stored[p] != now[p] && comm->me == 0)
      error->warning(FLERR, "Fix swimmer: {} {} differs from the restart file's {}", names[p],
                     now[p], stored[p]);
  clock_set = static_cast<int>(list[n++]);
  clock_base = list[n++];
  step_base = static_cast<bigint>(list[n++]);
  dt_base = list[n++];
  // the same base (a restarted run counts the clock as the single run did); a
  // new timestep is picked up at setup
  tags[0] = static_cast<tagint>(list[n++]);
  tags[1] = static_cast<tagint>(list[n++]);
  origin_set = static_cast<int>(list[n++]);
  unwrap_set = static_cast<int>(list[n++]);
  for (double &c : direction) c = list[n++];
  for (auto &xd : xunwrap)
    for (double &c : xd) c = list[n++];
  for (double &c : mid_start) c = list[n++];
  stroke_open = static_cast<long>(list[n++]);
  for (auto &wd : work_phase)
    for (double &w : wd) w = list[n++];
  for (auto &wd : work_stroke)
    for (double &w : wd) w = list[n++];
  for (double &w : work_translate) w = list[n++];
  for (double &w : work_inflate) w = list[n++];
  work_bond_actuate = list[n++];
  work_actuator = list[n++];
  work_actuator_stroke = list[n++];
  energy_mass = list[n++];
  last_stroke = static_cast<long>(list[n++]);
  last_dx = list[n++];
  last_work = list[n++];
  last_work_actuator = list[n++];
  for (auto &wd : last_work_phase)
    for (double &w : wd) w = list[n++];
  find_local();
  restored = 1;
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
    return direction;
  }
  return nullptr;
}

/* ---------------------------------------------------------------------- */

double FixSwimmer::memory_usage()
{
  return static_cast<double>(sizeof(FixSwimmer)) +
      static_cast<double>(maxcandidate[0] + maxcandidate[1]) * sizeof(int);
}
