// Point location in the finite-element model: which element holds a point x
// and its local (u, v, w) there, the inverse of the tricubic map
// (elements/tricubic_map.h).  A uniform grid over the elements' bounding
// boxes gives the candidates (each box padded for the interpolant's
// overshoot between nodes); Newton's method on x(p) - x = 0 from the centre
// solves each candidate, abandoned when it leaves the element's neighbourhood.
// The same code runs natively and in WebAssembly.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "elements/hex_model.h"
#include "elements/tricubic_map.h"

namespace bf {

struct Location {
  int element = 0;                                         // id, 0 when no element holds the point
  Eigen::Vector3d local = Eigen::Vector3d::Constant(0.5);  // (u, v, w) in [0, 1]^3
};

class PointLocator {
 public:
  explicit PointLocator(const HexModel& model);

  // The element of smallest id that holds x (within `tolerance` of its parameter cube).
  Location locate(const Eigen::Vector3d& x, double tolerance = 1e-9) const;
  // Every element that holds x (for the overlap measure of thesis V-B (ii)).
  std::vector<Location> locateAll(const Eigen::Vector3d& x, double tolerance = 1e-9) const;

  // Newton inversion in one element: true and p when x(p) = x with p in [-tolerance, 1 + tolerance]^3.
  bool invert(int element, const Eigen::Vector3d& x, Eigen::Vector3d& p, double tolerance = 1e-9) const;

  const HexModel& model() const { return model_; }

 private:
  template <class Visit>
  void candidates(const Eigen::Vector3d& x, Visit&& visit) const;

  const HexModel& model_;
  // No copy of the elements' 64 nodes here: gathered from the model per candidate (64 loads against Newton's
  // ~10 tricubic samples), since a copy of every element's was 1.5 KB an element, 150 MB of a 10^5-element
  // model's WASM heap, written at every load (issue 17).
  std::vector<Eigen::AlignedBox3d> boxes_;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  double cell_ = 1;
  std::array<int, 3> dims_{1, 1, 1};
  std::vector<int> cellStart_, cellElements_;  // CSR lists of element indices per cell
};

}  // namespace bf
