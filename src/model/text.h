/* ----------------------------------------------------------------------
   sandswim - numbers in messages and files: the shortest text that reads
   back as the same double (so an error names the value the user typed,
   and a file written and read again holds the same bits)
------------------------------------------------------------------------- */

#ifndef SANDSWIM_MODEL_TEXT_H
#define SANDSWIM_MODEL_TEXT_H

#include <cstdio>
#include <cstdlib>
#include <string>

namespace sandswim {

inline std::string number_text(double v)
{
  char buf[32];
  for (int digits = 6; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof(buf), "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

}    // namespace sandswim

#endif
