/* ----------------------------------------------------------------------
   sandswim - event-driven engine: the event calendar with Paul's bins

   Same interface as EventHeap (one time per slot; update, top), but only
   the events of the current time bin live in a (small, cache-resident)
   4-ary heap.  Later events wait in bins of width w, each a doubly linked
   list (O(1) insert and remove); events past the last bin wait in an
   overflow list, events at infinity in a "never" list.  When the heap
   runs dry the next bin is poured into it; after the last bin the base
   time moves on and the overflow is redistributed, with w re-chosen from
   the observed update rate so a bin holds about PER_BIN events.
   G. Paul, J. Comput. Phys. 221, 615 (2007); the same scheme as in
   Smallenburg's EDMD codes.

   Ordering is exact: the bin number floor((t - T0)/w) is monotone in t,
   so an event never waits in a bin behind a later event in the heap.
------------------------------------------------------------------------- */

#ifndef SANDSWIM_EDMD_EVENT_CALENDAR_H
#define SANDSWIM_EDMD_EVENT_CALENDAR_H

#include "event_heap.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace sandswim {
namespace edmd {

  class EventCalendar {
   public:
    static constexpr int PER_BIN = 32;    // target events a bin

    void reset(int nslot, double t)
    {
      n_ = nslot;
      // one bin a slot: the bins span about PER_BIN mean intervals between a
      // slot's updates, so few events wait in the overflow and a rebase
      // (which re-places all of them) is rare
      nbin_ = nslot + 16;
      slot_.assign(nslot, Slot{t, HEAP, -1, -1, -1});
      head_.assign(static_cast<std::size_t>(nbin_) + 2, -1);
      heap_.assign(static_cast<std::size_t>(nslot) + OFFSET + 4, EventHeap::Node{INF, -1, 0});
      hn_ = 0;
      T0_ = 0.0;
      w_ = 0.0;    // uncalibrated: everything in the heap
      inv_w_ = 0.0;
      nbinned_ = 0;
      cur_ = 0;
      updates_ = 0;
      t_mark_ = std::isfinite(t) ? t : 0.0;
      for (int i = 0; i < nslot; ++i) heap_push(i);
    }

    int size() const { return n_; }
    // diagnostics: events in the heap, bin width, bins, current bin
    int heap_size() const { return hn_; }
    double bin_width() const { return w_; }
    int bins() const { return nbin_; }
    long current_bin() const { return cur_; }
    double time_of(int slot) const { return slot_[slot].t; }

    // the next event (slot and time); pours bins into the heap as needed
    int top()
    {
      refill();
      return hn_ > 0 ? at(0).slot : 0;
    }
    double top_time()
    {
      refill();
      return hn_ > 0 ? at(0).t : INF;
    }

    void update(int slot, double t)
    {
      if (++updates_ > 4 * static_cast<uint64_t>(n_) && w_ == 0.0) calibrate();
      const int w = slot_[slot].where;
      if (w == HEAP) {
        // stays in the heap when it still belongs there: a sift, no relink
        if (t < INF && bin_of(t) <= cur_) {
          const int k = slot_[slot].hpos;
          const double old = at(k).t;
          at(k).t = t;
          slot_[slot].t = t;
          if (t < old)
            sift_up(k);
          else
            sift_down(k);
          return;
        }
        heap_remove(slot);
      } else {
        unlink(slot);
      }
      slot_[slot].t = t;
      place(slot);
    }

    // heap order, list membership and bin ranges (tests)
    bool valid() const
    {
      for (int k = 1; k < hn_; ++k)
        if (at((k - 1) / 4).t > at(k).t) return false;
      int counted = 0;
      for (int k = 0; k < hn_; ++k) {
        if (slot_[at(k).slot].hpos != k || slot_[at(k).slot].where != HEAP) return false;
        ++counted;
      }
      for (int b = 0; b < nbin_ + 2; ++b)
        for (int i = head_[b]; i >= 0; i = slot_[i].next) {
          if (slot_[i].where != b) return false;
          if (b < nbin_ && (bin_of(slot_[i].t) != b || b <= cur_)) return false;
          if (b == nbin_ && bin_of(slot_[i].t) < nbin_) return false;
          ++counted;
        }
      return counted == n_;
    }

    template <class Ar> void serialize(Ar &ar)
    {
      ar.pod(n_);
      ar.pod(nbin_);
      ar.pod(hn_);
      ar.pod(T0_);
      ar.pod(w_);
      ar.pod(cur_);
      ar.pod(updates_);
      ar.pod(t_mark_);
      // the slot table in the checkpoint's column layout (same bytes as v1)
      std::vector<double> time(slot_.size());
      std::vector<int32_t> where(slot_.size()), next(slot_.size()), prev(slot_.size()),
          hpos(slot_.size());
      for (std::size_t i = 0; i < slot_.size(); ++i) {
        time[i] = slot_[i].t;
        where[i] = slot_[i].where;
        next[i] = slot_[i].next;
        prev[i] = slot_[i].prev;
        hpos[i] = slot_[i].hpos;
      }
      ar.vec(time);
      ar.vec(where);
      ar.vec(next);
      ar.vec(prev);
      ar.vec(head_);
      ar.vec(heap_);
      ar.vec(hpos);
      slot_.resize(time.size());
      nbinned_ = 0;
      for (std::size_t i = 0; i < slot_.size(); ++i) {
        slot_[i] = Slot{time[i], where[i], next[i], prev[i], hpos[i]};
        if (where[i] >= 0 && where[i] < nbin_) ++nbinned_;
      }
      inv_w_ = w_ > 0.0 ? 1.0 / w_ : 0.0;
    }

   private:
    static constexpr int HEAP = -1;
    static constexpr int OFFSET = 3;
    static constexpr double INF = std::numeric_limits<double>::infinity();

    int overflow() const { return nbin_; }
    int never() const { return nbin_ + 1; }

    // bin number of time t relative to the current base (monotone in t)
    long bin_of(double t) const
    {
      if (w_ == 0.0) return t < INF ? cur_ : std::numeric_limits<long>::max();
      if (!(t < INF)) return std::numeric_limits<long>::max();
      // times the reciprocal width: still monotone in t, and no floor() call
      // (b >= cur_ >= 0 here, so truncation is the floor)
      const double b = (t - T0_) * inv_w_;
      if (!(b >= static_cast<double>(cur_))) return cur_;
      if (b > 1.0e15) return std::numeric_limits<long>::max() - 1;
      return static_cast<long>(b);
    }

    void place(int slot)
    {
      const double t = slot_[slot].t;
      if (!(t < INF)) {
        link(slot, never());
        return;
      }
      const long b = bin_of(t);
      if (b <= cur_)
        heap_push(slot);
      else if (b < nbin_)
        link(slot, static_cast<int>(b));
      else
        link(slot, overflow());
    }

    void link(int slot, int list)
    {
      slot_[slot].where = list;
      if (list < nbin_) ++nbinned_;
      slot_[slot].prev = -1;
      slot_[slot].next = head_[list];
      if (head_[list] >= 0) slot_[head_[list]].prev = slot;
      head_[list] = slot;
    }
    void unlink(int slot)
    {
      const int list = slot_[slot].where;
      if (list < nbin_) --nbinned_;
      if (slot_[slot].prev >= 0)
        slot_[slot_[slot].prev].next = slot_[slot].next;
      else
        head_[list] = slot_[slot].next;
      if (slot_[slot].next >= 0) slot_[slot_[slot].next].prev = slot_[slot].prev;
      slot_[slot].next = slot_[slot].prev = -1;
    }

    // pour bins into the heap until it holds the next event (or all is never)
    void refill()
    {
      while (hn_ == 0) {
        if (w_ == 0.0) {
          if (head_[never()] >= 0 || head_[overflow()] < 0) return;
        }
        ++cur_;
        if (cur_ >= nbin_) {
          rebase();
          if (hn_ > 0) return;
          if (head_[overflow()] < 0 && cur_ >= nbin_) return;
        }
        if (cur_ < nbin_) {
          int i = head_[cur_];
          head_[cur_] = -1;
          while (i >= 0) {
            const int nx = slot_[i].next;
            slot_[i].next = slot_[i].prev = -1;
            --nbinned_;
            heap_push(i);
            i = nx;
          }
        }
        if (hn_ == 0 && head_[overflow()] < 0) {
          // nothing in bins ahead either? then only "never" remains
          if (nbinned_ == 0) return;
        }
      }
    }

    // the bins are used up: new base at the earliest waiting event, new width
    void rebase()
    {
      double tmin = INF;
      for (int i = head_[overflow()]; i >= 0; i = slot_[i].next) tmin = std::min(tmin, slot_[i].t);
      if (!(tmin < INF)) {
        cur_ = nbin_;
        return;
      }
      const double tnew = std::max(T0_ + nbin_ * w_, tmin);
      adapt_width(tnew);
      T0_ = tnew;
      cur_ = 0;
      int i = head_[overflow()];
      head_[overflow()] = -1;
      while (i >= 0) {
        const int nx = slot_[i].next;
        slot_[i].next = slot_[i].prev = -1;
        place(i);
        i = nx;
      }
    }

    void adapt_width(double tnow)
    {
      const double span = tnow - t_mark_;
      if (updates_ > 0 && span > 0.0) {
        w_ = PER_BIN * span / static_cast<double>(updates_);
        inv_w_ = 1.0 / w_;
      }
      updates_ = 0;
      t_mark_ = tnow;
    }

    // first calibration: measure the update rate on the plain heap, then bin
    void calibrate()
    {
      double tmin = INF;
      for (int k = 0; k < hn_; ++k) tmin = std::min(tmin, at(k).t);
      if (!(tmin < INF)) return;
      adapt_width(tmin);
      if (!(w_ > 0.0)) {
        w_ = 0.0;
        inv_w_ = 0.0;
        return;
      }
      T0_ = tmin;
      cur_ = 0;
      // re-place every slot (all in the heap or never until now)
      std::vector<int> all;
      all.reserve(n_);
      for (int k = 0; k < hn_; ++k) all.push_back(at(k).slot);
      hn_ = 0;
      for (int slot : all) {
        slot_[slot].hpos = -1;
        place(slot);
      }
    }

    EventHeap::Node &at(int k) { return heap_[static_cast<std::size_t>(k) + OFFSET]; }
    const EventHeap::Node &at(int k) const { return heap_[static_cast<std::size_t>(k) + OFFSET]; }

    void heap_push(int slot)
    {
      slot_[slot].where = HEAP;
      const int k = hn_++;
      at(k) = {slot_[slot].t, slot, 0};
      slot_[slot].hpos = k;
      sift_up(k);
    }
    void heap_remove(int slot)
    {
      const int k = slot_[slot].hpos;
      const int last = --hn_;
      slot_[slot].hpos = -1;
      if (k != last) {
        const int moved = at(last).slot;
        at(k) = at(last);
        slot_[moved].hpos = k;
        at(last) = {INF, -1, 0};
        sift_up(k);
        sift_down(slot_[moved].hpos);
      } else {
        at(last) = {INF, -1, 0};
      }
    }

    void sift_up(int k)
    {
      const EventHeap::Node node = at(k);
      while (k > 0) {
        const int parent = (k - 1) >> 2;
        if (!(node.t < at(parent).t)) break;
        at(k) = at(parent);
        slot_[at(k).slot].hpos = k;
        k = parent;
      }
      at(k) = node;
      slot_[node.slot].hpos = k;
    }
    void sift_down(int k)
    {
      if (k < 0 || k >= hn_) return;
      const EventHeap::Node node = at(k);
      while (true) {
        const int first = 4 * k + 1;
        if (first >= hn_) break;
        int child = first;
        double tc = at(first).t;
        const int last = first + 4 < hn_ ? first + 4 : hn_;
        for (int c = first + 1; c < last; ++c)
          if (at(c).t < tc) {
            tc = at(c).t;
            child = c;
          }
        if (!(tc < node.t)) break;
        at(k) = at(child);
        slot_[at(k).slot].hpos = k;
        k = child;
      }
      at(k) = node;
      slot_[node.slot].hpos = k;
    }

    int n_ = 0, nbin_ = 0, hn_ = 0;
    double T0_ = 0.0, w_ = 0.0, inv_w_ = 0.0;
    long nbinned_ = 0;    // events waiting in bins (not overflow, not never)
    long cur_ = 0;
    uint64_t updates_ = 0;
    double t_mark_ = 0.0;
    // everything the calendar keeps per slot, in one 32-byte record, so an
    // update touches one cache line for the slot (and one per list neighbour)
    struct alignas(32) Slot {
      double t;
      int32_t where;         // HEAP, a bin, overflow() or never()
      int32_t next, prev;    // bin list links
      int32_t hpos;          // index in the heap, or -1
    };
    std::vector<Slot, CacheAligned<Slot>> slot_;
    std::vector<int32_t> head_;
    std::vector<EventHeap::Node, CacheAligned<EventHeap::Node>> heap_;
  };

}    // namespace edmd
}    // namespace sandswim

#endif
