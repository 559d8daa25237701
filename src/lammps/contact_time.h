/* ----------------------------------------------------------------------
   sandswim - the one home of the timestep-against-contact-time check

   A Hooke contact (src/model/contact.h) of stiffness kn between masses of
   effective mass meff is a harmonic oscillator of omega = sqrt(kn/meff)
   while it lasts.  Velocity Verlet integrates it
     - not at all past dt = 2/omega (the stability limit: every run diverges);
     - honestly only if the contact time t_c spans many steps: the project's
       rule is at least MIN_STEPS_PER_CONTACT = 20 steps (the presets of
       potentials/ resolve the grain-grain contact in 150, for the
       restitution's sake, potentials/README.md).
   t_c is HookeContact::contact_time (the damped half period); for a
   dashpot at or past critical damping (zeta = eta/2 >= 1, no rebound) the
   undamped pi/omega is used, which is shorter, so the check stays on the
   safe side.

   Used by fix swimmer (swimmer-grain contact), fix wall/lid (lid contact),
   fix wall/disk (wall contact) and fix check/timestep/gran (every type pair
   of the bed); each adds its own prefix and names its masses, the rest of
   the text is this file's, and so are the walls' lightest-atom reduction
   (lightest_atom_mass) and the error-or-warning of a fix's init
   (report_contact_timestep).
------------------------------------------------------------------------- */

#ifndef SANDSWIM_LAMMPS_CONTACT_TIME_H
#define SANDSWIM_LAMMPS_CONTACT_TIME_H

#include "contact.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fmt/format.h"
#include "lammps.h"

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace sandswim {

// fewer steps per contact time than this: a warning (fix check/timestep/gran:
// its default "steps" bound)
constexpr double MIN_STEPS_PER_CONTACT = 20.0;

struct ContactTimestep {
  double kn = 0.0, eta = 0.0, meff = 0.0, dt = 0.0;
  double min_steps = MIN_STEPS_PER_CONTACT;
  double omega = 0.0;           // sqrt(kn/meff), undamped
  double limit = 0.0;           // 2/omega: velocity Verlet's stability limit
  double contact_time = 0.0;    // HookeContact::contact_time (pi/omega if zeta >= 1)
  double steps = 0.0;           // contact_time / dt
  double dt_advised = 0.0;      // contact_time / min_steps: the largest timestep the rule allows

  bool unstable() const { return dt >= limit; }
  bool under_resolved() const { return contact_time < min_steps * dt; }

  // "timestep DT exceeds the stability limit L of the CONTACT (2/omega, ...,
  // meff = M MASSES): use a timestep of at most ..."; masses names where meff
  // comes from, e.g. "of the lightest atom, mass 0.5, and the lid"
  std::string unstable_text(const std::string &contact, const std::string &masses) const
  {
    return fmt::format("timestep {} exceeds the stability limit {} of the {} (2/omega, omega = "
                       "sqrt(kn/meff), kn = {}, meff = {} {}): use a timestep of at most {} "
                       "(contact time {} / {}) or a smaller kn",
                       dt, limit, contact, kn, meff, masses, dt_advised, contact_time, min_steps);
  }

  // "timestep DT resolves the CONTACT time T in N steps, fewer than MIN (...)"
  std::string under_resolved_text(const std::string &contact, const std::string &masses) const
  {
    return fmt::format("timestep {} resolves the {} time {} in {} steps, fewer than {} (kn = {}, "
                       "meff = {} {}): use a timestep of at most {} or a smaller kn",
                       dt, contact, contact_time, steps, min_steps, kn, meff, masses, dt_advised);
  }
};

// kn > 0, eta >= 0 (dimensionless, as in HookeContact), meff > 0, dt > 0
inline ContactTimestep contact_timestep(double kn, double eta, double meff, double dt,
                                        double min_steps = MIN_STEPS_PER_CONTACT)
{
  ContactTimestep c;
  c.kn = kn;
  c.eta = eta;
  c.meff = meff;
  c.dt = dt;
  c.min_steps = min_steps;
  c.omega = std::sqrt(kn / meff);
  c.limit = 2.0 / c.omega;
  c.contact_time = 0.5 * eta < 1.0 ? HookeContact{kn, eta}.contact_time(meff) : M_PI / c.omega;
  c.steps = c.contact_time / dt;
  c.dt_advised = c.contact_time / min_steps;
  return c;
}

// the mass of the lightest finite-size atom of a group (per-atom rmass, else
// the type's mass) over every rank; 0 when the group holds none
inline double lightest_atom_mass(LAMMPS_NS::LAMMPS *lmp, int groupbit)
{
  const LAMMPS_NS::Atom *atom = lmp->atom;
  constexpr double NONE = std::numeric_limits<double>::max();
  double mmin = NONE;
  for (int i = 0; i < atom->nlocal; i++)
    if ((atom->mask[i] & groupbit) && atom->radius[i] > 0.0)
      mmin = std::min(mmin, atom->rmass ? atom->rmass[i] : atom->mass[atom->type[i]]);
  double mmin_all = NONE;
  MPI_Allreduce(&mmin, &mmin_all, 1, MPI_DOUBLE, MPI_MIN, lmp->world);
  return mmin_all < NONE ? mmin_all : 0.0;
}

// a fix's init check: an error past the stability limit, a warning (rank 0)
// below the steps per contact; "PREFIX: " + this file's text
inline void report_contact_timestep(LAMMPS_NS::LAMMPS *lmp, const ContactTimestep &check,
                                    const std::string &prefix, const std::string &contact,
                                    const std::string &masses)
{
  if (check.unstable()) lmp->error->all(FLERR, prefix + ": " + check.unstable_text(contact, masses));
  if (check.under_resolved() && lmp->comm->me == 0)
    lmp->error->warning(FLERR, prefix + ": " + check.under_resolved_text(contact, masses));
}

}    // namespace sandswim

#endif
