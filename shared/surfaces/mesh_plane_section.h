// Mesh-plane section: the polylines where a plane cuts a triangle mesh (a
// "slice" of a surface; exposed to JS as sliceMesh in wasm/features_api.mjs).
// One algorithm, plain structs.
//
// Each vertex gets its signed distance d = n . (p - planePoint).  Vertices
// exactly on the plane (d == 0) are treated by symbolic perturbation: the
// plane is moved by an infinitesimal amount along -n, so such a vertex counts
// as strictly positive.  Then no vertex lies on the plane, every edge with
// endpoints of opposite sign crosses it exactly once (at the vertex itself when
// d == 0), and every triangle has zero or two crossing edges, i.e. one segment.
// Segments are chained through the shared crossing edges: on a manifold mesh
// each crossing edge joins at most two segments, so the chains are closed
// loops (closed surfaces) or open polylines ending on boundary edges.
// Non-manifold edges (more than two triangles) are chained greedily.
//
// The crossing point of an edge is computed once from the edge (lower vertex
// index first), so both triangles see the identical point.  Consecutive equal
// points (several crossings through one on-plane vertex) are merged, and a
// loop that collapses to fewer than 3 points (a plane touching the mesh at a
// vertex only) is dropped.
// Direction: each segment runs from the edge that goes + -> - to the edge that
// goes - -> + in the triangle's vertex order; on a consistently oriented mesh
// neighbouring segments then agree, and each polyline follows them.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "core/result.h"
#include "surfaces/triangle_mesh.h"

namespace bf {

struct SectionPolyline {
  std::vector<Eigen::Vector3d> points;  // in order; a closed polyline does not repeat its first point
  bool closed = false;
};

struct MeshPlaneSection {
  std::vector<SectionPolyline> polylines;
};

// Fails on an invalid mesh (validateTriangleMesh), a non-finite plane point or
// a zero or non-finite normal (it need not be unit).  A plane that misses the
// mesh gives no polylines.
Result<MeshPlaneSection> slice(const TriangleMesh& mesh, const Eigen::Vector3d& planePoint,
                               const Eigen::Vector3d& planeNormal);

// Length of a polyline (including the closing segment when closed), mm.
double polylineLength(const SectionPolyline& polyline);

}  // namespace bf
