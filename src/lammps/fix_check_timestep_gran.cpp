/* ----------------------------------------------------------------------
   sandswim - swimmers in granular media
   fix check/timestep/gran: see fix_check_timestep_gran.h and
   docs/fix_check_timestep_gran.rst.

   At setup and on every N-th step (end_of_step; other steps cost nothing):
     contact times  the lightest atom of each type in the group (MPI_MIN,
                    the smallest ID among equals), then per type pair the
                    Hooke law of the pair style (contact_law.h: granular/disk
                    or granular; or the kn and restitution given) ->
                    contact_time.h -> steps per contact
     overlaps       the pair style's neighbor list: the deepest overlap
                    relative to the smaller radius (MPI_MAX, ties to the
                    smallest pair of IDs)
     speeds         the fastest atom (MPI_MAX, ties to the smallest ID) and
                    the smallest radius of the group (MPI_MIN)
     walls          every fix wall/disk and wall/lid: the deepest overlap of
                    an atom of the group with a wall or the lid, relative to
                    its radius (MPI_MAX, ties to the smallest ID); at 1 the
                    centre is at the wall and the atom is lost through it
   Every reduction breaks ties by atom ID, never by rank, so 1, 2 or 4
   ranks give the same atoms and values.
------------------------------------------------------------------------- */

#include "fix_check_timestep_gran.h"

#include "contact.h"
#include "contact_law.h"
#include "contact_time.h"
#include "fix_wall_lid.h"
#include "style_args.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "pair.h"
#include "update.h"
#include "utils.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {

// of the smaller radius (10% of its diameter): the medium preset's bed under
// the paper's lid reaches 0.08 (examples/bulk), the soft preset's about 0.4
constexpr double DEFAULT_OVERLAP = 0.2;
constexpr double DEFAULT_TRAVEL = 0.1;    // of the smallest radius, per step
// with action warn, a value this many times past its bound is an error all
// the same (with the defaults: an overlap as deep as the smaller radius, a
// step of half the smallest radius)
constexpr double HARD_FACTOR = 5.0;
// a criterion warns again in a run once its value has doubled (halved, for
// the steps per contact) since its last warning
constexpr double REWARN_FACTOR = 2.0;
constexpr double BIG = std::numeric_limits<double>::max();

}    // namespace

/* ---------------------------------------------------------------------- */

FixCheckTimestepGran::FixCheckTimestepGran(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), min_steps(sandswim::MIN_STEPS_PER_CONTACT), overlap_bound(DEFAULT_OVERLAP),
    travel_bound(DEFAULT_TRAVEL), action_error(0), user_law(0), user_kn(0.0), user_eta(0.0),
    pair_law_available(0), said_pair(0), said_no_list(0), said_wall_gran(0)
{
  if (narg < 4)
    error->all(FLERR,
               "Fix check/timestep/gran: needs N, the number of steps between checks "
               "(fix ID group check/timestep/gran N keyword value ...)");
  if (!utils::is_integer(arg[3]))
    error->all(FLERR, "Fix check/timestep/gran: N {} must be a positive integer", arg[3]);
  nevery = utils::inumeric(FLERR, arg[3], false, lmp);
  if (nevery <= 0)
    error->all(FLERR, "Fix check/timestep/gran: N {} must be a positive integer", arg[3]);

  double kn = 0.0, restitution = 0.0;
  sandswim::StyleArgs args(lmp, "Fix check/timestep/gran");
  for (int iarg = 4; iarg < narg; iarg += 2) {
    const std::string key = arg[iarg];
    if (iarg + 1 >= narg)
      error->all(FLERR, "Fix check/timestep/gran: keyword {} needs a value", key);
    const char *val = arg[iarg + 1];
    args.once(key, val);
    if (key == "steps") {
      min_steps = args.number(key, val);
      if (!(min_steps > 0.0))
        error->all(FLERR, "Fix check/timestep/gran: steps {} must be positive", val);
    } else if (key == "overlap") {
      overlap_bound = args.number(key, val);
      if (!(overlap_bound > 0.0))
        error->all(FLERR, "Fix check/timestep/gran: overlap {} must be positive", val);
      // a bound of a whole radius fires only once a centre is at its
      // neighbour's surface or through a wall: legal (it lifts the check) but
      // surely a mistake otherwise
      if (overlap_bound >= 1.0 && comm->me == 0)
        error->warning(FLERR,
                       "Fix check/timestep/gran: overlap {} is relative to the smaller radius: "
                       "at 1 a centre reaches the other disk's surface and an atom is through "
                       "a wall, so this bound lifts the overlap check (the default is {})",
                       val, DEFAULT_OVERLAP);
    } else if (key == "travel") {
      travel_bound = args.number(key, val);
      if (!(travel_bound > 0.0))
        error->all(FLERR, "Fix check/timestep/gran: travel {} must be positive", val);
      if (travel_bound >= 1.0 && comm->me == 0)
        error->warning(FLERR,
                       "Fix check/timestep/gran: travel {} is relative to the smallest radius: "
                       "a step of a whole radius jumps into a neighbour before any force acts, "
                       "so this bound lifts the travel check (the default is {})",
                       val, DEFAULT_TRAVEL);
    } else if (key == "action") {
      if (strcmp(val, "warn") == 0)
        action_error = 0;
      else if (strcmp(val, "error") == 0)
        action_error = 1;
      else
        error->all(FLERR, "Fix check/timestep/gran: action {} must be warn or error", val);
    } else if (key == "kn") {
      kn = args.number(key, val);
      if (!(kn > 0.0)) error->all(FLERR, "Fix check/timestep/gran: kn {} must be positive", val);
    } else if (key == "restitution") {
      restitution = args.number(key, val);
      const std::string problem = sandswim::restitution_problem("restitution", restitution);
      if (!problem.empty()) error->all(FLERR, "Fix check/timestep/gran: " + problem);
    } else {
      error->all(FLERR, "Fix check/timestep/gran: unknown keyword {}", key);
    }
  }
  if (args.has("kn") != args.has("restitution"))
    error->all(FLERR,
               "Fix check/timestep/gran: keyword {} needs {} too (the Hooke law to check: "
               "e.g. kn ${{kn_grain}} restitution ${{restitution_grain}} of the preset)",
               args.has("kn") ? "kn" : "restitution", args.has("kn") ? "restitution" : "kn");
  if (args.has("kn")) {
    user_law = 1;
    user_kn = kn;
    user_eta = sandswim::hooke_eta_for_restitution(restitution);
  }

  vector_flag = 1;
  size_vector = NOUTPUTS;
  global_freq = nevery;
  extvector = 0;
  for (double &v : values) v = 0.0;
  for (double &w : warned) w = 0.0;
}

/* ---------------------------------------------------------------------- */

int FixCheckTimestepGran::setmask()
{
  return END_OF_STEP;
}

/* ---------------------------------------------------------------------- */

void FixCheckTimestepGran::init()
{
  if (!atom->radius_flag)
    error->all(FLERR, "Fix check/timestep/gran: needs per-atom radii (atom_style sphere)");
  const sandswim::ContactLaw law(lmp);
  pair_law_available = law.available();
  if (user_law || said_pair || comm->me != 0) return;
  said_pair = 1;
  if (!pair_law_available) {
    error->warning(FLERR,
                   "Fix check/timestep/gran {}: pair style {} is not granular: the contact "
                   "times are not checked; give kn and restitution (e.g. kn ${{kn_grain}} "
                   "restitution ${{restitution_grain}} of the preset) to check them",
                   id, law.style());
    return;
  }
  const int ntypes = atom->ntypes;
  for (int i = 1; i <= ntypes; i++)
    for (int j = i; j <= ntypes; j++) {
      sandswim::PairHookeLaw hooke;
      std::string model;
      if (!law.hooke(i, j, hooke, &model) && model != "hooke")
        error->warning(FLERR,
                       "Fix check/timestep/gran {}: the type {}-{} contact of pair {} is "
                       "{}, not hooke: its contact time depends on the impact speed and is not "
                       "checked; give kn and restitution to check a Hooke law instead",
                       id, i, j, law.style(), model);
    }
}

/* ---------------------------------------------------------------------- */

void FixCheckTimestepGran::setup(int /*vflag*/)
{
  for (double &w : warned) w = 0.0;
  check();
}

/* ---------------------------------------------------------------------- */

void FixCheckTimestepGran::end_of_step()
{
  check();
}

/* ---------------------------------------------------------------------- */

double FixCheckTimestepGran::compute_vector(int n)
{
  return values[n];
}

/* ---------------------------------------------------------------------- */

void FixCheckTimestepGran::check()
{
  values[CHECK_STEP] = static_cast<double>(update->ntimestep);
  check_contact_times();
  check_overlaps();
  check_speeds();
  check_walls();
}

/* ----------------------------------------------------------------------
   the Hooke law of a type pair: from kn and restitution if given, else the
   pair style's (contact_law.h); eta is HookeContact's dimensionless damping
   of the pair's dashpot at this effective mass (PairHookeLaw::eta_at)
------------------------------------------------------------------------- */

bool FixCheckTimestepGran::pair_law(int itype, int jtype, double meff, double &kn,
                                    double &eta) const
{
  if (user_law) {
    kn = user_kn;
    eta = user_eta;
    return true;
  }
  if (!pair_law_available) return false;
  sandswim::PairHookeLaw law;
  if (!sandswim::ContactLaw(lmp).hooke(itype, jtype, law)) return false;
  kn = law.kn;
  eta = law.eta_at(meff);
  return true;
}

/* ----------------------------------------------------------------------
   (a) the timestep against the contact time of every type pair of the
   group, at the lightest atom of each type
------------------------------------------------------------------------- */

void FixCheckTimestepGran::check_contact_times()
{
  const int ntypes = atom->ntypes;
  const int nlocal = atom->nlocal;
  const int *mask = atom->mask;
  const int *type = atom->type;
  const tagint *tag = atom->tag;
  const double *radius = atom->radius;
  const double *rmass = atom->rmass;
  const double *mass = atom->mass;
  auto mass_of = [&](int i) {
    return rmass ? rmass[i] : mass[type[i]];
  };

  std::vector<double> mmin(ntypes + 1, BIG), mmin_all(ntypes + 1);
  for (int i = 0; i < nlocal; i++)
    if ((mask[i] & groupbit) && radius[i] > 0.0)
      mmin[type[i]] = std::min(mmin[type[i]], mass_of(i));
  MPI_Allreduce(mmin.data(), mmin_all.data(), ntypes + 1, MPI_DOUBLE, MPI_MIN, world);
  std::vector<tagint> idmin(ntypes + 1, MAXTAGINT), idmin_all(ntypes + 1);
  for (int i = 0; i < nlocal; i++)
    if ((mask[i] & groupbit) && radius[i] > 0.0 && mass_of(i) == mmin_all[type[i]])
      idmin[type[i]] = std::min(idmin[type[i]], tag[i]);
  MPI_Allreduce(idmin.data(), idmin_all.data(), ntypes + 1, MPI_LMP_TAGINT, MPI_MIN, world);

  const double dt = update->dt;
  bool found = false;
  sandswim::ContactTimestep worst;
  int wi = 0, wj = 0;
  for (int i = 1; i <= ntypes; i++) {
    if (mmin_all[i] == BIG) continue;
    for (int j = i; j <= ntypes; j++) {
      if (mmin_all[j] == BIG) continue;
      if (neighbor->nex_type && neighbor->ex_type[i][j]) continue;
      const double meff = sandswim::effective_mass(mmin_all[i], mmin_all[j]);
      double kn = 0.0, eta = 0.0;
      if (!pair_law(i, j, meff, kn, eta)) continue;
      const auto c = sandswim::contact_timestep(kn, eta, meff, dt, min_steps);
      if (!found || c.steps < worst.steps) {
        worst = c;
        wi = i;
        wj = j;
        found = true;
      }
    }
  }
  values[STEPS_PER_CONTACT] = found ? worst.steps : 0.0;
  values[DT_ADVISED] = found ? worst.dt_advised : 0.0;
  // the message is made only when there is something to report
  if (!found || !(worst.unstable() || worst.under_resolved())) return;

  const std::string contact = fmt::format("type {}-{} contact", wi, wj);
  const std::string masses = wi == wj
      ? fmt::format("of two of the lightest atoms of type {} (atom {}, mass {})", wi, idmin_all[wi],
                    mmin_all[wi])
      : fmt::format("of the lightest atoms of types {} and {} (atoms {} and {}, masses "
                    "{} and {})",
                    wi, wj, idmin_all[wi], idmin_all[wj], mmin_all[wi], mmin_all[wj]);
  if (worst.unstable())
    report(STEPS, worst.steps, true, worst.unstable_text(contact, masses));
  else if (worst.under_resolved())
    report(STEPS, worst.steps, false, worst.under_resolved_text(contact, masses));
}

/* ----------------------------------------------------------------------
   (b) the deepest overlap of two atoms of the group, relative to the
   smaller radius, from the pair style's neighbor list (every pair the pair
   style can see; pairs it excludes are not its contacts)
------------------------------------------------------------------------- */

void FixCheckTimestepGran::check_overlaps()
{
  NeighList *list = force->pair ? force->pair->list : nullptr;
  if (!list || !force->pair->finitecutflag) {
    if (!said_no_list && comm->me == 0)
      error->warning(FLERR,
                     "Fix check/timestep/gran {}: pair style {} has no neighbor list of "
                     "finite-size atoms (a granular pair style): the overlaps are not checked",
                     id, force->pair_style ? force->pair_style : "none");
    said_no_list = 1;
    values[OVERLAP_RATIO] = values[OVERLAP] = 0.0;
    values[OVERLAP_ATOM_I] = values[OVERLAP_ATOM_J] = 0.0;
    return;
  }
  const double *const *x = atom->x;
  const double *radius = atom->radius;
  const int *mask = atom->mask;
  const int *type = atom->type;
  const tagint *tag = atom->tag;

  // the local deepest: ratio, then the smallest (lo, hi) pair of IDs among equals
  double best = 0.0;
  tagint best_lo = MAXTAGINT, best_hi = MAXTAGINT;
  double best_delta = 0.0, best_r = 0.0;
  int best_ti = 0, best_tj = 0;
  const int inum = list->inum;
  for (int ii = 0; ii < inum; ii++) {
    const int i = list->ilist[ii];
    if (!(mask[i] & groupbit) || !(radius[i] > 0.0)) continue;
    const int *jlist = list->firstneigh[i];
    const int jnum = list->numneigh[i];
    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      if (!(mask[j] & groupbit) || !(radius[j] > 0.0)) continue;
      const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
      const double rsq = dx * dx + dy * dy + dz * dz;
      const double radsum = radius[i] + radius[j];
      if (rsq >= radsum * radsum) continue;
      const double delta = radsum - std::sqrt(rsq);
      const double rsmall = std::min(radius[i], radius[j]);
      const double ratio = delta / rsmall;
      const tagint lo = std::min(tag[i], tag[j]), hi = std::max(tag[i], tag[j]);
      if (ratio > best ||
          (ratio == best && ratio > 0.0 && (lo < best_lo || (lo == best_lo && hi < best_hi)))) {
        best = ratio;
        best_lo = lo;
        best_hi = hi;
        best_delta = delta;
        best_r = rsmall;
        const bool i_first = tag[i] == lo;
        best_ti = i_first ? type[i] : type[j];
        best_tj = i_first ? type[j] : type[i];
      }
    }
  }
  double best_all;
  MPI_Allreduce(&best, &best_all, 1, MPI_DOUBLE, MPI_MAX, world);
  tagint lo = best == best_all ? best_lo : MAXTAGINT, lo_all;
  MPI_Allreduce(&lo, &lo_all, 1, MPI_LMP_TAGINT, MPI_MIN, world);
  tagint hi = best == best_all && best_lo == lo_all ? best_hi : MAXTAGINT, hi_all;
  MPI_Allreduce(&hi, &hi_all, 1, MPI_LMP_TAGINT, MPI_MIN, world);
  const bool mine = best == best_all && best_lo == lo_all && best_hi == hi_all;
  double info[4] = {mine ? best_delta : -1.0, mine ? best_r : -1.0,
                    mine ? static_cast<double>(best_ti) : -1.0,
                    mine ? static_cast<double>(best_tj) : -1.0};
  double info_all[4];
  MPI_Allreduce(info, info_all, 4, MPI_DOUBLE, MPI_MAX, world);

  if (!(best_all > 0.0)) {
    values[OVERLAP_RATIO] = values[OVERLAP] = 0.0;
    values[OVERLAP_ATOM_I] = values[OVERLAP_ATOM_J] = 0.0;
    return;
  }
  values[OVERLAP_RATIO] = best_all;
  values[OVERLAP] = info_all[0];
  values[OVERLAP_ATOM_I] = static_cast<double>(lo_all);
  values[OVERLAP_ATOM_J] = static_cast<double>(hi_all);
  if (!(best_all > overlap_bound)) return;

  const int ti = static_cast<int>(info_all[2]), tj = static_cast<int>(info_all[3]);
  double kn = 0.0, eta = 0.0;
  std::string advice;
  if (pair_law(ti, tj, 1.0, kn, eta)) {
    // a loaded contact's overlap falls as 1/kn; the timestep scaled by
    // sqrt(kn/kn_new) keeps the steps per contact
    const double kn_new = kn * best_all / overlap_bound;
    advice = fmt::format("use a stiffer contact, kn of at least {} for this pair instead of {} (a "
                         "loaded contact's overlap falls as 1/kn; the presets of potentials/ "
                         "step by 10), with a timestep of at most {} (this one times "
                         "sqrt(kn/kn_new))",
                         kn_new, kn, update->dt * std::sqrt(kn / kn_new));
  } else {
    advice = "use a stiffer contact (a larger kn; the presets of potentials/ step by 10) with a "
             "timestep reduced as the square root of kn";
  }
  report(OVERLAPS, best_all, best_all >= HARD_FACTOR * overlap_bound,
         fmt::format("atoms {} and {} (types {} and {}) overlap by {}, {} of the smaller radius "
                     "{}, more than {}: the contact is too soft for its load or impact, or the "
                     "timestep too large for it: {}",
                     lo_all, hi_all, ti, tj, info_all[0], best_all, info_all[1], overlap_bound,
                     advice));
}

/* ----------------------------------------------------------------------
   (c) the distance the fastest atom of the group travels in one step,
   relative to the smallest radius of the group
------------------------------------------------------------------------- */

void FixCheckTimestepGran::check_speeds()
{
  const int nlocal = atom->nlocal;
  const int *mask = atom->mask;
  const tagint *tag = atom->tag;
  const double *radius = atom->radius;
  const double *const *v = atom->v;

  double vsq = -1.0, rmin = BIG;
  tagint who = MAXTAGINT;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    if (radius[i] > 0.0) rmin = std::min(rmin, radius[i]);
    const double s = v[i][0] * v[i][0] + v[i][1] * v[i][1] + v[i][2] * v[i][2];
    if (s > vsq || (s == vsq && tag[i] < who)) {
      vsq = s;
      who = tag[i];
    }
  }
  double vsq_all, rmin_all;
  MPI_Allreduce(&vsq, &vsq_all, 1, MPI_DOUBLE, MPI_MAX, world);
  MPI_Allreduce(&rmin, &rmin_all, 1, MPI_DOUBLE, MPI_MIN, world);
  tagint mine = vsq == vsq_all ? who : MAXTAGINT, who_all;
  MPI_Allreduce(&mine, &who_all, 1, MPI_LMP_TAGINT, MPI_MIN, world);

  if (vsq_all < 0.0 || rmin_all == BIG) {    // no atom, or no finite-size atom
    values[SPEED] = values[TRAVEL_RATIO] = values[SPEED_ATOM] = 0.0;
    return;
  }
  const double speed = std::sqrt(vsq_all);
  const double dt = update->dt;
  const double travel = speed * dt / rmin_all;
  values[SPEED] = speed;
  values[SPEED_ATOM] = static_cast<double>(who_all);
  values[TRAVEL_RATIO] = travel;
  if (!(travel > travel_bound)) return;
  report(TRAVEL, travel, travel >= HARD_FACTOR * travel_bound,
         fmt::format("atom {} moves at speed {}: {} per step, {} of the smallest radius {}, more "
                     "than {} (in one step it can move that deep into a neighbour before any "
                     "force acts): reduce the timestep to at most {}",
                     who_all, speed, speed * dt, travel, rmin_all, travel_bound,
                     travel_bound * rmin_all / speed));
}

/* ----------------------------------------------------------------------
   (d) the deepest overlap of an atom of the group with a wall (fix
   wall/disk: its planes y = lo, hi) or the lid (fix wall/lid: its height),
   relative to the atom's radius: a wall too soft for its load, or a
   timestep too large for it, lets atoms through (at 1 the centre is at the
   wall).  Stock fix wall/gran gives no geometry to read: not checked (said
   once in the log; fix wall/disk is the same wall for frictionless disks)
------------------------------------------------------------------------- */

void FixCheckTimestepGran::check_walls()
{
  const double *const *x = atom->x;
  const double *radius = atom->radius;
  const int *mask = atom->mask;
  const tagint *tag = atom->tag;
  const int nlocal = atom->nlocal;

  // the local deepest over every wall: ratio, then the smallest ID; its wall
  double best = 0.0, best_delta = 0.0, best_r = 0.0;
  tagint best_tag = MAXTAGINT;
  int best_fix = -1;
  auto offer = [&](int i, double delta, int ifix) {
    if (!(delta > 0.0)) return;
    const double ratio = delta / radius[i];
    if (ratio > best || (ratio == best && tag[i] < best_tag)) {
      best = ratio;
      best_delta = delta;
      best_r = radius[i];
      best_tag = tag[i];
      best_fix = ifix;
    }
  };
  for (int ifix = 0; ifix < modify->nfix; ifix++) {
    Fix *f = modify->fix[ifix];
    int dim = 0;
    if (strcmp(f->style, "wall/lid") == 0) {
      auto lid = dynamic_cast<FixWallLid *>(f);
      const auto *height = static_cast<const double *>(f->extract("height", dim));
      if (!lid || !height) continue;
      const int axis = lid->vertical_axis();
      for (int i = 0; i < nlocal; i++)
        if ((mask[i] & groupbit) && (mask[i] & f->groupbit) && radius[i] > 0.0)
          offer(i, radius[i] - (*height - x[i][axis]), ifix);
    } else if (strcmp(f->style, "wall/disk") == 0) {
      const auto *lo = static_cast<const double *>(f->extract("lo", dim));
      const auto *hi = static_cast<const double *>(f->extract("hi", dim));
      for (int i = 0; i < nlocal; i++) {
        if (!(mask[i] & groupbit) || !(mask[i] & f->groupbit) || !(radius[i] > 0.0)) continue;
        if (lo) offer(i, radius[i] - (x[i][1] - *lo), ifix);
        if (hi) offer(i, radius[i] - (*hi - x[i][1]), ifix);
      }
    } else if (utils::strmatch(f->style, "^wall/gran") && !said_wall_gran) {
      said_wall_gran = 1;
      if (comm->me == 0)
        utils::logmesg(lmp,
                       "fix check/timestep/gran {}: the contacts of fix {} (style {}) are not "
                       "checked (its geometry is not readable); fix wall/disk is the same wall "
                       "for frictionless disks and is checked\n",
                       id, f->id, f->style);
    }
  }
  double best_all;
  MPI_Allreduce(&best, &best_all, 1, MPI_DOUBLE, MPI_MAX, world);
  tagint who = best == best_all ? best_tag : MAXTAGINT, who_all;
  MPI_Allreduce(&who, &who_all, 1, MPI_LMP_TAGINT, MPI_MIN, world);
  const bool mine = best == best_all && best_tag == who_all;
  double info[3] = {mine ? best_delta : -1.0, mine ? best_r : -1.0,
                    mine ? static_cast<double>(best_fix) : -1.0};
  double info_all[3];
  MPI_Allreduce(info, info_all, 3, MPI_DOUBLE, MPI_MAX, world);
  if (!(best_all > 0.0)) {
    values[WALL_OVERLAP_RATIO] = values[WALL_OVERLAP_ATOM] = 0.0;
    return;
  }
  values[WALL_OVERLAP_RATIO] = best_all;
  values[WALL_OVERLAP_ATOM] = static_cast<double>(who_all);
  if (!(best_all > overlap_bound)) return;

  Fix *wall = modify->fix[static_cast<int>(info_all[2])];
  int dim = 0;
  const auto *kn = static_cast<const double *>(wall->extract("kn", dim));
  std::string advice =
      "use a stiffer wall (a larger kn) with a timestep reduced as the square root of kn";
  if (kn) {
    const double kn_new = *kn * best_all / overlap_bound;
    advice = fmt::format("use a stiffer wall, kn of at least {} instead of {} (a loaded "
                         "contact's overlap falls as 1/kn), with a timestep of at most {} (this "
                         "one times sqrt(kn/kn_new))",
                         kn_new, *kn, update->dt * std::sqrt(*kn / kn_new));
  }
  const bool lid = strcmp(wall->style, "wall/lid") == 0;
  report(WALLS, best_all, best_all >= std::min(1.0, HARD_FACTOR * overlap_bound),
         fmt::format("atom {} overlaps {} of fix {} ({}) by {}, {} of its radius {}, more than "
                     "{}: the wall contact is too soft for its load or impact (at 1 the atom "
                     "is through it), or the timestep too large for it: {}",
                     who_all, lid ? "the lid" : "the wall", wall->id, wall->style, info_all[0],
                     best_all, info_all[1], overlap_bound, advice));
}

/* ----------------------------------------------------------------------
   a violated bound: an error if hard or with action error, else a warning
   (the first of the run, then each time the value has doubled; for the
   steps per contact, halved).  Every rank calls this with the same values.
------------------------------------------------------------------------- */

void FixCheckTimestepGran::report(Criterion which, double value, bool hard, const std::string &text)
{
  const std::string message =
      fmt::format("Fix check/timestep/gran {}: step {}: {}", id, update->ntimestep, text);
  if (hard || action_error) error->all(FLERR, message);
  double &last = warned[which];
  const bool worse = which == STEPS ? value <= last / REWARN_FACTOR : value >= REWARN_FACTOR * last;
  if (last != 0.0 && !worse) return;
  last = value;
  if (comm->me == 0) error->warning(FLERR, message);
}
