// Named per-vertex arrays for the mesh writers that carry data (PLY
// properties, GIFTI metric columns, CSV columns).
#pragma once

#include <string>
#include <vector>

namespace bf::io {

struct NamedVertexArray {
  std::string name;            // property / column / map name
  std::vector<double> values;  // #V
  bool integer = false;        // written as int32 where the format has types (PLY); float32 otherwise
};

}  // namespace bf::io
