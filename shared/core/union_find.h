// Disjoint sets with path halving and union by size (Tarjan 1975): the one
// union-find of the core, for components of meshes, label regions and graphs.
#pragma once

#include <numeric>
#include <utility>
#include <vector>

namespace bf {

class UnionFind {
 public:
  explicit UnionFind(int n = 0) : parent_(n), size_(n, 1) { std::iota(parent_.begin(), parent_.end(), 0); }
  int find(int x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }
  // Returns whether a and b were in different sets.
  bool unite(int a, int b) {
    a = find(a), b = find(b);
    if (a == b) return false;
    if (size_[a] < size_[b]) std::swap(a, b);
    parent_[b] = a;
    size_[a] += size_[b];
    return true;
  }
  int sizeOf(int x) { return size_[find(x)]; }

 private:
  std::vector<int> parent_, size_;
};

}  // namespace bf
