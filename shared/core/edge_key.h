// Keys of mesh edges for hash maps: the one edge key of the core.  An
// undirected key orders the two vertex ids; a directed key keeps them (a
// half-edge a -> b of a consistently oriented mesh names its triangle).
#pragma once

#include <algorithm>
#include <cstdint>

namespace bf {

inline std::uint64_t directedEdgeKey(int a, int b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}
inline std::uint64_t edgeKey(int a, int b) { return directedEdgeKey(std::min(a, b), std::max(a, b)); }
inline int edgeKeyFirst(std::uint64_t key) { return static_cast<int>(key >> 32); }
inline int edgeKeySecond(std::uint64_t key) { return static_cast<int>(key & 0xffffffffu); }

}  // namespace bf
