// The macro-element stage (thesis V-C/D, VI-B/C/D steps 2-4): the anatomy's
// neocortex divided into a conforming layout of quadrilateral macro
// elements (shared/macro/quad_layout), each mapped one-to-one onto the unit
// square (macro/square_parameterization, neighbours agreeing on the shared
// side's parameter), fitted on both surfaces by smoothing bicubic tensor
// splines (splines/grid_surface_fit, FITPACK's method) on knots shared along
// the layout's chords, reparameterized along the principal directions
// (macro/variational_reparameterization), blended GC1 across shared sides
// (macro/patch_blending) and paired white to pial through the columns.
// Shared by `brainforest macro-elements` and `brainforest build`; writes the
// files of docs/formats.md "Macro elements".
#pragma once

#include <string>
#include <vector>

#include "core/json.h"
#include "core/result.h"
#include "macro/anatomy_folder.h"
#include "splines/bspline_surface.h"

namespace bf {

struct MacroElementOptions {
  double relativeSmoothing = 0.01;  // S' of every fit (S = S' A_R, thesis IV-C)
  double nodesPerEdge = 2;          // fitting grid: nodes per mean white edge length along a side
  int minGridNodes = 8, maxGridNodes = 128;
  // Interior knots per direction, shared along a chord of the layout.  The pial needs more than the white (its
  // own folds): on Colin27 the pial fit p95 is 0.48 mm at 20, 0.38 at 30, 0.32 at 40 and 0.29 at 48.
  int maxChordKnots = 48;
  int pialCorrectionRounds = 2;  // refits of the pial patches to the pial surface's points (0: column ends only)
  // When set, each element's first white fitting grid is kept (MacroElementResult::grids) for a peer
  // to fit the same data (tools/bench/macro_elements.py).
  bool keepGrids = false;
};

struct ElementGrid {
  std::vector<double> u, v, values;  // values u-major, 3 per node
  double smoothing = 0;              // S = S' A_R used
};

struct MacroElementResult {
  TriangleMesh white;  // the anatomy's white surface with the layout cut into it (its vertices first)
  const TriangleMesh* pial = nullptr;  // the anatomy's, as read
  std::vector<int> whiteLabels, pialLabels;           // ME id per vertex, 0 = non-neocortex
  std::vector<float> whiteU, whiteV, pialU, pialV;    // NaN where the label is 0
  std::vector<std::string> names;                     // per ME id - 1
  std::vector<ElementGrid> grids;  // per ME, when options.keepGrids
  Json json;    // macro_elements.json
  Json layout;  // its "layout" object, for build's report
};

Result<MacroElementResult> runMacroElements(const AnatomyFolder& folder, const MacroElementOptions& options,
                                            const Progress& progress = {});

// All files into `dir` at once (a temporary folder renamed into place).
Status writeMacroElements(const std::string& dir, const AnatomyFolder& folder, const MacroElementResult& result);

}  // namespace bf
