// SWC neuron morphologies (Cannon et al. 1998; NeuroMorpho.Org's conventions): one point per line,
// `id type x y z radius parent`, `#` comments, parent -1 for a root, parents before children.  A
// template cell (the input of `brainforest neurons place`) has exactly one root, its soma; a drawer file
// (docs/formats.md "SWC cells and drawer trees") holds several cells, each with its own root.  The
// reader refuses what would make a cell ambiguous or a fuzzer's input expensive, with one line naming
// the file, the line and the problem; the writer prints each number in its shortest round-trip form
// (std::to_chars), so parseSwc(writeSwc(f)) == f bit for bit.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "core/result.h"

namespace bf {

// Type codes: 0 undefined, 1 soma, 2 axon, 3 basal dendrite, 4 apical dendrite, 5..kSwcMaxType custom
// (NeuroMorpho's fork/end/custom points); negative codes and codes above kSwcMaxType are unknown.
enum SwcType : int { kSwcUndefined = 0, kSwcSoma = 1, kSwcAxon = 2, kSwcBasal = 3, kSwcApical = 4 };
constexpr int kSwcMaxType = 255;
// Ids are 1..kSwcMaxId; |coordinate| and radius at most kSwcMaxCoordinate (1e9: a kilometre in µm).
constexpr long long kSwcMaxId = 2147483647;
constexpr double kSwcMaxCoordinate = 1e9;

struct SwcPoint {
  long long id = 0;  // the file's id, 1..kSwcMaxId, unique in the file
  int type = 0;
  Eigen::Vector3d position =
      Eigen::Vector3d::Zero();  // the file's units: µm for template cells, mm in drawers
  double radius = 0;            // same units, >= 0
  int parent = -1;              // index into SwcCell::points (< this point's index), -1 for the root
};

// One tree: points[0] is the root (the soma, conventionally type 1); each point's parent comes before it.
struct SwcCell {
  std::vector<SwcPoint> points;
};

struct SwcFile {
  std::vector<std::string> comments;  // the text after '#' of each full-line comment, in order
  std::vector<SwcCell> cells;         // in the order of their roots
};

// Any number (>= 1) of cells.  Messages: "PATH: line N: problem".
Result<SwcFile> parseSwc(std::string_view text, const std::string& path);
// Exactly one cell (a template): a second root is an error.
Result<SwcFile> parseSwcCell(std::string_view text, const std::string& path);

// Comments first, then the cells' points in order; parents are written as their points' ids.  The ids
// must be unique across the file (the reader checks it; the writer does not renumber).
std::string writeSwc(const SwcFile& file);

// Appends the points of `cell` as SWC lines numbered firstId, firstId + 1, ... in order (parents alike): the
// drawer files' writer, which renumbers every cell without copying it.
void appendSwcCell(std::string& out, const SwcCell& cell, long long firstId);

// Total cable length: the sum over non-root points of the distance to the parent (file units).
double cableLength(const SwcCell& cell);

}  // namespace bf
