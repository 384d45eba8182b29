// A synthetic population as a drawer tree (issue 18; docs/formats.md "neurons place"): somata sampled by
// neurons/cell_placement's sampleSomata, a copy of the template at each (CellPlacer, turned by an azimuth
// drawn from the seed and the cell's index), gathered into the drawer tree of neurons/drawer_tree.  The whole
// of `brainforest neurons place` but the reading and the writing, shared with `brainforest build`'s demo
// population (native/neurons/demo_population.h).  Deterministic for a seed, whatever the thread count.
#pragma once

#include <cstddef>
#include <string>

#include "core/json.h"
#include "core/result.h"
#include "elements/hex_model.h"
#include "neurons/cell_placement.h"
#include "neurons/drawer_tree.h"
#include "neurons/swc.h"

namespace bf {

// Bounds a population's memory (about 120 bytes a point in memory and text): a mistyped density is refused.
constexpr size_t kMaxPopulationPoints = 20000000;

struct PlacedPopulation {
  DrawerTree tree;           // the files (index.json last) and the index
  size_t cells = 0;          // somata placed
  double volumeMm3 = 0;      // the sampled volume
  double clampedPoints = 0;  // points clamped to their macro element
};

// `index` starts index.json (the caller's "model", "command", "template"); this adds "seed",
// "density_per_mm3" or "per_element", "clamped_points", "layer" and "volume_mm3".  `templateName` names the
// source in the drawers' per-cell comments.  Fails (sampleSomata's message) on a bad layer or a population of
// more than maxPoints points (cells x template points).  Progress: "somata" then "cells" (fraction of cells
// placed).
[[nodiscard]] Result<PlacedPopulation> placePopulation(const HexModel& model, const SwcCell& templateCell,
                                                       const PlacementOptions& options,
                                                       const std::string& templateName, Json index,
                                                       size_t maxPoints = kMaxPopulationPoints,
                                                       const Progress& progress = {});

}  // namespace bf
