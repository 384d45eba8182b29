// Binary glTF 2.0 (.glb) of surfaces with their feature-stage metrics, the
// file the web viewer loads (docs/formats.md "Surface glb").  Each surface is
// one node and one mesh with one triangle primitive, compressed with
// KHR_draco_mesh_compression (libdraco); the glTF JSON is written by
// tinygltf.  Neither library's types appear here.
//
// Vertex order: Draco's edgebreaker coder renumbers vertices in its traversal
// order, so the writer measures that order first (a trial encoding) and
// writes the vertex indices of the extras (crest and valley points) in it:
// they index the decoded vertices.  Where edgebreaker would not keep the
// vertices one to one (non-manifold or unreferenced vertices) the sequential
// coder is used, which keeps the input order.
//
// Quantization (Draco stores integers, so every float attribute is quantized
// on a grid over its own range): positions on 2^positionBits - 1 steps of the
// bounding cube, normals octahedral with normalBits per coordinate, metrics on
// 2^metricBits - 1 steps of [min, max]; _REGION_TYPE, _REGION_ID (and _GYRUS_ID,
// _MACRO_ELEMENT_ID) on a grid
// of step exactly 1 from 0, so they decode exactly.  The writer decodes what
// it encoded before writing and fails if any bound below is not met.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/result.h"
#include "features/surface_features.h"
#include "surfaces/triangle_mesh.h"

namespace bf::io {

struct GlbSurface {
  std::string name;                    // node and mesh name, extras.surface ("pial", "white", a file stem)
  const TriangleMesh* mesh = nullptr;  // world mm, counter-clockwise seen from outside
  const std::vector<double>* normals = nullptr;  // 3 #V, unit, outward
  const SurfaceFeatures* features = nullptr;     // surfaceFeatures() of *mesh
  int rings = 2;        // neighbourhood rings used (extras.rings); <= 0 with radiusMm > 0
  double radiusMm = 0;  // neighbourhood radius used instead of rings (extras.radius_mm)
  // #V gyrus ids (anatomy's *.gyri.label.gii keys, 0 = non-neocortex) or null: when set, a _GYRUS_ID
  // attribute (exact, like _REGION_ID) and extras.gyri = true.
  const std::vector<int>* gyrusIds = nullptr;
  // #V macro-element ids (the macro-element stage's *.macro_elements.label.gii keys, 0 = none) or null: when
  // set, a _MACRO_ELEMENT_ID attribute (exact, like _GYRUS_ID) and extras.macro_elements = true.
  const std::vector<int>* macroElementIds = nullptr;
};

struct GlbOptions {
  // Position error <= extent / (2^bits - 1) / 2 per coordinate, extent = the largest side of the bounding
  // box.
  int positionBits = 16;
  // Octahedral; measured <= 1.1 mrad at 12 bits (tests/native/test_gltf_writer.cpp).
  int normalBits = 12;
  // Metric error <= (max - min) / (2^bits - 1) / 2, plus float32 rounding.
  int metricBits = 16;
};

// What the self-check measured on the decoded file (per surface, the worst).
struct GlbStats {
  std::size_t bytes = 0;              // .glb size
  double maxPositionErrorMm = 0;      // max |decoded - input| coordinate
  double positionBoundMm = 0;         // the bound it was checked against
  double maxNormalErrorRad = 0;       // max angle between decoded and input normal
  double maxMetricRelativeError = 0;  // max |decoded - input| / (max - min) over the metric attributes
};

// The usual surface: normals = features.curvatures.normal (the curvature
// fit's unit outward normal), rings / radius from `neighbourhood`.  The
// pointers refer to `mesh` and `features`, which must outlive the result.
GlbSurface glbSurfaceOf(const std::string& name, const TriangleMesh& mesh, const SurfaceFeatures& features,
                        const NeighbourhoodOptions& neighbourhood);

// The .glb bytes.  Fails (message naming the surface and the problem) on a
// missing or inconsistent input (array sizes, invalid mesh, non-finite
// values, no surface, a duplicate name) or when the encoded file does not
// decode within the bounds above.
Result<std::string> encodeSurfaceGlb(const std::vector<GlbSurface>& surfaces, const GlbOptions& options = {},
                                     GlbStats* stats = nullptr);

// encodeSurfaceGlb, written atomically (io/file_io.h): nothing is left at
// `path` on failure.  Messages start with the path.
Status writeSurfaceGlb(const std::string& path, const std::vector<GlbSurface>& surfaces,
                       const GlbOptions& options = {}, GlbStats* stats = nullptr);

}  // namespace bf::io
