// Pass 8 of the reconstruction from contours: assembly (see
// reconstruction_passes.h).  The faces of the kept tetrahedra that no other
// kept tetrahedron shares are the surface (Boissonnat 1988): within a slab
// that is what each slab's faces already are; between slabs the inner
// section planes cancel, since a kept internal triangle appears once from
// the slab below and once from the slab above, and the first and last
// sections are capped by their internal triangles.  The vertices are then
// compacted (surface vertices in the order the faces first use them, solid
// vertices in the order of the tetrahedra) and taken to world coordinates.
#include "reconstruct/reconstruction_passes.h"

#include <array>
#include <utility>
#include <vector>

namespace bf {

void assembleSurface(SlabSet& set, const ContourStack& stack, ContourReconstruction& result) {
  const int n = set.sectionCount();
  std::vector<std::array<int, 3>> faces;
  size_t faceCount = 0, tetCount = 0;
  for (const auto& slab : set.slabs) faceCount += slab.faces.size(), tetCount += slab.tets.size();
  faces.reserve(faceCount);
  for (auto& slab : set.slabs) {
    faces.insert(faces.end(), slab.faces.begin(), slab.faces.end());
    std::vector<std::array<int, 3>>().swap(slab.faces);
  }
  const std::vector<char> drop = set.cancelledFaces(faces);

  // Compact: surface vertices, then solid vertices.
  std::vector<int> surfaceIndex(set.position.size(), -1), solidIndex(set.position.size(), -1);
  auto world = [&](int g) {
    const Eigen::Vector3d& p = set.position[g];
    return stack.toWorld(p.z(), Eigen::Vector2d(p.x(), p.y()));
  };
  for (size_t f = 0; f < faces.size(); ++f) {
    if (drop[f]) continue;
    std::array<int, 3> tri;
    for (int c = 0; c < 3; ++c) {
      const int g = faces[f][c];
      if (surfaceIndex[g] < 0) {
        surfaceIndex[g] = static_cast<int>(result.surface.vertices.size());
        result.surface.vertices.push_back(world(g));
        result.vertexSection.push_back(set.section[g]);
      }
      tri[c] = surfaceIndex[g];
    }
    result.surface.triangles.push_back(tri);
  }
  // Slab by slab, each freed once copied: the tetrahedra are the largest
  // arrays here (17 M on Colin27's pial).
  result.solid.tetrahedra.reserve(tetCount);
  for (auto& slab : set.slabs) {
    for (const auto& t : slab.tets) {
      std::array<int, 4> q;
      for (int c = 0; c < 4; ++c) {
        const int g = t[c];
        if (solidIndex[g] < 0) {
          solidIndex[g] = static_cast<int>(result.solid.vertices.size());
          result.solid.vertices.push_back(world(g));
        }
        q[c] = solidIndex[g];
      }
      result.solid.tetrahedra.push_back(q);
    }
    slab = SlabOutput{};
  }
  result.contourVertices.resize(n);
  result.contourInputPoint.resize(n);
  for (int k = 0; k < n; ++k) {
    for (size_t c = 0; c < set.sections[k].contours.size(); ++c) {
      std::vector<int> ids;
      for (int local : set.sections[k].contours[c]) ids.push_back(surfaceIndex[set.base[k] + local]);
      result.contourVertices[k].push_back(std::move(ids));
      result.contourInputPoint[k].push_back(set.sections[k].inputPoint[c]);
    }
  }
}

}  // namespace bf
