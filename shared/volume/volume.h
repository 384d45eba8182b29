// Voxel volumes: a dense 3D grid with its voxel-to-world transform.
//
// World coordinates are millimetres in the scanner/template RAS frame (NIfTI
// sform convention).  Voxel (i, j, k) has its centre at voxelToWorld*(i,j,k,1);
// i varies fastest in `data`.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace bf {

template <class T>
struct Volume {
  std::array<int, 3> dims{0, 0, 0};
  Eigen::Matrix4d voxelToWorld = Eigen::Matrix4d::Identity();
  std::vector<T> data;

  Volume() = default;
  Volume(std::array<int, 3> d, const Eigen::Matrix4d& affine, T fill = T())
      : dims(d), voxelToWorld(affine),
        data(static_cast<size_t>(d[0]) * d[1] * d[2], fill) {}

  size_t size() const { return data.size(); }
  bool inside(int i, int j, int k) const {
    return i >= 0 && j >= 0 && k >= 0 && i < dims[0] && j < dims[1] && k < dims[2];
  }
  size_t index(int i, int j, int k) const {
    return static_cast<size_t>(i) + static_cast<size_t>(dims[0]) * (static_cast<size_t>(j) + static_cast<size_t>(dims[1]) * k);
  }
  T& at(int i, int j, int k) { return data[index(i, j, k)]; }
  const T& at(int i, int j, int k) const { return data[index(i, j, k)]; }

  Eigen::Vector3d worldOf(double i, double j, double k) const {
    return (voxelToWorld * Eigen::Vector4d(i, j, k, 1.0)).head<3>();
  }
  Eigen::Vector3d voxelOf(const Eigen::Vector3d& world) const {
    return (voxelToWorld.inverse() * Eigen::Vector4d(world.x(), world.y(), world.z(), 1.0)).head<3>();
  }
  // Edge lengths of a voxel in mm (columns of the linear part).
  Eigen::Vector3d spacing() const {
    return Eigen::Vector3d(voxelToWorld.block<3, 1>(0, 0).norm(), voxelToWorld.block<3, 1>(0, 1).norm(),
                           voxelToWorld.block<3, 1>(0, 2).norm());
  }
  double voxelVolume() const { return std::abs(voxelToWorld.block<3, 3>(0, 0).determinant()); }

  // Same grid, different content.
  template <class U>
  Volume<U> like(U fill = U()) const { return Volume<U>(dims, voxelToWorld, fill); }
};

using ScalarVolume = Volume<float>;    // intensities
using MaskVolume = Volume<uint8_t>;    // binary solids: 0 outside, 1 inside
using LabelVolume = Volume<int32_t>;   // atlas labels (0 = none)

}  // namespace bf
