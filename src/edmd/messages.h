/* ----------------------------------------------------------------------
   sandswim - event-driven engine (internal): what messages say of
   numbers and disks
------------------------------------------------------------------------- */

#ifndef SANDSWIM_EDMD_MESSAGES_H
#define SANDSWIM_EDMD_MESSAGES_H

#include "state.h"

#include <cstdio>
#include <string>

namespace sandswim {
namespace edmd {

  // a number in a message: 10 significant digits
  inline std::string message_number(double v)
  {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%.10g", v);
    return buf;
  }

  inline const char *kind_name(uint8_t k)
  {
    return k == GRAIN        ? "grain"
        : k == ANTERIOR      ? "anterior swimmer disk"
        : k == POSTERIOR     ? "posterior swimmer disk"
                             : "driven disk";
  }

}    // namespace edmd
}    // namespace sandswim

#endif
