/* ----------------------------------------------------------------------
   sandswim - event-driven engine: the event calendar

   One event per slot (each disk, the lid, the swimmer clock), kept in an
   indexed 4-ary min-heap: update of one slot's time in O(log N), the
   next event in O(1).  Keys live next to the slot ids in the heap array
   so a sift touches one array, and the four children of a node share one
   64-byte cache line (the array is offset by 3 nodes so that children
   4k+1..4k+4 of node k start on a line boundary); pos_ maps slot -> index.
   Ties break by heap position, which is deterministic, so a run and its
   resumed copy pop events in the same order.
------------------------------------------------------------------------- */

#ifndef SANDSWIM_EDMD_EVENT_HEAP_H
#define SANDSWIM_EDMD_EVENT_HEAP_H

#include <cstddef>
#include <cstdint>
#include <new>
#include <vector>

namespace sandswim {
namespace edmd {

  // 64-byte aligned storage so the heap's child groups match cache lines
  template <class T> struct CacheAligned {
    using value_type = T;
    CacheAligned() = default;
    template <class U> CacheAligned(const CacheAligned<U> &) noexcept {}
    T *allocate(std::size_t n)
    {
      return static_cast<T *>(::operator new(n * sizeof(T), std::align_val_t(64)));
    }
    void deallocate(T *p, std::size_t) noexcept { ::operator delete(p, std::align_val_t(64)); }
    template <class U> bool operator==(const CacheAligned<U> &) const noexcept { return true; }
    template <class U> bool operator!=(const CacheAligned<U> &) const noexcept { return false; }
  };

  class EventHeap {
   public:
    struct Node {
      double t;
      int32_t slot;
      int32_t pad;
    };

    void reset(int nslot, double t)
    {
      n_ = nslot;
      store_.assign(static_cast<std::size_t>(nslot) + OFFSET + 4, Node{NEVER_KEY, -1, 0});
      pos_.resize(nslot);
      for (int i = 0; i < nslot; ++i) {
        at(i) = {t, i, 0};
        pos_[i] = i;
      }
    }

    int size() const { return n_; }
    int top() const { return at(0).slot; }
    double top_time() const { return at(0).t; }
    double time_of(int slot) const { return at(pos_[slot]).t; }

    // set the time of one slot and restore the heap order
    void update(int slot, double t)
    {
      const int k = pos_[slot];
      const double old = at(k).t;
      at(k).t = t;
      if (t < old)
        sift_up(k);
      else
        sift_down(k);
    }

    // raw access for checkpoints
    std::vector<Node, CacheAligned<Node>> &nodes() { return store_; }
    std::vector<int32_t> &positions() { return pos_; }
    void restore_size() { n_ = static_cast<int>(pos_.size()); }

    // true when the heap property holds everywhere (tests)
    bool valid() const
    {
      for (int k = 1; k < n_; ++k)
        if (at((k - 1) / 4).t > at(k).t) return false;
      for (int k = 0; k < n_; ++k)
        if (pos_[at(k).slot] != k) return false;
      return true;
    }

   private:
    static constexpr int OFFSET = 3;    // node k lives at store_[k + OFFSET]
    static constexpr double NEVER_KEY = 1.0e308;

    Node &at(int k) { return store_[static_cast<std::size_t>(k) + OFFSET]; }
    const Node &at(int k) const { return store_[static_cast<std::size_t>(k) + OFFSET]; }

    void sift_up(int k)
    {
      const Node node = at(k);
      while (k > 0) {
        const int parent = (k - 1) >> 2;
        if (!(node.t < at(parent).t)) break;
        at(k) = at(parent);
        pos_[at(k).slot] = k;
        k = parent;
      }
      at(k) = node;
      pos_[node.slot] = k;
    }

    void sift_down(int k)
    {
      const Node node = at(k);
      while (true) {
        const int first = 4 * k + 1;
        if (first >= n_) break;
        // smallest of up to four children (padding past n_ is +huge)
        int child = first;
        double tc = at(first).t;
        const int last = first + 4 < n_ ? first + 4 : n_;
        for (int c = first + 1; c < last; ++c)
          if (at(c).t < tc) {
            tc = at(c).t;
            child = c;
          }
        if (!(tc < node.t)) break;
        at(k) = at(child);
        pos_[at(k).slot] = k;
        k = child;
      }
      at(k) = node;
      pos_[node.slot] = k;
    }

    int n_ = 0;
    std::vector<Node, CacheAligned<Node>> store_;
    std::vector<int32_t> pos_;
  };

}    // namespace edmd
}    // namespace sandswim

#endif
