// The guarantees a surface reconstructed from serial contours must meet
// (thesis Chapter II-C: contour containment, Boissonnat 1988; closed oriented
// 2-manifold bounding the tetrahedral solid), checked by counting, never
// assumed.  Self-intersection needs exact geometry and is checked in native/
// (reconstruct/self_intersection.h); its result is stored here by the caller.
#pragma once

#include <string>
#include <vector>

#include "contours/contour_stack.h"
#include "core/json.h"
#include "surfaces/tetrahedral_solid.h"
#include "surfaces/triangle_mesh.h"

namespace bf {

// How the surface relates to the contours it was built from.
struct ContourEmbedding {
  // Per surface vertex: the section it lies on, -1 for a point between sections.  #V.
  std::vector<int> vertexSection;
  // Per section, per contour: surface vertices in order along the contour, and
  // per vertex the input point index, or -1 for a point inserted on an input
  // edge (it must lie on that edge).
  std::vector<std::vector<std::vector<int>>> contourVertices;
  std::vector<std::vector<std::vector<int>>> contourInputPoint;
};

// The topology of the object the contours were cut from, when it is known
// (build's segmented solids are balls: one component, genus 0, no cavity).
struct SolidTopology {
  int components = 1, genus = 0, cavities = 0;
  bool operator==(const SolidTopology& o) const {
    return components == o.components && genus == o.genus && cavities == o.cavities;
  }
};

struct SurfaceGuarantees {
  // Closed: no edge used by one triangle.  Manifold: every edge in exactly two
  // triangles and every vertex link one cycle.  Oriented: the two triangles of
  // each edge traverse it in opposite directions.  Outward: enclosed volume > 0.
  bool closed = false, manifold = false, oriented = false, outward = false;
  int boundaryEdges = 0, nonManifoldEdges = 0, nonManifoldVertices = 0, misorientedEdges = 0;
  std::vector<Eigen::Vector3d> nonManifoldAt;  // the first 16 non-manifold vertices (world mm), for the report
  // Containment: the input points are surface vertices at their exact
  // positions, and the surface edges lying in section k are exactly the
  // contour edges of section k (input edges, subdivided only at `steinerPoints`
  // collinear points); no triangle lies in an inner section plane.
  bool containment = false;
  bool exactInputVertices = false;  // containment with no Steiner point at all
  int steinerPoints = 0;
  std::string containmentProblem;
  // Enclosed volume (divergence theorem) equals the tetrahedra's volume.
  bool volumeMatches = false;
  double area = 0, enclosedVolume = 0, solidVolume = 0;
  // Topology: components, genus per component from Euler characteristic, and
  // chi(surface) = 2 chi(solid) (the surface bounds the tetrahedral 3-manifold).
  bool topologyConsistent = false;
  int components = 0, genus = 0, eulerCharacteristic = 0, solidEulerCharacteristic = 0;
  std::vector<int> componentGenus;
  std::vector<double> componentVolume;  // signed: holes' shells are negative
  int cavities = 0;                     // components enclosing negative volume (the solid's cavities)
  // The sections may add a tunnel or cut off a piece the object does not
  // have, and the surface still bound its tetrahedra: when the object's
  // topology is known, the surface must have it too.
  bool expectedTopologyChecked = false, expectedTopologyMet = false;
  SolidTopology expectedTopology;
  SolidTopology topology() const { return {components, genus, cavities}; }
  void checkExpectedTopology(const SolidTopology& expected);
  // Filled by the native caller (reconstruct/self_intersection.h: CGAL's exact predicates by the rule of
  // Polygon_mesh_processing::does_self_intersect, on our own box sweep; PMP itself is not called).
  bool selfIntersectionChecked = false, selfIntersectionFree = false;

  // Name of the first guarantee not met ("closed", "manifold", ...), or "".
  std::string firstFailure() const;
  // What the first failure measured, in words ("12 boundary edges", ...), or "".
  std::string failureDetail() const;
  Json toJson() const;
};

// All checks but self-intersection.  `stack` is the input the embedding refers to.
SurfaceGuarantees checkSurfaceGuarantees(const TriangleMesh& surface, const TetrahedralSolid& solid,
                                         const ContourStack& stack, const ContourEmbedding& embedding);

// The checks of a closed surface alone (closed, manifold, oriented, outward, components, genus, cavities,
// area), for a surface read from a file: the contour and solid checks are left false.
SurfaceGuarantees checkClosedSurface(const TriangleMesh& surface);

}  // namespace bf
