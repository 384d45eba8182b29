// A tetrahedral solid: the volume representation the Delaunay reconstruction
// produces (thesis Chapter VIII-B: NUAGES also output the tetrahedra).
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

namespace bf {

struct TetrahedralSolid {
  std::vector<Eigen::Vector3d> vertices;       // world mm, #V
  std::vector<std::array<int, 4>> tetrahedra;  // positively oriented ((b-a)x(c-a).(d-a) > 0), #T
};

}  // namespace bf
