/* ----------------------------------------------------------------------
   sandswim - swimmers in granular media
   The Pushme-Pullyou stroke of Shimada, Kadau, Shinbrot and Herrmann,
   "Swimming in granular media", Eq. (1).  One home for the schedule: both
   fix swimmer (LAMMPS) and the event-driven engine include this header.
------------------------------------------------------------------------- */

#ifndef SANDSWIM_MODEL_STROKE_H
#define SANDSWIM_MODEL_STROKE_H

#include "paper.h"
#include "text.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace sandswim {

/* ----------------------------------------------------------------------
   geometry and timing of one swimmer's stroke
   phases: 0 = A (extend), 1 = B (anterior inflates, posterior deflates),
           2 = C (retract), 3 = D (anterior deflates, posterior inflates)
   deflate: fraction of a phase over which the deflating disk shrinks
            (1 = the paper's symmetric stroke; < 1 = fast deflation,
            the direction-modulation trick of the free-surface case)
------------------------------------------------------------------------- */

struct StrokeParams {
  double dplus = 0.0;      // maximum disk diameter D+
  double dminus = 0.0;     // minimum disk diameter D-
  double lminus = 0.0;     // minimum natural bond length L0-
  double lplus = 0.0;      // maximum natural bond length L0+
  double period = 0.0;     // duration T of one phase; a stroke lasts 4T
  double deflate = 1.0;    // deflation time as a fraction of T, in (0, 1]

  // the paper's proportions from D+ and T alone
  static StrokeParams paper(double dplus, double period) { return derive(dplus, period, {}); }

  // the one derivation of a stroke from D+, T and the optional overrides: a
  // NaN override (the default) takes the paper's proportion, D- = D+/2,
  // L0- = 2.5 D-, L0+ = 2 L0-, each from the value it derives from
  struct Overrides {
    double dminus = std::numeric_limits<double>::quiet_NaN();
    double lminus = std::numeric_limits<double>::quiet_NaN();
    double lplus = std::numeric_limits<double>::quiet_NaN();
    double deflate = 1.0;
  };
  static StrokeParams derive(double dplus, double period, const Overrides &o)
  {
    StrokeParams p;
    p.dplus = dplus;
    p.dminus = std::isnan(o.dminus) ? dplus / PaperDefaults::DIAMETER_RATIO : o.dminus;
    p.lminus = std::isnan(o.lminus) ? PaperDefaults::LMINUS_PER_DMINUS * p.dminus : o.lminus;
    p.lplus = std::isnan(o.lplus) ? PaperDefaults::LENGTH_RATIO * p.lminus : o.lplus;
    p.period = period;
    p.deflate = o.deflate;
    return p;
  }

  // empty string when valid, else a message naming the bad value
  std::string problem() const
  {
    auto num = [](double v) {
      return number_text(v);
    };
    const std::pair<const char *, double> all[] = {{"dplus", dplus},   {"dminus", dminus},
                                                   {"lminus", lminus}, {"lplus", lplus},
                                                   {"period", period}, {"deflate", deflate}};
    for (const auto &nv : all)
      if (!std::isfinite(nv.second))
        return std::string(nv.first) + " " + num(nv.second) + " must be a finite number";
    if (!(dplus > 0.0)) return "dplus " + num(dplus) + " must be positive";
    if (!(dminus > 0.0)) return "dminus " + num(dminus) + " must be positive";
    if (!(dminus < dplus))
      return "dminus " + num(dminus) + " must be smaller than dplus " + num(dplus);
    if (!(lminus > 0.0)) return "lminus " + num(lminus) + " must be positive";
    if (!(lplus >= lminus))
      return "lplus " + num(lplus) + " must not be smaller than lminus " + num(lminus);
    if (!(period > 0.0)) return "period " + num(period) + " must be positive";
    if (!(deflate > 0.0 && deflate <= 1.0)) return "deflate " + num(deflate) + " must be in (0, 1]";
    return {};
  }

  // legal but surely a mistake: empty, else the reason (both engines warn)
  std::string warning() const
  {
    if (lplus == lminus)
      return "lplus " + number_text(lplus) + " equals lminus: the bond never changes its length, "
             "so the stroke is the disks' breathing alone (the Pushme-Pullyou stroke needs "
             "both: the paper's L0+ = 2 L0-)";
    return {};
  }

  double stroke_time() const { return 4.0 * period; }
  // scaled swimming frequency F = D+ / 4T
  double frequency() const { return dplus / (4.0 * period); }
  // maximum disk area S = pi (D+)^2 / 4
  double max_area() const { return M_PI * dplus * dplus / 4.0; }
};

/* ----------------------------------------------------------------------
   the bond follows the stroke: the spring K between the disks (reduced mass
   mu) relaxes to its natural length L0(t) in its half period pi/omega,
   omega = sqrt(K/mu).  Past a phase T the disks cannot follow the stroke
   at all (K far too soft, or the disks far too heavy: swimmer_density):
   refused; past T / BOND_FOLLOW_WARN they lag it: a warning.  Used by fix
   swimmer and the EDMD engine.
------------------------------------------------------------------------- */

static constexpr double BOND_FOLLOW_WARN = 10.0;

struct BondFollow {
  double half_period = 0.0;    // pi / omega
  double period = 0.0;         // the stroke's phase T
  bool refused() const { return !(half_period <= period); }
  bool lagging() const { return half_period > period / BOND_FOLLOW_WARN; }
  // "the bond's half period P (pi/omega, omega = sqrt(K/mu), K = .., mu = ..) exceeds ..."
  std::string text(double K, double mu) const
  {
    return "the bond's half period " + number_text(half_period) +
        " (pi/omega, omega = sqrt(K/mu), K = " + number_text(K) + ", mu = " + number_text(mu) +
        ") is " + (refused() ? "longer than a phase T = " + number_text(period) +
                       ": the disks cannot follow the stroke (bond_k too soft, or the disks "
                       "too heavy: swimmer_density)"
                             : "more than T/" + number_text(BOND_FOLLOW_WARN) + " = " +
                       number_text(period / BOND_FOLLOW_WARN) +
                       ": the disks lag the stroke");
  }
};

inline BondFollow bond_follow(double K, double mu, double period)
{
  return {M_PI / std::sqrt(K / mu), period};
}

/* ----------------------------------------------------------------------
   the swimmer's shape and its exact rates at one instant
------------------------------------------------------------------------- */

struct StrokeState {
  long stroke = 0;         // completed strokes before this instant
  int phase = 0;           // 0..3 = A..D
  double tphase = 0.0;     // time since the start of this phase
  double l0 = 0.0;         // natural bond length L0(t)
  double da = 0.0;         // anterior diameter D_A(t)
  double dp = 0.0;         // posterior diameter D_P(t)
  double l0_rate = 0.0;    // dL0/dt
  double da_rate = 0.0;    // dD_A/dt
  double dp_rate = 0.0;    // dD_P/dt
};

class Stroke {
 public:
  static constexpr int NPHASE = 4;
  static constexpr double PHASE_SNAP = 1.0e-12;

  Stroke() = default;
  explicit Stroke(const StrokeParams &params) : p_(params)
  {
    const std::string why = p_.problem();
    if (!why.empty()) throw std::invalid_argument("stroke: " + why);
  }

  const StrokeParams &params() const { return p_; }

  /* --------------------------------------------------------------------
     state at time t since the stroke clock started (t >= 0).
     Each quantity is evaluated from the start of its phase with the exact
     rate, so no error accumulates over many strokes.
  -------------------------------------------------------------------- */

  StrokeState at(double t) const
  {
    StrokeState s;
    const double T = p_.period;
    if (t < 0.0) t = 0.0;
    // a clock counted in timesteps lands on a phase boundary only to
    // round-off (54548 steps of 6/54548 give 5.9999999999999982): snap
    // values within PHASE_SNAP (relative) of a boundary onto it, so a run of
    // whole strokes ends with its last stroke complete
    double q = t / T;
    const double qr = std::nearbyint(q);
    if (std::fabs(q - qr) <= PHASE_SNAP * (qr > 1.0 ? qr : 1.0)) q = qr;
    const double nphase_total = std::floor(q);
    long iphase = static_cast<long>(nphase_total);
    double tp = (q - nphase_total) * T;
    // guard the boundary against round-off: tp in [0, T)
    if (tp >= T) {
      tp -= T;
      ++iphase;
    }
    if (tp < 0.0) tp = 0.0;
    s.stroke = iphase / NPHASE;
    s.phase = static_cast<int>(iphase % NPHASE);
    s.tphase = tp;

    const double dL = p_.lplus - p_.lminus;
    const double dD = p_.dplus - p_.dminus;
    const double grow_rate = dD / T;
    const double tdef = p_.deflate * T;
    const double shrink_rate = dD / tdef;
    const double tshrink = tp < tdef ? tp : tdef;
    const bool shrinking = tp < tdef;

    switch (s.phase) {
      case 0:    // A: extend the bond, diameters held
        s.l0 = p_.lminus + dL * (tp / T);
        s.l0_rate = dL / T;
        s.da = p_.dminus;
        s.dp = p_.dplus;
        break;
      case 1:    // B: anterior inflates, posterior deflates
        s.l0 = p_.lplus;
        s.da = p_.dminus + grow_rate * tp;
        s.da_rate = grow_rate;
        s.dp = p_.dplus - shrink_rate * tshrink;
        s.dp_rate = shrinking ? -shrink_rate : 0.0;
        break;
      case 2:    // C: retract the bond
        s.l0 = p_.lplus - dL * (tp / T);
        s.l0_rate = -dL / T;
        s.da = p_.dplus;
        s.dp = p_.dminus;
        break;
      default:    // D: anterior deflates, posterior inflates
        s.l0 = p_.lminus;
        s.da = p_.dplus - shrink_rate * tshrink;
        s.da_rate = shrinking ? -shrink_rate : 0.0;
        s.dp = p_.dminus + grow_rate * tp;
        s.dp_rate = grow_rate;
        break;
    }
    return s;
  }

  // time since the clock start at which phase iphase (counted from 0) begins
  double phase_start(long iphase) const { return static_cast<double>(iphase) * p_.period; }

 private:
  StrokeParams p_;
};

/* ----------------------------------------------------------------------
   the rate segments of one phase: a phase is one segment of constant
   rates, except phases B and D of a fast-deflation stroke (deflate < 1),
   where the deflating disk shrinks over deflate T and then holds: two
   segments.  Offsets are from the start of the phase.
------------------------------------------------------------------------- */

struct PhaseSegment {
  double begin = 0.0;    // offset of the segment's start within the phase
  double end = 0.0;      // offset of its end
};

inline int phase_segment_count(const StrokeParams &p, int phase)
{
  return p.deflate < 1.0 && (phase == 1 || phase == 3) ? 2 : 1;
}

inline PhaseSegment phase_segment(const StrokeParams &p, int phase, int sub)
{
  const double T = p.period;
  if (phase_segment_count(p, phase) == 1) return {0.0, T};
  return sub == 0 ? PhaseSegment{0.0, p.deflate * T} : PhaseSegment{p.deflate * T, T};
}

/* ----------------------------------------------------------------------
   disk mass from its size: area in 2D, volume in 3D
------------------------------------------------------------------------- */

inline double disk_mass(double density, double diameter, int dimension)
{
  if (dimension == 2) return density * M_PI * diameter * diameter / 4.0;
  return density * M_PI * diameter * diameter * diameter / 6.0;
}

/* ----------------------------------------------------------------------
   the swimmer's mass rule: AREA, each disk's mass follows its area (its
   volume in 3D) as it breathes; FIXED, each disk keeps the mass it has at
   the stroke's start shape (anterior at D-, posterior at D+)
------------------------------------------------------------------------- */

enum class SwimmerMass { AREA, FIXED };

inline const char *swimmer_mass_name(SwimmerMass rule)
{
  return rule == SwimmerMass::AREA ? "area" : "fixed";
}

// false if the word is neither "area" nor "fixed"
inline bool parse_swimmer_mass(const std::string &word, SwimmerMass &rule)
{
  if (word == "area")
    rule = SwimmerMass::AREA;
  else if (word == "fixed")
    rule = SwimmerMass::FIXED;
  else
    return false;
  return true;
}

// disk 0 = anterior, 1 = posterior, at diameter d now
inline double swimmer_disk_mass(SwimmerMass rule, double density, const StrokeParams &p, int disk,
                                double diameter, int dimension)
{
  if (rule == SwimmerMass::FIXED) diameter = disk == 0 ? p.dminus : p.dplus;
  return disk_mass(density, diameter, dimension);
}

/* ----------------------------------------------------------------------
   the density column of a data file (atom_style sphere): VOLUME, LAMMPS'
   read_data rule m = rho pi d^3 / 6; AREA, m = rho pi d^2 / 4.  The bed
   tool writes 1.5 rho_area / d, so that the VOLUME rule gives each disk
   its area mass.
------------------------------------------------------------------------- */

enum class DataDensity { VOLUME, AREA };

inline const char *data_density_name(DataDensity rule)
{
  return rule == DataDensity::VOLUME ? "volume" : "area";
}

inline bool parse_data_density(const std::string &word, DataDensity &rule)
{
  if (word == "volume")
    rule = DataDensity::VOLUME;
  else if (word == "area")
    rule = DataDensity::AREA;
  else
    return false;
  return true;
}

inline double data_file_mass(DataDensity rule, double density, double diameter)
{
  // AREA: the 2D disk mass; VOLUME: LAMMPS' sphere rule, the 3D one
  return disk_mass(density, diameter, rule == DataDensity::AREA ? 2 : 3);
}

// the density column that gives a disk of area density rho_area its area
// mass under LAMMPS' read_data rule
inline double data_density_for_area(double rho_area, double diameter)
{
  return 1.5 * rho_area / diameter;
}

/* ----------------------------------------------------------------------
   when the stroke clock may start: at or after the start of the run that
   first drives the swimmer (a clock started in the past would begin the
   record mid-stroke); empty when valid
------------------------------------------------------------------------- */

inline std::string stroke_start_problem(double start, double now)
{
  if (!std::isfinite(start)) return "start " + number_text(start) + " must be a finite number";
  if (start < now)
    return "start " + number_text(start) + " is before the current time " + number_text(now) +
        ": the stroke clock cannot start in the past";
  return {};
}

/* ----------------------------------------------------------------------
   per-stroke observables (paper: V = dx/4T, E = S dx / W, F = D+/4T).
   E is reported as 0 when W = 0 (a stroke that did no net work, e.g. a
   swimmer alone in an empty box, or one resting on the floor): the
   efficiency is undefined there, and 0 keeps files and outputs numeric.
------------------------------------------------------------------------- */

struct StrokeObservables {
  double dx = 0.0;      // midpoint displacement along the swimming direction
  double work = 0.0;    // net work of the swimmer over the stroke
  double velocity = 0.0;
  double efficiency = 0.0;
  double frequency = 0.0;
};

inline StrokeObservables stroke_observables(const StrokeParams &p, double dx, double work)
{
  StrokeObservables o;
  o.dx = dx;
  o.work = work;
  o.velocity = dx / p.stroke_time();
  o.efficiency = work != 0.0 ? p.max_area() * dx / work : 0.0;
  o.frequency = p.frequency();
  return o;
}

}    // namespace sandswim

#endif
