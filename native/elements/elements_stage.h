// The element stage (thesis V-B, VI-D/E; issue 16): the hexahedral macro
// elements of a macro-elements folder divided into tricubic hexahedral
// finite elements (elements/hex_subdivision), their face adjacency and
// quality measured, and the model written as model.json +
// model.geometry.bin (elements/model_files), the ParaView and Gmsh meshes,
// the web glb and the per-vertex element labels of both surfaces
// (docs/formats.md "Finite-element model").  Shared by `brainforest
// elements` and `brainforest build`.
#pragma once

#include <string>
#include <vector>

#include "core/json.h"
#include "core/result.h"
#include "elements/element_quality.h"
#include "elements/hex_model.h"
#include "elements/hex_subdivision.h"
#include "surfaces/triangle_mesh.h"

namespace bf {

struct ElementsResult {
  HexModel model;
  QualityReport quality;
  TriangleMesh white, pial;                 // the macro-elements folder's surfaces
  std::vector<int> whiteLabels, pialLabels;  // element id per vertex, 0 outside the neocortex
  Json report;
};

// Reads DIR2 (macro_elements.json, {white,pial}.surf.gii, *.macro_elements.label.gii, *.uv.func.gii),
// subdivides and measures.  Refuses (naming the element and what failed) a model with an inverted element.
Result<ElementsResult> runElements(const std::string& macroElementsDir, const SubdivisionOptions& options,
                                   const Progress& progress = {});

// All files into `dir` at once (a temporary folder renamed into place).
Status writeElements(const std::string& dir, const ElementsResult& result);

}  // namespace bf
