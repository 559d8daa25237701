/* ----------------------------------------------------------------------
   sandswim - the soft-sphere contact law both the bed's preset
   (pair_style granular hooke ... damping tsuji) and our own contacts
   (fix swimmer's disk-grain contacts, fix wall/lid) use.

   Normal force on the pair, positive = repulsive:
     F = kn * delta - eta * sqrt(meff * kn) * vn,    delta = ri + rj - r > 0
   vn = d(delta)/dt with the opposite sign convention of LAMMPS' vnnr:
   vn > 0 while the pair approaches.  Here  vn = -(relative normal velocity
   of separation), so the damping force opposes approach and separation.
   Contact energy (elastic part): kn delta^2 / 2.

   For this linear spring-dashpot the restitution at the instant delta
   returns to zero is, for any meff (so independent of the two masses):
     e = exp(-pi zeta / sqrt(1 - zeta^2)),   zeta = eta / 2
   Contact duration: t_c = pi / sqrt(kn/meff - (eta/2)^2 kn/meff).

   LAMMPS' "damping tsuji" does not take eta: it maps the typed value c
   through Tsuji's polynomial (fitted for Hertz) to eta = poly(c).  The
   value to type for a target e with Hooke is tsuji_input_for_restitution().
------------------------------------------------------------------------- */

#ifndef SANDSWIM_MODEL_CONTACT_H
#define SANDSWIM_MODEL_CONTACT_H

#include "text.h"

#include <cmath>
#include <string>

namespace sandswim {

/* ----------------------------------------------------------------------
   the valid range of a restitution, one for every contact of both engines:
   (0, 1] (e = 0 has no spring-dashpot equivalent); empty when valid, else
   a message naming it, e.g. "restitution_swimmer 0 must be in (0, 1]"
------------------------------------------------------------------------- */

inline std::string restitution_problem(const std::string &name, double e)
{
  if (e > 0.0 && e <= 1.0) return {};
  return name + " " + number_text(e) + " must be in (0, 1]";
}

/* ----------------------------------------------------------------------
   eta for a target restitution e in (0, 1]  (e = 1: eta = 0)
------------------------------------------------------------------------- */

inline double hooke_eta_for_restitution(double e)
{
  if (e >= 1.0) return 0.0;
  const double l = std::log(e);
  const double zeta = -l / std::sqrt(M_PI * M_PI + l * l);
  return 2.0 * zeta;
}

inline double hooke_restitution_for_eta(double eta)
{
  const double zeta = 0.5 * eta;
  if (zeta <= 0.0) return 1.0;
  if (zeta >= 1.0) return 0.0;
  return std::exp(-M_PI * zeta / std::sqrt(1.0 - zeta * zeta));
}

/* ----------------------------------------------------------------------
   Tsuji's polynomial, as LAMMPS 29Sep2021 pair_granular.cpp evaluates it
   for "damping tsuji" (coeff typed in pair_coeff -> eta)
------------------------------------------------------------------------- */

inline double tsuji_polynomial(double c)
{
  const double c2 = c * c, c3 = c2 * c, c4 = c3 * c, c5 = c4 * c, c6 = c5 * c;
  return 1.2728 - 4.2783 * c + 11.087 * c2 - 22.348 * c3 + 27.467 * c4 - 18.022 * c5 + 4.8218 * c6;
}

/* ----------------------------------------------------------------------
   the value to type after "hooke kn" with "damping tsuji" so that the
   Hooke contact has restitution e (bisection: the polynomial decreases
   monotonically on [0.01, 1])
------------------------------------------------------------------------- */

inline double tsuji_input_for_restitution(double e)
{
  const double target = hooke_eta_for_restitution(e);
  double lo = 0.01, hi = 1.0;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (tsuji_polynomial(mid) > target)
      lo = mid;
    else
      hi = mid;
  }
  return 0.5 * (lo + hi);
}

/* ----------------------------------------------------------------------
   one Hooke contact
------------------------------------------------------------------------- */

struct HookeContact {
  double kn = 0.0;     // normal stiffness (force per overlap)
  double eta = 0.0;    // dimensionless damping, 0 = elastic

  static HookeContact with_restitution(double kn, double e)
  {
    return HookeContact{kn, hooke_eta_for_restitution(e)};
  }

  // normal force magnitude (positive = repulsive) at overlap delta > 0,
  // approach rate vn = d(delta)/dt, effective mass meff
  double force(double delta, double vn, double meff) const
  {
    double f = kn * delta;
    if (eta > 0.0) f += eta * std::sqrt(meff * kn) * vn;
    return f;
  }
  double energy(double delta) const { return 0.5 * kn * delta * delta; }
  // duration of a binary collision at effective mass meff
  double contact_time(double meff) const
  {
    const double w0sq = kn / meff;
    const double zeta = 0.5 * eta;
    return M_PI / std::sqrt(w0sq * (1.0 - zeta * zeta));
  }
};

inline double effective_mass(double mi, double mj)
{
  return mi * mj / (mi + mj);
}

}    // namespace sandswim

#endif
