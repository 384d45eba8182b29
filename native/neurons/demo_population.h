// The neuron stage of `brainforest build` (issue 18): a demo population of a real traced cell (Debian's
// pyramid.nrn, read by neurons/ntscable_cell without NEURON or Python) placed in the model just written
// (neurons/cell_population, as `brainforest neurons place`) and written as the drawer tree out/neurons/ (a
// temporary folder renamed into place).  Without a model, or when the stage fails, an earlier run's tree is
// removed, so that no population of another model looks current.  docs/formats.md "Build report".
#pragma once

#include <cstdint>
#include <string>

#include "core/json.h"
#include "core/result.h"
#include "elements/hex_model.h"

namespace bf {

// Debian's `neuron` package (tools/install_deps.sh installs it): ntscable's hoc of a traced pyramidal cell.
constexpr const char* kDemoCell = "/usr/share/nrn/demo/pyramid.nrn";
constexpr const char* kDemoApicalTree = "dendrite_1";  // the tree rising 1 mm along +y
// Somata per mm^3: one per 500 mm^3, at most about 800 cells (1.7 M points, ~130 MB of drawers) in Colin27's
// 399 ml right-hemisphere shell; 610 cells are placed and written in 4 s (tests/native/test_demo_population.cpp).
constexpr double kDemoDensity = 0.002;

struct DemoPopulationOptions {
  std::string cell = kDemoCell;  // ntscable hoc, or an SWC template (a path ending in .swc)
  std::string apicalTree = kDemoApicalTree;
  double density = kDemoDensity;
  uint64_t seed = 1;
};

// `model` null: the model was not written (`modelError` says why); the block is {"written": false, "error":
// "no model: " + modelError}.  Else the population goes to `dir` and the block is {"written": true, "dir",
// "template", "density_per_mm3", "seed", "count", "points", "drawers", "volume_mm3", "clamped_points",
// "time_s" (in timings.json, as every stage's)}, or {"written": false, "error"} when the template cannot be
// read or the tree cannot be written. Whenever nothing is written, an earlier drawer tree in `dir` (a folder
// holding index.json) is removed
// ("removed_stale": true).  Fails only when that removal does.
[[nodiscard]] Result<Json> runDemoPopulation(const HexModel* model, const std::string& modelError,
                                             const std::string& modelPath, const std::string& dir,
                                             const DemoPopulationOptions& options = {},
                                             const Progress& progress = {});

}  // namespace bf
