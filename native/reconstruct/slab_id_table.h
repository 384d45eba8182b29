// Per-vertex data by global vertex id, for building the slabs of a contour
// reconstruction (reconstruct_from_contours.cpp) on several threads at once.
//
// Ids below shared().size() are the section points: written before the slabs
// and only read while they are built.  A slab numbers the mid-height points it
// adds from there on, as if it were the only slab: Binding routes, on the
// thread that builds the slab, the ids above and every append to the slab's
// own vector.  Why this gives the sequential result: a slab reads the ids of
// its two sections and of its own points only, and what it decides depends on
// their order, never on their values (sorting by id, hashing for lookups
// only), and a sequential run numbers the same points in the same order, just
// offset by the points of the slabs before; Reconstructor::run adds that offset
// afterwards, in slab order.  A slab must keep it so: no iteration over a hash
// container keyed by ids where the order shows in the output.
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

namespace bf {

template <class T>
class SlabIdTable {
 public:
  // While alive, on this thread: ids from shared().size() on are `own`.
  class Binding {
   public:
    Binding(SlabIdTable& table, std::vector<T>& own) : saved_(bound_) { bound_ = {&table, &own}; }
    ~Binding() { bound_ = saved_; }
    Binding(const Binding&) = delete;
    Binding& operator=(const Binding&) = delete;

   private:
    std::pair<const SlabIdTable*, std::vector<T>*> saved_;
  };

  const T& operator[](std::size_t id) const { return id < shared_.size() ? shared_[id] : own()[id - shared_.size()]; }
  std::size_t size() const { return shared_.size() + (bound_.first == this ? bound_.second->size() : 0); }
  void push_back(const T& x) { target().push_back(x); }
  template <class... Args>
  void emplace_back(Args&&... args) {
    target().emplace_back(std::forward<Args>(args)...);
  }
  // The section points, then (after the slabs) every slab's own points in slab order.
  std::vector<T>& shared() { return shared_; }

 private:
  const std::vector<T>& own() const { return *bound_.second; }
  std::vector<T>& target() { return bound_.first == this ? *bound_.second : shared_; }

  std::vector<T> shared_;
  static thread_local std::pair<const SlabIdTable*, std::vector<T>*> bound_;
};

template <class T>
thread_local std::pair<const SlabIdTable<T>*, std::vector<T>*> SlabIdTable<T>::bound_{nullptr, nullptr};

}  // namespace bf
