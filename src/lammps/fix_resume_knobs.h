/* -*- c++ -*- ----------------------------------------------------------
   sandswim - swimmers in granular media
   fix resume/knobs: a deck's physics knobs (name value pairs: the contact
   preset, the pair style, the timestep), stored in restart files; on a
   resume it refuses a run whose knobs differ from the restart's, naming
   the knob, the restart's value and this run's (a run whose two halves
   have different physics otherwise runs without a word).  It does
   nothing else.

     fix ID group resume/knobs NAME VALUE [NAME VALUE ...]

   Values compare as numbers when both are numbers (5e-5 == 0.00005), as
   text otherwise.  A knob the restart does not hold is not compared.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(resume/knobs,FixResumeKnobs);
// clang-format on
#else

#ifndef LMP_FIX_RESUME_KNOBS_H
#define LMP_FIX_RESUME_KNOBS_H

#include "fix.h"

#include <string>
#include <utility>
#include <vector>

namespace LAMMPS_NS {

class FixResumeKnobs : public Fix {
 public:
  FixResumeKnobs(class LAMMPS *, int, char **);
  int setmask() override { return 0; }
  void write_restart(FILE *) override;
  void restart(char *) override;

 private:
  std::vector<std::pair<std::string, std::string>> knobs;
};

}    // namespace LAMMPS_NS

#endif
#endif
