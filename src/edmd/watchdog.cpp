/* ----------------------------------------------------------------------
   sandswim - event-driven engine: the watchdogs' messages and the
   global runaway watchdog
------------------------------------------------------------------------- */

#include "watchdog.h"

#include "messages.h"
#include "next_event.h"

#include <algorithm>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace sandswim {
namespace edmd {

  namespace {

    std::string num(double v)
    {
      return message_number(v);
    }

  }    // namespace

  /* ----------------------------------------------------------------------
   watchdog message: who, when, with whom
------------------------------------------------------------------------- */

  std::string watchdog_message(const State &s, int i)
  {
    std::string partner;
    const Event e = event_of(s, i);
    if (e.type == EV_PAIR && e.partner >= 0 && e.partner < s.n)
      partner =
          "atom " + std::to_string(s.id[e.partner]) + " (" + kind_name(s.aux[e.partner].kind) + ")";
    else if (e.type == EV_WALL)
      partner = "the floor";
    else if (e.type == EV_LID)
      partner = "the lid";
    else
      partner = "no partner";
    // which cure of inelastic collapse is on, in words (TC, the slow-impact rule, none)
    const std::string cure = s.v_elastic > 0.0
        ? "tc is 0: the TC model is off; only impacts slower than elastic_below " +
            num(s.v_elastic) + " are elastic"
        : "tc is 0: the TC model is off";
    std::string hint = s.tc > 0.0
        ? "a disk squeezed between growing disks, the floor or the lid"
        : "inelastic collapse (" + cure + ") or a squeezed disk";
    if (e.type == EV_WALL && s.g > 0.0) {
      // bounces on the floor come every 2 w / g: a vanishing rise w is a Zeno state
      const double w = s.disk[i].vy - s.rate_of(i);
      hint = "a disk all but resting on the floor (its gap rate is " + num(w) +
          ", so it bounces every " + num(2.0 * std::fabs(w) / s.g) + " time units)" +
          (s.tc > 0.0 || s.e_wall >= 1.0
               ? std::string()
               : ", from inelastic collapse (" + cure + ")");
    }
    return "collapse watchdog: atom " + std::to_string(s.id[i]) + " (" + kind_name(s.aux[i].kind) +
        ") had " + std::to_string(s.wd_max) + " events within " + num(s.wd_window) +
        " time units, at t = " + num(s.now) + " near y = " + num(s.disk[i].y + s.ylo) +
        "; its current partner is " + partner + ". Likely " + hint +
        ". Raise watchdog_events or watchdog_window if this event rate is real.";
  }

  /* ----------------------------------------------------------------------
   global runaway watchdog: every gw_block events, the block's rate
   (events per unit simulated time) against the running average of the
   blocks before it, and the time it advanced against gw_stall
------------------------------------------------------------------------- */

  void global_watchdog_reset(State &s, const Scene &sc)
  {
    const uint64_t automatic = std::max<uint64_t>(100000, 20 * static_cast<uint64_t>(s.nslot));
    s.gw_block = sc.watchdog_block > 0 ? static_cast<uint64_t>(sc.watchdog_block) : automatic;
    s.gw_left = s.gw_block;
    s.gw_rate = sc.watchdog_rate;
    s.gw_stall = sc.watchdog_stall;
    s.gw_t = s.now;
    s.gw_hist_events = s.gw_hist_time = 0.0;
    s.gw_blocks = 0;
    std::fill(s.gw_ring, s.gw_ring + State::GW_RING, -1);
  }

  void global_watchdog(State &s)
  {
    s.gw_left = s.gw_block;
    const double events = static_cast<double>(s.gw_block);
    const double dt = s.now - s.gw_t;
    std::string why;
    if (!(dt > s.gw_stall)) {
      why = "the time advanced by only " + num(dt) + " (watchdog_stall " + num(s.gw_stall) + ")";
    } else if (s.gw_blocks >= 3 && s.gw_hist_time > 0.0) {
      const double average = s.gw_hist_events / s.gw_hist_time;
      const double rate = events / dt;
      if (rate > s.gw_rate * average)
        why = "the event rate " + num(rate) + " per time unit is " + num(rate / average) +
            " times the running average " + num(average) + " (watchdog_rate " + num(s.gw_rate) +
            ")";
    }
    if (why.empty()) {
      s.gw_hist_events += events;
      s.gw_hist_time += dt;
      ++s.gw_blocks;
      s.gw_t = s.now;
      return;
    }
    // the slots of the last events, most frequent first
    std::vector<std::pair<int, int>> tally;    // (count, slot)
    for (int k = 0; k < State::GW_RING; ++k) {
      const int slot = s.gw_ring[k];
      if (slot < 0) continue;
      auto it = std::find_if(tally.begin(), tally.end(), [&](const auto &p) {
        return p.second == slot;
      });
      if (it == tally.end())
        tally.push_back({1, slot});
      else
        ++it->first;
    }
    std::stable_sort(tally.begin(), tally.end(), [](const auto &a, const auto &b) {
      return a.first > b.first;
    });
    std::ostringstream o;
    o << "runaway watchdog: " << s.gw_block << " events from t = " << num(s.gw_t)
      << " to t = " << num(s.now) << ": " << why << ". Of the last " << State::GW_RING
      << " events, ";
    const std::size_t shown = std::min<std::size_t>(tally.size(), 4);
    for (std::size_t k = 0; k < shown; ++k) {
      const int slot = tally[k].second;
      if (k) o << ", ";
      if (slot < s.n) {
        double x, y, vx, vy;
        s.body_at(slot, s.now, x, y, vx, vy);
        o << "atom " << s.id[slot] << " (" << kind_name(s.aux[slot].kind)
          << ", at x = " << num(x + s.xlo) << " y = " << num(y + s.ylo) << ") had "
          << tally[k].first;
      } else {
        o << (slot == s.LID ? "the lid" : "the swimmer clock") << " had " << tally[k].first;
      }
    }
    o << ". Likely a disk squeezed between growing disks, the floor or the lid, or an inelastic "
         "collapse; raise watchdog_rate, watchdog_stall or watchdog_block if this is real.";
    throw WatchdogError(o.str());
  }

}    // namespace edmd
}    // namespace sandswim
