/* ----------------------------------------------------------------------
   sandswim - the contact law of the pair style, one interface for the fixes

   A fix that needs the grains' contact law (the stability guard, fix
   check/timestep/gran) asks here, never a pair style's internals.  Every
   law it reads is the Hooke normal force of pair granular's form
     F = kn delta + (gamma + gamma_mass meff + eta sqrt(meff kn)) vn
   (vn > 0 on approach) per type pair:
     granular/disk  the plugin's kernel: through its documented extract()
                    ("kn", "eta", "gamma"; docs/pair_granular_disk.rst)
     granular       stock pair granular, the reference style: it offers no
                    extract() of these, so its coefficients are read here,
                    in this one place (contact_law.cpp says how), and its
                    non-Hooke models are named, not read
   Any other pair style gives no law (available() is false).
------------------------------------------------------------------------- */

#ifndef SANDSWIM_CONTACT_LAW_H
#define SANDSWIM_CONTACT_LAW_H

#include <cmath>
#include <string>

namespace LAMMPS_NS {
class LAMMPS;
}

namespace sandswim {

// one type pair's Hooke law: F = kn delta + damping(meff) vn
struct PairHookeLaw {
  double kn = 0.0;
  double eta = 0.0;           // dimensionless: times sqrt(meff kn) (Tsuji damping)
  double gamma = 0.0;         // force per velocity (velocity damping)
  double gamma_mass = 0.0;    // force per velocity and mass (mass_velocity damping)

  // contact.h's dimensionless damping of the pair at this effective mass
  double eta_at(double meff) const
  {
    const double e = eta + (gamma + gamma_mass * meff) / std::sqrt(meff * kn);
    return e >= 0.0 ? e : 0.0;
  }
};

class ContactLaw {
 public:
  // the law of the pair style of this LAMMPS as it is now (call in init())
  explicit ContactLaw(LAMMPS_NS::LAMMPS *lmp);

  // the pair style gives its law
  bool available() const { return kind != NONE; }
  // the pair style's name ("none" without one)
  const std::string &style() const { return style_name; }
  // the Hooke law of a type pair; false (and the model's name) otherwise
  bool hooke(int itype, int jtype, PairHookeLaw &law, std::string *model = nullptr) const;

 private:
  enum Kind { NONE, DISK, GRANULAR };
  LAMMPS_NS::LAMMPS *lmp;
  Kind kind;
  std::string style_name;
};

}    // namespace sandswim

#endif
