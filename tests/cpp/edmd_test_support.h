/* ----------------------------------------------------------------------
   sandswim - small helpers the EDMD unit tests share
------------------------------------------------------------------------- */

#ifndef SANDSWIM_TESTS_EDMD_TEST_SUPPORT_H
#define SANDSWIM_TESTS_EDMD_TEST_SUPPORT_H

#include "builders.h"
#include "scene.h"

#include <fstream>
#include <sstream>
#include <string>

namespace sandswim {
namespace edmd {
  namespace test {

    // a file's bytes
    inline std::string slurp(const std::string &path)
    {
      std::ifstream in(path, std::ios::binary);
      std::stringstream b;
      b << in.rdbuf();
      return b.str();
    }

    // an inelastic bed's scene with no cure of collapse: restitution 0.5 for
    // grains and the floor, TC off, gravity, a temperature to start from
    inline Scene inelastic_scene()
    {
      Scene sc;
      sc.gravity = 1.0;
      sc.restitution_grain = 0.5;
      sc.restitution_wall = 0.5;
      sc.tc = 0.0;
      sc.temperature = 0.5;
      return sc;
    }

    // the bed of the collapse watchdog's tests: a 20 x 10 lattice, seed 3
    inline BedSpec inelastic_bed()
    {
      BedSpec b;
      b.columns = 20;
      b.layers = 10;
      b.seed = 3;
      return b;
    }

    // the message of the InputError that f throws ("" if none)
    template <class F> std::string error_of(F f)
    {
      try {
        f();
      } catch (const InputError &e) {
        return e.what();
      }
      return "";
    }

  }    // namespace test
}    // namespace edmd
}    // namespace sandswim

#endif
