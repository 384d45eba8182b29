// CGAL adapter for the self-intersection guarantee (see self_intersection.h).
// Its own translation unit: Polygon_mesh_processing compiles slowly and only
// this check needs it.
#include "reconstruct/self_intersection.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <string>
#include <vector>

namespace bf {

Result<bool> meshSelfIntersects(const TriangleMesh& mesh) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using Mesh = CGAL::Surface_mesh<K::Point_3>;
  Mesh sm;
  std::vector<Mesh::Vertex_index> v;
  v.reserve(mesh.vertices.size());
  for (const auto& p : mesh.vertices) v.push_back(sm.add_vertex(K::Point_3(p.x(), p.y(), p.z())));
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    if (sm.add_face(v[tri[0]], v[tri[1]], v[tri[2]]) == Mesh::null_face())
      return Result<bool>::fail("triangle " + std::to_string(t) + " cannot be added: the mesh is not a 2-manifold");
  }
  return CGAL::Polygon_mesh_processing::does_self_intersect(sm);
}

}  // namespace bf
