// Synthetic solids for tests: mask volumes voxelized from implicit shapes
// with known sections, so tests compare against analytic truth.  A voxel is
// inside when its centre is inside the shape.  The voxel-to-world transform
// may be rotated (oblique sform) to test affine handling.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <functional>

#include "volume/volume.h"

namespace bf::test {

// Signed "inside" test in world mm.
using Shape = std::function<bool(const Eigen::Vector3d&)>;

// Voxelize `inside` over the world box [lo, hi] with cubic voxels of `voxel`
// mm whose axes are the columns of `rotation` (identity: axis-aligned).
inline MaskVolume voxelize(const Shape& inside, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double voxel,
                           const Eigen::Matrix3d& rotation = Eigen::Matrix3d::Identity()) {
  // Bounds of the box in the rotated grid frame.
  Eigen::Vector3d glo = Eigen::Vector3d::Constant(1e300), ghi = -glo;
  for (int c = 0; c < 8; ++c) {
    Eigen::Vector3d corner((c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(), (c & 4) ? hi.z() : lo.z());
    Eigen::Vector3d g = rotation.transpose() * corner;
    glo = glo.cwiseMin(g);
    ghi = ghi.cwiseMax(g);
  }
  std::array<int, 3> dims;
  for (int a = 0; a < 3; ++a) dims[a] = static_cast<int>(std::ceil((ghi[a] - glo[a]) / voxel)) + 3;
  Eigen::Matrix4d affine = Eigen::Matrix4d::Identity();
  affine.block<3, 3>(0, 0) = rotation * voxel;
  affine.block<3, 1>(0, 3) = rotation * (glo - Eigen::Vector3d::Constant(voxel));
  MaskVolume m(dims, affine, 0);
  for (int k = 0; k < dims[2]; ++k)
    for (int j = 0; j < dims[1]; ++j)
      for (int i = 0; i < dims[0]; ++i) m.at(i, j, k) = inside(m.worldOf(i, j, k)) ? 1 : 0;
  return m;
}

inline Eigen::Matrix3d obliqueRotation() {
  return (Eigen::AngleAxisd(0.35, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(0.25, Eigen::Vector3d::UnitX()) *
          Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitY()))
      .toRotationMatrix();
}

inline Shape sphereShape(const Eigen::Vector3d& c, double r) {
  return [=](const Eigen::Vector3d& p) { return (p - c).norm() <= r; };
}

inline MaskVolume makeSphereMask(double radius, double voxel, const Eigen::Vector3d& centre,
                                 const Eigen::Matrix3d& rotation = Eigen::Matrix3d::Identity()) {
  const Eigen::Vector3d r = Eigen::Vector3d::Constant(radius + 2 * voxel);
  return voxelize(sphereShape(centre, radius), centre - r, centre + r, voxel, rotation);
}

// Hollow sphere: radii rin < rout, both surfaces closed.
inline MaskVolume makeHollowSphereMask(double rin, double rout, double voxel, const Eigen::Vector3d& centre) {
  const Eigen::Vector3d r = Eigen::Vector3d::Constant(rout + 2 * voxel);
  return voxelize([=](const Eigen::Vector3d& p) { double d = (p - centre).norm(); return d <= rout && d >= rin; },
                  centre - r, centre + r, voxel);
}

// Torus with its axis along `axis` (unit), major radius R, tube radius r.
inline Shape torusShape(const Eigen::Vector3d& c, const Eigen::Vector3d& axis, double R, double r) {
  return [=](const Eigen::Vector3d& p) {
    Eigen::Vector3d q = p - c;
    double h = q.dot(axis);
    double rho = (q - h * axis).norm();
    return (rho - R) * (rho - R) + h * h <= r * r;
  };
}

inline MaskVolume makeTorusMask(double R, double r, double voxel, const Eigen::Vector3d& centre,
                                const Eigen::Vector3d& axis) {
  const Eigen::Vector3d e = Eigen::Vector3d::Constant(R + r + 2 * voxel);
  return voxelize(torusShape(centre, axis, R, r), centre - e, centre + e, voxel);
}

// Two spheres of radius r whose centres are 2r apart along x: they touch at one point.
inline MaskVolume makeTouchingBlobsMask(double r, double voxel, const Eigen::Vector3d& centre) {
  const Eigen::Vector3d a = centre - Eigen::Vector3d(r, 0, 0), b = centre + Eigen::Vector3d(r, 0, 0);
  const Eigen::Vector3d e(2 * r + 2 * voxel, r + 2 * voxel, r + 2 * voxel);
  return voxelize([=](const Eigen::Vector3d& p) { return (p - a).norm() <= r || (p - b).norm() <= r; }, centre - e,
                  centre + e, voxel);
}

// Cube of half side `half` with a cylindrical tunnel of radius `radius`
// along world y through its centre: coronal sections are squares with a hole.
inline MaskVolume makeTunnelCubeMask(double half, double radius, double voxel, const Eigen::Vector3d& centre) {
  const Eigen::Vector3d e = Eigen::Vector3d::Constant(half + 2 * voxel);
  return voxelize(
      [=](const Eigen::Vector3d& p) {
        Eigen::Vector3d q = p - centre;
        bool inCube = std::abs(q.x()) <= half && std::abs(q.y()) <= half && std::abs(q.z()) <= half;
        return inCube && q.x() * q.x() + q.z() * q.z() > radius * radius;
      },
      centre - e, centre + e, voxel);
}

}  // namespace bf::test
