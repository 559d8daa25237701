/* ----------------------------------------------------------------------
   sandswim - swimmers in granular media
   The Pushme-Pullyou stroke of Shimada, Kadau, Shinbrot and Herrmann,
   "Swimming in granular media", Eq. (1).  One home for the schedule: both
   fix swimmer (LAMMPS) and the event-driven engine include this header.
------------------------------------------------------------------------- */

#ifndef SANDSWIM_MODEL_STROKE_H
#define SANDSWIM_MODEL_STROKE_H

#include <cmath>
#include <stdexcept>
#include <string>

namespace sandswim {

/* ----------------------------------------------------------------------
   paper defaults (Shimada et al., text around Eq. 1)
------------------------------------------------------------------------- */

struct PaperDefaults {
  static constexpr double DIAMETER_RATIO = 2.0;       // D+/D- = 2
  static constexpr double LENGTH_RATIO = 2.0;         // L0+/L0- = 2
  static constexpr double LMINUS_PER_DMINUS = 2.5;    // L0- = 2.5 D-
  static constexpr double BOND_K = 1.0e4;             // K ~ 1e4
  static constexpr double SWIMMER_DENSITY = 0.68;     // rho_swimmer
  static constexpr double SAND_DENSITY = 1.0;         // rho_sand
  static constexpr double SAND_RESTITUTION = 0.7;     // epsilon_sand
  static constexpr double SWIMMER_RESTITUTION = 1.0;
  static constexpr double TC = 1.0e-3;                 // TC model window t_c
  static constexpr double LID_LINE_DENSITY = 100.0;    // rho_wall
  static constexpr double GRAIN_DIAMETER = 1.0;        // mean; uniform on 1 +- 0.15
  static constexpr double GRAIN_POLYDISPERSITY = 0.15;
  static constexpr double GRAVITY = 1.0;
};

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
  static StrokeParams paper(double dplus, double period)
  {
    StrokeParams p;
    p.dplus = dplus;
    p.dminus = dplus / PaperDefaults::DIAMETER_RATIO;
    p.lminus = PaperDefaults::LMINUS_PER_DMINUS * p.dminus;
    p.lplus = PaperDefaults::LENGTH_RATIO * p.lminus;
    p.period = period;
    return p;
  }

  // empty string when valid, else a message naming the bad value
  std::string problem() const
  {
    auto num = [](double v) {
      return std::to_string(v);
    };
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

  double stroke_time() const { return 4.0 * period; }
  // scaled swimming frequency F = D+ / 4T
  double frequency() const { return dplus / (4.0 * period); }
  // maximum disk area S = pi (D+)^2 / 4
  double max_area() const { return M_PI * dplus * dplus / 4.0; }
};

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
   disk mass from its size: area in 2D, volume in 3D
------------------------------------------------------------------------- */

inline double disk_mass(double density, double diameter, int dimension)
{
  if (dimension == 2) return density * M_PI * diameter * diameter / 4.0;
  return density * M_PI * diameter * diameter * diameter / 6.0;
}

/* ----------------------------------------------------------------------
   per-stroke observables (paper: V = dx/4T, E = S dx / W, F = D+/4T)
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
