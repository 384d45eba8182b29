// A bounding-volume hierarchy over the triangles of a TriangleMesh: closest
// point, segment crossings and inside/outside of a closed mesh, the queries
// the anatomy stage (columns, nesting, label transfer) and the elements stage
// (point location) ask of a million-triangle surface.  Axis-aligned boxes,
// built top-down by the longest axis's median (O(#T log #T)); queries are
// const and thread-safe.
//
// Inside/outside is the generalized winding number (Jacobson, Kavan and
// Sorkine-Hornung 2013, "Robust inside-outside segmentation using generalized
// winding numbers"), summed hierarchically as in Barill et al. 2018 ("Fast
// winding numbers for soups and clouds"): a node far from the query (farther
// than 2x its radius) contributes the second-order Taylor expansion of its
// triangles' dipoles, a near leaf its exact solid angles (van Oosterom and
// Strackee 1983).  Rounded, it is exact away from the surface, and a ray
// grazing an edge or a small hole cannot flip it as it flips a ray parity.
#pragma once

#include <array>
#include <atomic>
#include <memory>
#include <mutex>
#include <vector>

#include <Eigen/Core>

#include "surfaces/triangle_mesh.h"

namespace bf {

struct ClosestPoint {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  int triangle = -1;  // -1 if the mesh has no triangle
  double distance = 0;
  Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();  // of `point` in `triangle`
};

struct SegmentHit {
  double t = 0;  // along the segment a + t (b - a), in [0, 1]
  int triangle = -1;
};

class TriangleBvh {
 public:
  // The mesh must be valid (validateTriangleMesh) and outlive the tree.
  explicit TriangleBvh(const TriangleMesh& mesh);
  ~TriangleBvh();

  // Closest point on the mesh to p; only triangles nearer than maxDistance count
  // (triangle -1 when none is).
  ClosestPoint closestPoint(const Eigen::Vector3d& p, double maxDistance = 1e300) const;

  // The first crossing of segment a -> b with a triangle (smallest t), ignoring triangles listed in `skip`;
  // triangle -1 when none.  A segment touching a triangle's edge or vertex counts as crossing it; a segment
  // lying in a triangle's plane does not.
  SegmentHit firstHit(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const std::vector<int>& skip = {}) const;
  // Every triangle the segment a -> b meets (same rule), sorted by id, into `out` (cleared first).
  void allHits(const Eigen::Vector3d& a, const Eigen::Vector3d& b, std::vector<int>& out) const;

  // Inside a closed, consistently oriented mesh: the generalized winding number rounded (robust to a ray grazing
  // an edge).  Points on the surface are ambiguous; use closestPoint for a tolerance.
  bool inside(const Eigen::Vector3d& p) const;

  // The generalized winding number itself: 1 inside a closed outward-oriented mesh, 0 outside, fractional near
  // holes.  Within 0.05 of 0 or 1 at 1e-3 mm and more from the test surfaces (tests/native/test_triangle_bvh.cpp);
  // the first call builds the expansion (thread-safe).
  double windingNumber(const Eigen::Vector3d& p) const;

  const TriangleMesh& mesh() const { return mesh_; }

  // The mesh's vertices moved (same triangles): the boxes and triangles recomputed bottom-up in O(#T), the
  // tree's split kept.  Queries stay exact; a tree refitted after large moves is slower than a rebuilt one
  // (boxes overlap more), after the nesting repair's sub-millimetre steps it is not measurably.  Not
  // concurrent with queries.
  void refit();

 private:
  struct Node {
    Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
    int first = 0, count = 0;  // leaf: triangles order_[first .. first + count); inner: count 0, children first, first + 1
  };
  // A triangle in tree order, with its edges precomputed for the intersection and distance tests.
  struct Tri {
    Eigen::Vector3d a, ab, ac;
  };
  // The far-field expansion of a node's triangles about `center` (Barill et al. 2018, eq. 11-12).
  struct Expansion {
    Eigen::Vector3d center, areaNormal;  // area-weighted centroid; sum of area-weighted normals
    Eigen::Matrix3d firstMoment;         // sum of areaNormal_i (centroid_i - center)^T
    double radius = 0;                   // every vertex of the node lies within it of center
  };
  void buildExpansions() const;

  const TriangleMesh& mesh_;
  std::vector<Node> nodes_;
  std::vector<int> order_;
  std::vector<Tri> tris_;  // indexed like order_
  mutable std::mutex expansionsLock_;
  mutable std::atomic<bool> expansionsBuilt_{false};
  mutable std::vector<Expansion> expansions_;  // indexed like nodes_
};

}  // namespace bf
