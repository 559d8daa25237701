/* ----------------------------------------------------------------------
   sandswim - event-driven engine: the event calendar

   One event per slot (each disk, the lid, the swimmer clock), kept in an
   indexed binary min-heap: update of one slot's time in O(log N), the
   next event in O(1).  Keys live next to the slot ids in the heap array
   so a sift touches one array; pos_ maps slot -> heap index.
   Ties break by heap position, which is deterministic, so a run and its
   resumed copy pop events in the same order.
------------------------------------------------------------------------- */

#ifndef SANDSWIM_EDMD_EVENT_HEAP_H
#define SANDSWIM_EDMD_EVENT_HEAP_H

#include <cstdint>
#include <vector>

namespace sandswim {
namespace edmd {

class EventHeap {
 public:
  struct Node {
    double t;
    int32_t slot;
    int32_t pad;
  };

  void reset(int nslot, double t)
  {
    heap_.resize(nslot);
    pos_.resize(nslot);
    for (int i = 0; i < nslot; ++i) {
      heap_[i] = {t, i, 0};
      pos_[i] = i;
    }
  }

  int size() const { return static_cast<int>(heap_.size()); }
  int top() const { return heap_[0].slot; }
  double top_time() const { return heap_[0].t; }
  double time_of(int slot) const { return heap_[pos_[slot]].t; }

  // set the time of one slot and restore the heap order
  void update(int slot, double t)
  {
    int k = pos_[slot];
    const double old = heap_[k].t;
    heap_[k].t = t;
    if (t < old)
      sift_up(k);
    else
      sift_down(k);
  }

  // raw access for checkpoints
  const std::vector<Node> &nodes() const { return heap_; }
  const std::vector<int32_t> &positions() const { return pos_; }
  std::vector<Node> &nodes() { return heap_; }
  std::vector<int32_t> &positions() { return pos_; }

  // true when the heap property holds everywhere (tests)
  bool valid() const
  {
    for (int k = 1; k < size(); ++k)
      if (heap_[(k - 1) / 2].t > heap_[k].t) return false;
    for (int k = 0; k < size(); ++k)
      if (pos_[heap_[k].slot] != k) return false;
    return true;
  }

 private:
  void sift_up(int k)
  {
    const Node node = heap_[k];
    while (k > 0) {
      const int parent = (k - 1) >> 1;
      if (!(node.t < heap_[parent].t)) break;
      heap_[k] = heap_[parent];
      pos_[heap_[k].slot] = k;
      k = parent;
    }
    heap_[k] = node;
    pos_[node.slot] = k;
  }

  void sift_down(int k)
  {
    const int n = size();
    const Node node = heap_[k];
    while (true) {
      int child = 2 * k + 1;
      if (child >= n) break;
      if (child + 1 < n && heap_[child + 1].t < heap_[child].t) ++child;
      if (!(heap_[child].t < node.t)) break;
      heap_[k] = heap_[child];
      pos_[heap_[k].slot] = k;
      k = child;
    }
    heap_[k] = node;
    pos_[node.slot] = k;
  }

  std::vector<Node> heap_;
  std::vector<int32_t> pos_;
};

}    // namespace edmd
}    // namespace sandswim

#endif
