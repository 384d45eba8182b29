// Serial-section contours: the data that flows from the contour stage to the
// surface reconstruction (thesis Chapter II-B: simple closed polygons with
// uniform orientation, grouped by correspondence).
//
// Section k lies in the plane origin + offset_k * normal.  A contour point
// (u, v) is the world point origin + offset*normal + u*uAxis + v*vAxis, with
// (uAxis, vAxis, normal) a right-handed orthonormal frame, in millimetres.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <string>
#include <vector>

namespace bf {

struct SectionFrame {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d uAxis = Eigen::Vector3d::UnitX();
  Eigen::Vector3d vAxis = Eigen::Vector3d::UnitY();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
};

// A closed simple polygon in section coordinates; the last point is not a
// repeat of the first.  After normalization, outer boundaries (even nesting
// depth) are counter-clockwise and holes (odd depth) clockwise.
using Contour = std::vector<Eigen::Vector2d>;

struct Section {
  double offset = 0.0;
  std::vector<Contour> contours;
  // Nesting depth of each contour (0 = outermost); filled by normalization.
  std::vector<int> depth;
  // Index of the enclosing contour, or -1; filled by normalization.
  std::vector<int> parent;
};

// Correspondence: contour `from` of section k and contour `to` of section k+1
// belong to the same object (their interiors overlap when projected).
struct ContourLink {
  int section = 0;  // k
  int from = 0;     // contour index in section k
  int to = 0;       // contour index in section k+1
};

struct ContourStack {
  std::string name;
  SectionFrame frame;
  std::vector<Section> sections;  // offsets strictly increasing
  std::vector<ContourLink> links;

  Eigen::Vector3d toWorld(double offset, const Eigen::Vector2d& uv) const {
    return frame.origin + offset * frame.normal + uv.x() * frame.uAxis + uv.y() * frame.vAxis;
  }
};

}  // namespace bf
