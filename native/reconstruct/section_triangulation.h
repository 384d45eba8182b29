// Pass 1 of the reconstruction from contours: each section on its own.  Its
// contour points are triangulated by 2D Delaunay and the triangulation made
// conforming (a contour edge that is not a Delaunay edge is split at its
// midpoint until every one is), because the 3D Delaunay triangulation of two
// sections restricts to each section's 2D one: only then is every contour
// edge an edge of the slab's tetrahedra (Boissonnat 1988, "Shape
// reconstruction from planar cross sections", CVGIP 44).  The regions the
// contours bound are found by even-odd flooding across contour edges, which
// is exact: no point-in-polygon arithmetic.
//
// Native only: the section keeps its CGAL triangulation, which the slabs
// walk for point location.  Coordinates are (u, v) of the section frame, mm.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <unordered_set>
#include <vector>

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <Eigen/Core>

#include "contours/contour_stack.h"
#include "core/result.h"
#include "reconstruct/prism_slab.h"

namespace bf {
namespace section_triangulation {

// Exact predicates on the input doubles: the flooding and the slabs' rules
// are combinatorial, so no construction needs to be exact.
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point2 = K::Point_2;
// Vertex info: the section's local point id; face info: its region component.
using Vb2 = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
using Fb2 = CGAL::Triangulation_face_base_with_info_2<int, K>;
using Tds2 = CGAL::Triangulation_data_structure_2<Vb2, Fb2>;
using Dt2 = CGAL::Delaunay_triangulation_2<K, Tds2>;

}  // namespace section_triangulation

// One section: its conforming Delaunay triangulation and the regions it bounds.
struct SectionMesh {
  using Dt2 = section_triangulation::Dt2;
  using Point2 = section_triangulation::Point2;

  double offset = 0.0;
  std::vector<Eigen::Vector2d> points;       // refined contour points, local ids
  std::vector<int> prevPoint, nextPoint;     // neighbours along the contour
  std::vector<std::vector<int>> contours;    // refined, local ids
  std::vector<std::vector<int>> inputPoint;  // per refined vertex: input index or -1
  std::unordered_set<std::uint64_t> contourEdges;
  std::unique_ptr<Dt2> dt;
  // Face info = region component; component 0 is the unbounded exterior.
  std::vector<char> componentInside;
  std::vector<std::array<int, 3>> inner;  // internal triangles, local ids
  int steiner = 0;

  std::vector<Dt2::Vertex_handle> handle;  // per local id
  bool empty() const { return points.empty(); }
  // `near`: a local id near (u, v) whose face starts the walk, or -1; a
  // walk from an arbitrary face crosses O(sqrt n) faces.
  Dt2::Face_handle locate(double u, double v, int near = -1) const {
    return near < 0 ? dt->locate(Point2(u, v)) : dt->locate(Point2(u, v), handle[near]->face());
  }
  int componentAt(double u, double v, int near = -1) const {
    if (empty()) return 0;
    auto f = locate(u, v, near);
    return dt->is_infinite(f) ? 0 : f->info();
  }
  bool inside(double u, double v, int near = -1) const {
    return componentInside[componentAt(u, v, near)] != 0;
  }
  // Distance to the contours, negative inside.  The nearest contour vertex's
  // two edges carry the nearest point unless the contours are far sparser
  // than their separation, which section spacing excludes; a heuristic only
  // decides tetrahedra that touch both planes in at most a vertex.
  double signedDistance(double u, double v, int near = -1) const;
  // The section as the mid-height prisms read it (prism_slab.h), its local ids offset by `base`.
  PrismSection prismSection(int base) const;
};

// Errors: two contour points coincide, or a contour edge cannot be made a
// Delaunay edge (shorter than 1e-9 mm, or still not after 200 passes);
// `index` names the section in the message.
Status buildSection(const Section& section, int index, SectionMesh& out);

}  // namespace bf
