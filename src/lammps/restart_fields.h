/* -*- c++ -*- ----------------------------------------------------------
   sandswim - swimmers in granular media
   The global restart data of a fix as one table of fields: the fix lists
   its stored fields once, in one order, in a visit(v) member, and
   write_restart() and restart() both go through that list:
     [version, number of fields, field 1, field 2, ...]   (all doubles)
   restart() refuses another version or another number of fields (a
   corrupted, truncated or foreign restart file) before it reads a field.
   Integers are stored as doubles: exact below 2^53.
------------------------------------------------------------------------- */

#ifndef LMP_SANDSWIM_RESTART_FIELDS_H
#define LMP_SANDSWIM_RESTART_FIELDS_H

#include "text.h"

#include <cmath>
#include <string>
#include <vector>

namespace sandswim {

// counts the fields
struct RestartCount {
  int n = 0;
  template <class T> void operator()(T &) { ++n; }
};

// appends every field to a list of doubles
struct RestartPack {
  std::vector<double> list;
  void operator()(double &v) { list.push_back(v); }
  void operator()(bool &v) { list.push_back(v ? 1.0 : 0.0); }
  void operator()(int &v) { list.push_back(static_cast<double>(v)); }
  void operator()(long &v) { list.push_back(static_cast<double>(v)); }
  void operator()(long long &v) { list.push_back(static_cast<double>(v)); }
};

// reads every field back, in the same order
struct RestartUnpack {
  const double *p;
  void operator()(double &v) { v = *p++; }
  void operator()(bool &v) { v = *p++ != 0.0; }
  void operator()(int &v) { v = static_cast<int>(*p++); }
  void operator()(long &v) { v = static_cast<long>(*p++); }
  void operator()(long long &v) { v = static_cast<long long>(*p++); }
};

// the header and the fields of `fields` (a callable taking a visitor)
template <class F> std::vector<double> restart_pack(double version, F &&fields)
{
  RestartCount count;
  fields(count);
  RestartPack pack;
  pack.list.push_back(version);
  pack.list.push_back(static_cast<double>(count.n));
  fields(pack);
  return pack.list;
}

// empty if buf holds data of this version and field count, else what is wrong
template <class F> std::string restart_problem(const char *buf, double version, F &&fields)
{
  const auto *list = reinterpret_cast<const double *>(buf);
  RestartCount count;
  fields(count);
  if (list[0] != version)
    return "restart data of version " + number_text(list[0]) + " not understood (this build " +
        "reads version " + number_text(version) + ")";
  if (list[1] != static_cast<double>(count.n))
    return "restart data holds " + number_text(list[1]) + " fields, version " +
        number_text(version) + " has " + std::to_string(count.n) +
        " (a corrupted or foreign restart file)";
  return {};
}

template <class F> void restart_unpack(const char *buf, F &&fields)
{
  RestartUnpack unpack{reinterpret_cast<const double *>(buf) + 2};
  fields(unpack);
}

}    // namespace sandswim

#endif
