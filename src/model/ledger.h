/* ----------------------------------------------------------------------
   sandswim - the stroke ledger: what both engines book about a swimmer's
   strokes, kept once.
     start()      at the stroke clock's start: the swimming direction
                  (posterior -> anterior, unit) and the first midpoint
     add_work()   work of disk 0/1 (anterior/posterior) on its surroundings,
                  booked to phase 0..3 (A..D) of the open stroke
     add_actuator() work the actuators spend (inflation, bond length)
     close()      the open stroke is complete: its record (stroke_file.h)
   The engines call these at their own instants (fix swimmer per step,
   time-centred; the event-driven engine per collision and bond kick), so
   the direction, origin, phase attribution and closing are the same code.
   visit() lists every stored field once: LAMMPS restart files and EDMD
   checkpoints write and read the ledger through it.
------------------------------------------------------------------------- */

#ifndef SANDSWIM_MODEL_LEDGER_H
#define SANDSWIM_MODEL_LEDGER_H

#include "outputs.h"
#include "stroke_file.h"

#include <cmath>

namespace sandswim {

class StrokeLedger {
 public:
  static constexpr int NDISK = 2;

  bool started() const { return started_; }
  long open_stroke() const { return open_; }    // 0-based index of the stroke being booked
  long completed() const { return completed_; }
  const double *direction() const { return direction_; }
  const StrokeRecord &last() const { return last_; }
  // cumulative since the clock start
  double work_total(int disk, int phase) const { return total_[disk][phase]; }
  double actuator_total() const { return actuator_total_; }
  // of the open stroke
  double work_open(int disk, int phase) const { return work_[disk][phase]; }

  /* --------------------------------------------------------------------
     the clock has started with stroke `stroke_index` open: axis =
     anterior - posterior (any length > 0), mid = the bond's midpoint, both
     unwrapped; false if the axis has zero length
  -------------------------------------------------------------------- */

  bool start(const double axis[3], const double mid[3], long stroke_index)
  {
    const double len = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
    if (!(len > 0.0)) return false;
    for (int k = 0; k < 3; k++) {
      direction_[k] = axis[k] / len;
      mid_start_[k] = mid[k];
    }
    open_ = stroke_index;
    started_ = true;
    return true;
  }

  void add_work(int disk, int phase, double w)
  {
    work_[disk][phase] += w;
    total_[disk][phase] += w;
  }

  void add_actuator(double w)
  {
    actuator_ += w;
    actuator_total_ += w;
  }

  /* --------------------------------------------------------------------
     the open stroke is complete at simulation time `time`, midpoint mid
  -------------------------------------------------------------------- */

  StrokeRecord close(double time, const double mid[3])
  {
    StrokeRecord r;
    r.stroke = open_ + 1;
    r.time = time;
    r.dx = (mid[0] - mid_start_[0]) * direction_[0] + (mid[1] - mid_start_[1]) * direction_[1] +
        (mid[2] - mid_start_[2]) * direction_[2];
    for (int d = 0; d < NDISK; d++)
      for (int p = 0; p < NPHASE; p++) {
        r.work_disk[d][p] = work_[d][p];
        work_[d][p] = 0.0;
      }
    r.work_actuator = actuator_;
    actuator_ = 0.0;
    for (int k = 0; k < 3; k++) mid_start_[k] = mid[k];
    ++open_;
    ++completed_;
    last_ = r;
    return r;
  }

  /* --------------------------------------------------------------------
     every stored field, in one order: v(bool &), v(long &), v(double &)
  -------------------------------------------------------------------- */

  template <class V> void visit(V &&v)
  {
    v(started_);
    for (double &c : direction_) v(c);
    for (double &c : mid_start_) v(c);
    v(open_);
    v(completed_);
    for (auto &wd : work_)
      for (double &w : wd) v(w);
    for (auto &wd : total_)
      for (double &w : wd) v(w);
    v(actuator_);
    v(actuator_total_);
    v(last_.stroke);
    v(last_.time);
    v(last_.dx);
    for (auto &wd : last_.work_disk)
      for (double &w : wd) v(w);
    v(last_.work_actuator);
  }

  static constexpr int NFIELD = 1 + 3 + 3 + 1 + 1 + 2 * NDISK * NPHASE + 2 + 3 + NDISK * NPHASE + 1;

 private:
  bool started_ = false;
  double direction_[3] = {1.0, 0.0, 0.0};
  double mid_start_[3] = {0.0, 0.0, 0.0};
  long open_ = 0;
  long completed_ = 0;
  double work_[NDISK][NPHASE] = {{0.0}};
  double total_[NDISK][NPHASE] = {{0.0}};
  double actuator_ = 0.0, actuator_total_ = 0.0;
  StrokeRecord last_;
};

}    // namespace sandswim

#endif
