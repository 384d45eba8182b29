// The drawer tree of a neuron population (thesis VIII: the finite elements "define a file structure
// isomorphic to the neocortex"; docs/formats.md "Drawer tree"): one folder per lobe / gyrus / macro element,
// one SWC file per finite element holding the cells whose soma it holds, and index.json with the counts of
// every level.  Built in memory (paths and bytes) here, in the core; the command writes it with
// io::writeDirectoryAtomic.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "core/json.h"
#include "elements/hex_model.h"
#include "elements/point_location.h"
#include "neurons/swc.h"

namespace bf {

// One cell in world coordinates (mm; radii in mm too), with the location of its soma (points[0]).
struct DrawerCell {
  SwcCell cell;
  Location soma;       // element 0: no element holds the soma
  int source = 0;      // index into the tree's source names
  int sourceCell = 0;  // 1-based cell number in that source
  // Optional: the element and (u, v, w) of every point (element 0 outside), written beside the drawer as
  // fe-NNNNNN.local.csv when the cells of a drawer have them.
  std::vector<Location> pointLocations;
};

struct DrawerTree {
  std::vector<std::pair<std::string, std::string>> files;  // relative path, bytes; index.json last
  Json index;
  long long assigned = 0, outside = 0, points = 0;
};

// A folder or file name from a model name: letters, digits, '.', '_', '-' kept, anything else '_'.
std::string drawerName(const std::string& name);
// "fe-000345.swc": the element id, zero-padded to 6 digits.
std::string drawerFileName(int element);

// `index` starts index.json (format, version, units, counts and lists are added); `sources` names the cells'
// sources in the per-cell header comments and in outside_cells.
DrawerTree buildDrawerTree(const HexModel& model, const std::vector<DrawerCell>& cells,
                           const std::vector<std::string>& sources, Json index);

}  // namespace bf
