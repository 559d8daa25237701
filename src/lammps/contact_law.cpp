/* ----------------------------------------------------------------------
   sandswim - the contact law of the pair style: see contact_law.h
------------------------------------------------------------------------- */

#include "contact_law.h"

#include "force.h"
#include "lammps.h"
#include "pair.h"
#include "pair_granular.h"

#include <cstring>

using namespace LAMMPS_NS;

namespace {

// pair granular's model numbers (the enums of pair_granular.cpp, LAMMPS
// 29 Sep 2021: normal HOOKE, HERTZ, HERTZ_MATERIAL, DMT, JKR; damping
// VELOCITY, MASS_VELOCITY, VISCOELASTIC, TSUJI)
enum { GRAN_HOOKE = 0 };
enum { GRAN_VELOCITY = 0, GRAN_MASS_VELOCITY = 1, GRAN_VISCOELASTIC = 2, GRAN_TSUJI = 3 };
const char *const NORMAL_MODEL_NAMES[] = {"hooke", "hertz", "hertz/material", "dmt", "jkr"};

/* ----------------------------------------------------------------------
   read access to pair granular's per-type-pair models and coefficients,
   which it keeps private and offers no extract() for: an explicit template
   instantiation may name private members ([temp.explicit]), and the
   friend it defines hands out the member pointer.  Checked by the
   compiler against the installed pair_granular.h; the values are the
   ones pair granular computes with (after init_one's mixing).  This is
   the only place that reads them: a newer LAMMPS that rewrites pair
   granular stops the build here, and pair granular/disk needs none of it.
------------------------------------------------------------------------- */

template <typename Tag, typename Tag::type Member> struct Grant {
  friend typename Tag::type member(Tag) { return Member; }
};
struct NormalModel {
  using type = int **PairGranular::*;
  friend type member(NormalModel);
};
struct DampingModel {
  using type = int **PairGranular::*;
  friend type member(DampingModel);
};
struct NormalCoeffs {
  using type = double ***PairGranular::*;
  friend type member(NormalCoeffs);
};
template struct Grant<NormalModel, &PairGranular::normal_model>;
template struct Grant<DampingModel, &PairGranular::damping_model>;
template struct Grant<NormalCoeffs, &PairGranular::normal_coeffs>;

// a per-type-pair array of pair granular/disk's extract(), or nullptr
double **disk_array(Pair *pair, const char *name)
{
  int dim = 0;
  auto *a = static_cast<double **>(pair->extract(name, dim));
  return dim == 2 ? a : nullptr;
}

}    // namespace

namespace sandswim {

/* ---------------------------------------------------------------------- */

ContactLaw::ContactLaw(LAMMPS *lmp) : lmp(lmp), kind(NONE), style_name("none")
{
  Force *force = lmp->force;
  if (!force->pair || !force->pair_style) return;
  style_name = force->pair_style;
  if (style_name == "granular/disk")
    kind = DISK;
  else if (style_name == "granular")
    kind = GRANULAR;
}

/* ---------------------------------------------------------------------- */

bool ContactLaw::hooke(int itype, int jtype, PairHookeLaw &law, std::string *model) const
{
  law = PairHookeLaw();
  Pair *pair = lmp->force->pair;
  if (kind == DISK) {
    double **kn = disk_array(pair, "kn");
    double **eta = disk_array(pair, "eta");
    double **gamma = disk_array(pair, "gamma");
    if (!kn || !eta || !gamma) return false;
    law.kn = kn[itype][jtype];
    law.eta = eta[itype][jtype];
    law.gamma = gamma[itype][jtype];
    if (model) *model = "hooke";
    return law.kn > 0.0;
  }
  if (kind != GRANULAR) return false;
  auto *granular = static_cast<PairGranular *>(pair);
  const int normal = (granular->*member(NormalModel()))[itype][jtype];
  if (normal != GRAN_HOOKE) {
    if (model) *model = normal >= 0 && normal <= 4 ? NORMAL_MODEL_NAMES[normal] : "unknown";
    return false;
  }
  if (model) *model = "hooke";
  const double *coeffs = (granular->*member(NormalCoeffs()))[itype][jtype];
  law.kn = coeffs[0];
  const double c = coeffs[1];
  switch ((granular->*member(DampingModel()))[itype][jtype]) {
    case GRAN_TSUJI:
      law.eta = c;
      break;
    case GRAN_VELOCITY:
      law.gamma = c;
      break;
    case GRAN_MASS_VELOCITY:
      law.gamma_mass = c;
      break;
    default:    // viscoelastic grows with the overlap: taken as undamped,
      break;    // the shorter contact time
  }
  return law.kn > 0.0;
}

}    // namespace sandswim
