/* ----------------------------------------------------------------------
   sandswim - pair style granular/disk

   What pair granular computes for the presets' frictionless Hooke lines
   (LAMMPS 29 Sep 2021, src/GRANULAR/pair_granular.cpp), for 2D disks:
     F_n = kn delta - damp D vnnr,   delta = ri + rj - r,
     vnnr = (vi - vj) . n,  n = (xi - xj) / r,
     D = sqrt(meff kn) (damping tsuji; damp = Tsuji's polynomial of the
     typed value) or 1 (damping velocity),
     meff = mi mj / (mi + mj), or the other atom's mass if one is in the
     group of fix freeze (as pair granular).
   The expressions are pair granular's, in its order, so forces and virial
   agree to the last bit.  Differences: no tangential force, torque, rolling,
   twisting or history (refused at pair_coeff), x and y only (2d), and the
   elastic energy kn delta^2 / 2 is tallied (pair granular tallies none).
------------------------------------------------------------------------- */

#include "pair_granular_disk.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix.h"
#include "force.h"
#include "math_special.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neigh_request.h"
#include "neighbor.h"

#include <cmath>
#include <cstring>
#include <string>

using namespace LAMMPS_NS;

namespace {

// pair granular's svector layout (single_extra 12): tangential force (4),
// rolling force (4), twisting torque (1), then delx, dely, delz
constexpr int SINGLE_EXTRA = 12;
constexpr int SINGLE_DELX = 9;

// Tsuji's polynomial as pair granular evaluates it for "damping tsuji"
// (pair_granular.cpp, PairGranular::coeff; the same operations in the same
// order, so that damp is bit for bit pair granular's; the model's
// sandswim::tsuji_polynomial is the same polynomial)
double tsuji_damping(double cor)
{
  using namespace MathSpecial;
  return 1.2728 - 4.2783 * cor + 11.087 * square(cor) - 22.348 * cube(cor) +
      27.467 * powint(cor, 4) - 18.022 * powint(cor, 5) + 4.8218 * powint(cor, 6);
}

const char *damping_name(int model)
{
  return model == PairGranularDisk::TSUJI ? "tsuji" : "velocity";
}

}    // namespace

/* ---------------------------------------------------------------------- */

PairGranularDisk::PairGranularDisk(LAMMPS *lmp) :
    Pair(lmp), cutoff_global(-1.0), kn(nullptr), damp(nullptr), eta_tsuji(nullptr),
    gamma_velocity(nullptr), cutoff_type(nullptr), damping(nullptr), limit_damping(nullptr),
    law(nullptr), freeze_group_bit(0), onerad_dynamic(nullptr), onerad_frozen(nullptr),
    maxrad_dynamic(nullptr), maxrad_frozen(nullptr)
{
  single_enable = 1;
  restartinfo = 1;
  reinitflag = 1;
  finitecutflag = 1;
  // the virial is tallied per pair, as pair granular does (same sums)
  no_virial_fdotr_compute = 1;
  single_extra = SINGLE_EXTRA;
  svector = new double[single_extra];
}

/* ---------------------------------------------------------------------- */

PairGranularDisk::~PairGranularDisk()
{
  delete[] svector;
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(kn);
    memory->destroy(damp);
    memory->destroy(eta_tsuji);
    memory->destroy(gamma_velocity);
    memory->destroy(cutoff_type);
    memory->destroy(damping);
    memory->destroy(limit_damping);
    memory->destroy(law);
    delete[] onerad_dynamic;
    delete[] onerad_frozen;
    delete[] maxrad_dynamic;
    delete[] maxrad_frozen;
  }
}

/* ---------------------------------------------------------------------- */

void PairGranularDisk::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  const int newton = force->newton_pair;
  if (freeze_group_bit) {
    if (evflag) {
      if (newton)
        eval<1, 1, 1>();
      else
        eval<1, 0, 1>();
    } else {
      if (newton)
        eval<0, 1, 1>();
      else
        eval<0, 0, 1>();
    }
  } else {
    if (evflag) {
      if (newton)
        eval<1, 1, 0>();
      else
        eval<1, 0, 0>();
    } else {
      if (newton)
        eval<0, 1, 0>();
      else
        eval<0, 0, 0>();
    }
  }
}

/* ----------------------------------------------------------------------
   the hot loop: a listed pair costs its squared distance against its
   squared radius sum; only a contact reads types, velocities and masses
------------------------------------------------------------------------- */

template <int EVFLAG, int NEWTON_PAIR, int FREEZE> void PairGranularDisk::eval()
{
  const double *_noalias const x = atom->x[0];
  const double *_noalias const v = atom->v[0];
  double *_noalias const f = atom->f[0];
  const double *_noalias const radius = atom->radius;
  const double *_noalias const rmass = atom->rmass;
  const int *_noalias const type = atom->type;
  const int *_noalias const mask = atom->mask;
  const int nlocal = atom->nlocal;
  const int stride = atom->ntypes + 1;
  const int frozen = freeze_group_bit;

  const int inum = list->inum;
  const int *const ilist = list->ilist;
  const int *const numneigh = list->numneigh;
  int **const firstneigh = list->firstneigh;

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const double xtmp = x[3 * i];
    const double ytmp = x[3 * i + 1];
    const double vxtmp = v[3 * i];
    const double vytmp = v[3 * i + 1];
    const double radi = radius[i];
    const Law *_noalias const lawi = law + type[i] * stride;
    const int *const jlist = firstneigh[i];
    const int jnum = numneigh[i];
    // f[i] is summed here in pair granular's order (no other pair touches it)
    double fxi = f[3 * i];
    double fyi = f[3 * i + 1];

    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const double delx = xtmp - x[3 * j];
      const double dely = ytmp - x[3 * j + 1];
      const double rsq = delx * delx + dely * dely;
      const double radsum = radi + radius[j];
      if (rsq >= radsum * radsum) continue;

      // a contact: pair granular's expressions, in its order
      const Law &c = lawi[type[j]];
      const double r = sqrt(rsq);
      const double rinv = 1.0 / r;
      const double nx = delx * rinv;
      const double ny = dely * rinv;
      const double vnnr = (vxtmp - v[3 * j]) * nx + (vytmp - v[3 * j + 1]) * ny;
      const double delta = radsum - r;
      double prefactor = c.damp;
      if (c.damping == TSUJI) {
        const double mi = rmass[i];
        const double mj = rmass[j];
        double meff = mi * mj / (mi + mj);
        if (FREEZE) {
          if (mask[i] & frozen) meff = mj;
          if (mask[j] & frozen) meff = mi;
        }
        prefactor = c.damp * sqrt(meff * c.kn);
      }
      double fn = c.kn * delta - prefactor * vnnr;
      fn = fn < c.fn_floor ? c.fn_floor : fn;
      const double fx = nx * fn;
      const double fy = ny * fn;

      fxi += fx;
      fyi += fy;
      if (NEWTON_PAIR || j < nlocal) {
        f[3 * j] -= fx;
        f[3 * j + 1] -= fy;
      }
      if (EVFLAG) {
        const double evdwl = eflag_either ? 0.5 * c.kn * delta * delta : 0.0;
        ev_tally_xyz(i, j, nlocal, NEWTON_PAIR, evdwl, 0.0, fx, fy, 0.0, delx, dely, 0.0);
      }
    }
    f[3 * i] = fxi;
    f[3 * i + 1] = fyi;
  }
}

/* ---------------------------------------------------------------------- */

void PairGranularDisk::allocate()
{
  allocated = 1;
  const int n = atom->ntypes;
  memory->create(setflag, n + 1, n + 1, "pair:setflag");
  for (int i = 1; i <= n; i++)
    for (int j = i; j <= n; j++) setflag[i][j] = 0;
  memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
  memory->create(kn, n + 1, n + 1, "pair:kn");
  memory->create(damp, n + 1, n + 1, "pair:damp");
  memory->create(eta_tsuji, n + 1, n + 1, "pair:eta_tsuji");
  memory->create(gamma_velocity, n + 1, n + 1, "pair:gamma_velocity");
  memory->create(cutoff_type, n + 1, n + 1, "pair:cutoff_type");
  memory->create(damping, n + 1, n + 1, "pair:damping");
  memory->create(limit_damping, n + 1, n + 1, "pair:limit_damping");
  memory->create(law, (n + 1) * (n + 1), "pair:law");
  for (int i = 0; i <= n; i++)
    for (int j = 0; j <= n; j++) {
      kn[i][j] = damp[i][j] = eta_tsuji[i][j] = gamma_velocity[i][j] = 0.0;
      cutoff_type[i][j] = -1.0;
      damping[i][j] = VELOCITY;
      limit_damping[i][j] = 0;
      law[i * (n + 1) + j] = Law{0.0, 0.0, -HUGE_VAL, VELOCITY};
    }
  onerad_dynamic = new double[n + 1];
  onerad_frozen = new double[n + 1];
  maxrad_dynamic = new double[n + 1];
  maxrad_frozen = new double[n + 1];
}

/* ----------------------------------------------------------------------
   pair_style granular/disk [cutoff]
------------------------------------------------------------------------- */

void PairGranularDisk::settings(int narg, char **arg)
{
  if (narg > 1)
    error->all(FLERR, "Pair granular/disk: pair_style takes at most one value (a cutoff), got {}",
               narg);
  cutoff_global = -1.0;
  if (narg == 1) {
    cutoff_global = utils::numeric(FLERR, arg[0], false, lmp);
    if (!(cutoff_global > 0.0))
      error->all(FLERR, "Pair granular/disk: cutoff {} must be positive", arg[0]);
  }
}

/* ----------------------------------------------------------------------
   pair_coeff I J hooke kn damp [damping tsuji|velocity]
     [tangential linear_nohistory 0 0] [rolling none] [twisting none]
     [cutoff X] [limit_damping]
   pair granular's words; every model it has and this style has not is an
   error naming the keyword and value
------------------------------------------------------------------------- */

void PairGranularDisk::coeff(int narg, char **arg)
{
  if (narg < 2)
    error->all(FLERR,
               "Pair granular/disk: pair_coeff needs two type ranges and the contact law "
               "(hooke kn damp damping tsuji|velocity)");
  if (!allocated) allocate();

  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);

  bool have_hooke = false;
  int damping_one = -1;
  int limit_one = 0;
  double kn_one = 0.0, damp_typed = 0.0, cutoff_one = -1.0;
  const std::string types = fmt::format("{} {}", arg[0], arg[1]);

  // the number after keyword key, or an error naming what is missing
  auto value = [&](int at, const char *key) -> double {
    if (at >= narg)
      error->all(FLERR, "Pair granular/disk: pair_coeff {}: {} needs a value", types, key);
    return utils::numeric(FLERR, arg[at], false, lmp);
  };

  int iarg = 2;
  while (iarg < narg) {
    const std::string word = arg[iarg];
    if (word == "hooke") {
      kn_one = value(iarg + 1, "hooke kn");
      damp_typed = value(iarg + 2, "hooke damp");
      have_hooke = true;
      iarg += 3;
    } else if (word == "hertz" || word == "hertz/material" || word == "dmt" || word == "jkr") {
      error->all(FLERR,
                 "Pair granular/disk: normal model {} is not implemented (only hooke kn "
                 "damp); use pair_style granular",
                 word);
    } else if (word == "damping") {
      if (iarg + 1 >= narg)
        error->all(FLERR,
                   "Pair granular/disk: pair_coeff {}: damping needs a model (tsuji or "
                   "velocity)",
                   types);
      const std::string model = arg[iarg + 1];
      if (model == "tsuji")
        damping_one = TSUJI;
      else if (model == "velocity")
        damping_one = VELOCITY;
      else if (model == "mass_velocity" || model == "viscoelastic")
        error->all(FLERR,
                   "Pair granular/disk: damping {} is not implemented (tsuji or velocity); "
                   "use pair_style granular",
                   model);
      else
        error->all(FLERR, "Pair granular/disk: unknown damping model {} (tsuji or velocity)",
                   model);
      iarg += 2;
    } else if (word == "tangential") {
      if (iarg + 1 >= narg)
        error->all(FLERR,
                   "Pair granular/disk: pair_coeff {}: tangential needs a model "
                   "(linear_nohistory 0 0)",
                   types);
      const std::string model = arg[iarg + 1];
      if (model != "linear_nohistory")
        error->all(FLERR,
                   "Pair granular/disk: tangential {} is not implemented: the disks are "
                   "frictionless (tangential linear_nohistory 0 0); use pair_style granular",
                   model);
      const double gammat = value(iarg + 2, "tangential linear_nohistory gammat");
      const double mu = value(iarg + 3, "tangential linear_nohistory mu");
      if (gammat != 0.0 || mu != 0.0)
        error->all(FLERR,
                   "Pair granular/disk: tangential linear_nohistory {} {}: the disks are "
                   "frictionless, both coefficients must be 0; use pair_style granular for "
                   "friction",
                   arg[iarg + 2], arg[iarg + 3]);
      iarg += 4;
    } else if (word == "rolling" || word == "twisting") {
      if (iarg + 1 >= narg)
        error->all(FLERR, "Pair granular/disk: pair_coeff {}: {} needs a model (none)", types,
                   word);
      if (strcmp(arg[iarg + 1], "none") != 0)
        error->all(FLERR,
                   "Pair granular/disk: {} {} is not implemented: the disks do not spin "
                   "({} none); use pair_style granular",
                   word, arg[iarg + 1], word);
      iarg += 2;
    } else if (word == "cutoff") {
      cutoff_one = value(iarg + 1, "cutoff");
      if (!(cutoff_one > 0.0))
        error->all(FLERR, "Pair granular/disk: pair_coeff {}: cutoff {} must be positive", types,
                   arg[iarg + 1]);
      iarg += 2;
    } else if (word == "limit_damping") {
      limit_one = 1;
      iarg += 1;
    } else {
      error->all(FLERR, "Pair granular/disk: unknown pair_coeff keyword {}", word);
    }
  }

  // the law must be complete and in range
  if (!have_hooke)
    error->all(FLERR, "Pair granular/disk: pair_coeff {} needs the normal model: hooke kn damp",
               types);
  if (damping_one < 0)
    error->all(FLERR,
               "Pair granular/disk: pair_coeff {} has no damping keyword: pair granular "
               "then damps viscoelastic, which granular/disk does not implement; give damping "
               "tsuji or damping velocity",
               types);
  if (!(kn_one > 0.0) || !std::isfinite(kn_one))
    error->all(FLERR, "Pair granular/disk: hooke kn {} must be positive and finite", kn_one);
  double damp_one = damp_typed;
  if (damping_one == TSUJI) {
    if (!(damp_typed > 0.0 && damp_typed <= 1.0))
      error->all(FLERR,
                 "Pair granular/disk: damping tsuji takes a value in (0, 1] after hooke "
                 "kn (Tsuji's polynomial maps it to eta), got {}",
                 damp_typed);
    damp_one = tsuji_damping(damp_typed);
  } else if (!(damp_typed >= 0.0) || !std::isfinite(damp_typed)) {
    error->all(FLERR,
               "Pair granular/disk: damping velocity coefficient {} must be >= 0 and "
               "finite",
               damp_typed);
  }

  int count = 0;
  for (int i = ilo; i <= ihi; i++) {
    for (int j = MAX(jlo, i); j <= jhi; j++) {
      kn[i][j] = kn[j][i] = kn_one;
      damp[i][j] = damp[j][i] = damp_one;
      damping[i][j] = damping[j][i] = damping_one;
      limit_damping[i][j] = limit_damping[j][i] = limit_one;
      cutoff_type[i][j] = cutoff_type[j][i] = cutoff_one;
      setflag[i][j] = 1;
      count++;
    }
  }
  if (count == 0)
    error->all(FLERR, "Pair granular/disk: pair_coeff {} names no type pair I <= J", types);
}

/* ---------------------------------------------------------------------- */

void PairGranularDisk::init_style()
{
  if (!atom->radius_flag || !atom->rmass_flag)
    error->all(FLERR, "Pair granular/disk: needs per-atom radius and rmass (atom_style sphere)");
  if (comm->ghost_velocity == 0)
    error->all(FLERR,
               "Pair granular/disk: needs ghost atoms with velocities (comm_modify vel "
               "yes)");
  if (domain->dimension != 2)
    error->all(FLERR,
               "Pair granular/disk: is for 2d disks (dimension 2), this run is "
               "dimension {}; use pair_style granular",
               domain->dimension);

  int irequest = neighbor->request(this, instance_me);
  neighbor->requests[irequest]->size = 1;

  // the frozen group (meff is then the other atom's mass, as pair granular)
  const int ifreeze = modify->find_fix_by_style("^freeze");
  freeze_group_bit = ifreeze < 0 ? 0 : modify->fix[ifreeze]->groupbit;

  // pair granular uses the masses of rigid bodies: not implemented here
  for (int i = 0; i < modify->nfix; i++)
    if (modify->fix[i]->rigid_flag)
      error->all(FLERR,
                 "Pair granular/disk: fix {} ({}) is a rigid-body fix, whose body masses "
                 "this pair style does not use; use pair_style granular",
                 modify->fix[i]->id, modify->fix[i]->style);

  // the largest radius of each type, dynamic and frozen (the cutoffs, as
  // pair granular; future atoms of fix pour or deposit count as dynamic)
  const int ntypes = atom->ntypes;
  const int ipour = modify->find_fix_by_style("^pour");
  const int idep = modify->find_fix_by_style("^deposit");
  for (int t = 1; t <= ntypes; t++) {
    onerad_dynamic[t] = onerad_frozen[t] = 0.0;
    int itype = t;
    if (ipour >= 0) onerad_dynamic[t] = *((double *) modify->fix[ipour]->extract("radius", itype));
    itype = t;
    if (idep >= 0) onerad_dynamic[t] = *((double *) modify->fix[idep]->extract("radius", itype));
  }
  const double *radius = atom->radius;
  const int *mask = atom->mask;
  const int *type = atom->type;
  for (int i = 0; i < atom->nlocal; i++) {
    if (mask[i] & freeze_group_bit)
      onerad_frozen[type[i]] = MAX(onerad_frozen[type[i]], radius[i]);
    else
      onerad_dynamic[type[i]] = MAX(onerad_dynamic[type[i]], radius[i]);
  }
  MPI_Allreduce(&onerad_dynamic[1], &maxrad_dynamic[1], ntypes, MPI_DOUBLE, MPI_MAX, world);
  MPI_Allreduce(&onerad_frozen[1], &maxrad_frozen[1], ntypes, MPI_DOUBLE, MPI_MAX, world);
}

/* ----------------------------------------------------------------------
   one type pair: mixing (kn and damp geometric, as pair granular; the
   cutoff keyword by the mixing rule), the hot loop's law and extract()'s
   eta and gamma, and the cutoff (pair granular's rule)
------------------------------------------------------------------------- */

double PairGranularDisk::init_one(int i, int j)
{
  if (setflag[i][j] == 0) {
    if (damping[i][i] != damping[j][j] || limit_damping[i][i] != limit_damping[j][j])
      error->all(FLERR,
                 "Pair granular/disk: types {} and {} have different damping ({}{} and "
                 "{}{}): set pair_coeff {} {} explicitly",
                 i, j, damping_name(damping[i][i]), limit_damping[i][i] ? " limit_damping" : "",
                 damping_name(damping[j][j]), limit_damping[j][j] ? " limit_damping" : "", i, j);
    if (mix_flag == SIXTHPOWER)
      error->all(FLERR,
                 "Pair granular/disk: pair_modify mix sixthpower is not implemented "
                 "(types {} and {}): use geometric or arithmetic, or set pair_coeff {} {}",
                 i, j, i, j);
    kn[i][j] = sqrt(kn[i][i] * kn[j][j]);
    damp[i][j] = sqrt(damp[i][i] * damp[j][j]);
    damping[i][j] = damping[i][i];
    limit_damping[i][j] = limit_damping[i][i];
    if (cutoff_type[i][i] > 0.0 && cutoff_type[j][j] > 0.0)
      cutoff_type[i][j] = mix_distance(cutoff_type[i][i], cutoff_type[j][j]);
    else
      cutoff_type[i][j] = -1.0;
  }
  kn[j][i] = kn[i][j];
  damp[j][i] = damp[i][j];
  damping[j][i] = damping[i][j];
  limit_damping[j][i] = limit_damping[i][j];
  cutoff_type[j][i] = cutoff_type[i][j];

  // F = kn delta + (gamma + eta sqrt(meff kn)) vn (vn > 0 on approach)
  eta_tsuji[i][j] = eta_tsuji[j][i] = damping[i][j] == TSUJI ? damp[i][j] : 0.0;
  gamma_velocity[i][j] = gamma_velocity[j][i] = damping[i][j] == VELOCITY ? damp[i][j] : 0.0;

  const int stride = atom->ntypes + 1;
  const double fn_floor = limit_damping[i][j] ? 0.0 : -HUGE_VAL;
  law[i * stride + j] = law[j * stride + i] = Law{kn[i][j], damp[i][j], fn_floor, damping[i][j]};

  // the cutoff: the keyword's, the global one, or from the largest radii
  double cutoff = 0.0;
  if (cutoff_type[i][j] > 0.0) {
    cutoff = cutoff_type[i][j];
  } else if (cutoff_global > 0.0) {
    cutoff = cutoff_global;
  } else if ((maxrad_dynamic[i] > 0.0 && maxrad_dynamic[j] > 0.0) ||
             (maxrad_dynamic[i] > 0.0 && maxrad_frozen[j] > 0.0) ||
             (maxrad_frozen[i] > 0.0 && maxrad_dynamic[j] > 0.0)) {
    cutoff = maxrad_dynamic[i] + maxrad_dynamic[j];
    cutoff = MAX(cutoff, maxrad_frozen[i] + maxrad_dynamic[j]);
    cutoff = MAX(cutoff, maxrad_dynamic[i] + maxrad_frozen[j]);
  } else {
    // no atom of type i or j (yet): the largest pair, not to shrink the bins
    for (int k = 1; k <= atom->ntypes; k++) {
      cutoff = MAX(cutoff, 2.0 * maxrad_dynamic[k]);
      cutoff = MAX(cutoff, 2.0 * maxrad_frozen[k]);
    }
  }
  return cutoff;
}

/* ---------------------------------------------------------------------- */

void PairGranularDisk::write_restart(FILE *fp)
{
  write_restart_settings(fp);
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      fwrite(&setflag[i][j], sizeof(int), 1, fp);
      if (setflag[i][j]) {
        fwrite(&kn[i][j], sizeof(double), 1, fp);
        fwrite(&damp[i][j], sizeof(double), 1, fp);
        fwrite(&cutoff_type[i][j], sizeof(double), 1, fp);
        fwrite(&damping[i][j], sizeof(int), 1, fp);
        fwrite(&limit_damping[i][j], sizeof(int), 1, fp);
      }
    }
}

/* ---------------------------------------------------------------------- */

void PairGranularDisk::read_restart(FILE *fp)
{
  read_restart_settings(fp);
  allocate();
  const int me = comm->me;
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      if (me == 0) utils::sfread(FLERR, &setflag[i][j], sizeof(int), 1, fp, nullptr, error);
      MPI_Bcast(&setflag[i][j], 1, MPI_INT, 0, world);
      if (!setflag[i][j]) continue;
      if (me == 0) {
        utils::sfread(FLERR, &kn[i][j], sizeof(double), 1, fp, nullptr, error);
        utils::sfread(FLERR, &damp[i][j], sizeof(double), 1, fp, nullptr, error);
        utils::sfread(FLERR, &cutoff_type[i][j], sizeof(double), 1, fp, nullptr, error);
        utils::sfread(FLERR, &damping[i][j], sizeof(int), 1, fp, nullptr, error);
        utils::sfread(FLERR, &limit_damping[i][j], sizeof(int), 1, fp, nullptr, error);
      }
      MPI_Bcast(&kn[i][j], 1, MPI_DOUBLE, 0, world);
      MPI_Bcast(&damp[i][j], 1, MPI_DOUBLE, 0, world);
      MPI_Bcast(&cutoff_type[i][j], 1, MPI_DOUBLE, 0, world);
      MPI_Bcast(&damping[i][j], 1, MPI_INT, 0, world);
      MPI_Bcast(&limit_damping[i][j], 1, MPI_INT, 0, world);
    }
}

/* ---------------------------------------------------------------------- */

void PairGranularDisk::write_restart_settings(FILE *fp)
{
  fwrite(&cutoff_global, sizeof(double), 1, fp);
  fwrite(&mix_flag, sizeof(int), 1, fp);
}

/* ---------------------------------------------------------------------- */

void PairGranularDisk::read_restart_settings(FILE *fp)
{
  if (comm->me == 0) {
    utils::sfread(FLERR, &cutoff_global, sizeof(double), 1, fp, nullptr, error);
    utils::sfread(FLERR, &mix_flag, sizeof(int), 1, fp, nullptr, error);
  }
  MPI_Bcast(&cutoff_global, 1, MPI_DOUBLE, 0, world);
  MPI_Bcast(&mix_flag, 1, MPI_INT, 0, world);
}

/* ----------------------------------------------------------------------
   one pair for compute pair/local: fforce = F_n / r, the elastic energy
   returned; svector in pair granular's layout (p1..p12: tangential,
   rolling and twisting entries 0, then delx, dely, delz)
------------------------------------------------------------------------- */

double PairGranularDisk::single(int i, int j, int itype, int jtype, double rsq,
                                double /*factor_coul*/, double /*factor_lj*/, double &fforce)
{
  for (int m = 0; m < single_extra; m++) svector[m] = 0.0;
  fforce = 0.0;
  const double radsum = atom->radius[i] + atom->radius[j];
  if (rsq >= radsum * radsum) return 0.0;

  double **x = atom->x;
  double **v = atom->v;
  const double delx = x[i][0] - x[j][0];
  const double dely = x[i][1] - x[j][1];
  const double r = sqrt(rsq);
  const double rinv = 1.0 / r;
  const double nx = delx * rinv;
  const double ny = dely * rinv;
  const double vnnr = (v[i][0] - v[j][0]) * nx + (v[i][1] - v[j][1]) * ny;
  const Law &c = law[itype * (atom->ntypes + 1) + jtype];
  const double delta = radsum - r;
  double prefactor = c.damp;
  if (c.damping == TSUJI) {
    const double mi = atom->rmass[i];
    const double mj = atom->rmass[j];
    double meff = mi * mj / (mi + mj);
    if (atom->mask[i] & freeze_group_bit) meff = mj;
    if (atom->mask[j] & freeze_group_bit) meff = mi;
    prefactor = c.damp * sqrt(meff * c.kn);
  }
  double fn = c.kn * delta - prefactor * vnnr;
  fn = fn < c.fn_floor ? c.fn_floor : fn;
  fforce = fn * rinv;
  svector[SINGLE_DELX] = delx;
  svector[SINGLE_DELX + 1] = dely;
  svector[SINGLE_DELX + 2] = x[i][2] - x[j][2];
  return 0.5 * c.kn * delta * delta;
}

/* ----------------------------------------------------------------------
   per type pair (dim 2, [itype][jtype], after init): kn, damp (the
   coefficient the force uses: Tsuji's eta for tsuji pairs), and the law in
   one form for every damping model,
     F = kn delta + (gamma + eta sqrt(meff kn)) vn,   vn > 0 on approach
   (eta: tsuji pairs, else 0; gamma: velocity pairs, else 0; read-only,
   init_one derives them from damp); cutoff: the cutoff keyword, -1 if none
------------------------------------------------------------------------- */

void *PairGranularDisk::extract(const char *name, int &dim)
{
  dim = 2;
  if (strcmp(name, "kn") == 0) return (void *) kn;
  if (strcmp(name, "damp") == 0) return (void *) damp;
  if (strcmp(name, "eta") == 0) return (void *) eta_tsuji;
  if (strcmp(name, "gamma") == 0) return (void *) gamma_velocity;
  if (strcmp(name, "cutoff") == 0) return (void *) cutoff_type;
  return nullptr;
}

/* ---------------------------------------------------------------------- */

double PairGranularDisk::memory_usage()
{
  const double n = atom->ntypes + 1.0;
  return n * n * (7.0 * sizeof(double) + 3.0 * sizeof(int) + sizeof(Law));
}

/* ----------------------------------------------------------------------
   the interaction range of an atom and of two radii (neighbor multi)
------------------------------------------------------------------------- */

double PairGranularDisk::atom2cut(int i)
{
  return 2.0 * atom->radius[i];
}

double PairGranularDisk::radii2cut(double r1, double r2)
{
  return r1 + r2;
}
