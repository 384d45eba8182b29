// Orchestration of the contour stage (see section_contours.h).
#include "contours/section_contours.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "contours/contour_correspondence.h"
#include "contours/contour_nesting.h"
#include "contours/marching_squares.h"
#include "contours/polygon_geometry.h"
#include "core/json.h"

namespace bf {
namespace {

// Trilinear interpolation of the mask at voxel coordinates; voxels outside
// the grid are 0, so the 0.5 iso-surface always closes.
inline double sampleTrilinear(const MaskVolume& v, const Eigen::Vector3d& x) {
  const double fx = std::floor(x.x()), fy = std::floor(x.y()), fz = std::floor(x.z());
  const int i = static_cast<int>(fx), j = static_cast<int>(fy), k = static_cast<int>(fz);
  if (i < -1 || j < -1 || k < -1 || i >= v.dims[0] || j >= v.dims[1] || k >= v.dims[2]) return 0.0;
  const double ax = x.x() - fx, ay = x.y() - fy, az = x.z() - fz;
  double sum = 0.0;
  for (int dk = 0; dk < 2; ++dk) {
    const int kk = k + dk;
    if (kk < 0 || kk >= v.dims[2]) continue;
    const double wz = dk ? az : 1.0 - az;
    for (int dj = 0; dj < 2; ++dj) {
      const int jj = j + dj;
      if (jj < 0 || jj >= v.dims[1]) continue;
      const double wy = dj ? ay : 1.0 - ay;
      for (int di = 0; di < 2; ++di) {
        const int ii = i + di;
        if (ii < 0 || ii >= v.dims[0]) continue;
        if (v.at(ii, jj, kk)) sum += wz * wy * (di ? ax : 1.0 - ax);
      }
    }
  }
  return sum;
}

}  // namespace

SectionFrame sectionFrameForAxis(int axis) {
  SectionFrame f;
  f.origin = Eigen::Vector3d::Zero();
  switch (axis) {
    case 0: f.uAxis = Eigen::Vector3d::UnitY(), f.vAxis = Eigen::Vector3d::UnitZ(), f.normal = Eigen::Vector3d::UnitX(); break;
    case 1: f.uAxis = -Eigen::Vector3d::UnitX(), f.vAxis = Eigen::Vector3d::UnitZ(), f.normal = Eigen::Vector3d::UnitY(); break;
    default: f.uAxis = Eigen::Vector3d::UnitX(), f.vAxis = Eigen::Vector3d::UnitY(), f.normal = Eigen::Vector3d::UnitZ(); break;
  }
  return f;
}

Result<ContourStack> extractContours(const MaskVolume& solid, const ContourOptions& options, const Progress& progress,
                                     ContourStats* statsOut) {
  using R = Result<ContourStack>;
  if (options.axis < 0 || options.axis > 2) return R::fail("axis must be 0 (x), 1 (y) or 2 (z)");
  if (!(std::isfinite(options.spacing) && options.spacing > 0)) return R::fail("section spacing must be a positive number of mm");
  if (!(std::isfinite(options.pointSpacing) && options.pointSpacing > 0))
    return R::fail("point spacing must be a positive number of mm");
  if (!(std::isfinite(options.relativeSmoothing) && options.relativeSmoothing >= 0))
    return R::fail("relative smoothing must be a number >= 0");
  if (options.samplesPerVoxel < 1 || options.samplesPerVoxel > 16) return R::fail("samples per voxel must be 1 to 16");
  const auto& d = solid.dims;
  if (d[0] <= 0 || d[1] <= 0 || d[2] <= 0 || solid.data.size() != static_cast<size_t>(d[0]) * d[1] * d[2])
    return R::fail("mask has no voxels or inconsistent dimensions");
  const Eigen::Matrix3d linear = solid.voxelToWorld.block<3, 3>(0, 0);
  const Eigen::Vector3d translation = solid.voxelToWorld.block<3, 1>(0, 3);
  const double det = linear.determinant();
  if (!solid.voxelToWorld.allFinite() || !(std::abs(det) > 0)) return R::fail("mask voxel-to-world transform is singular");
  const Eigen::Matrix3d toVoxel = linear.inverse();

  const SectionFrame frame = sectionFrameForAxis(options.axis);
  // Extent of the solid in the frame, from the centres of nonzero voxels.
  double lo[3] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                  std::numeric_limits<double>::infinity()};
  double hi[3] = {-lo[0], -lo[1], -lo[2]};
  const Eigen::Vector3d dirs[3] = {frame.uAxis, frame.vAxis, frame.normal};
  size_t insideCount = 0;
  for (int k = 0; k < d[2]; ++k)
    for (int j = 0; j < d[1]; ++j)
      for (int i = 0; i < d[0]; ++i) {
        if (!solid.at(i, j, k)) continue;
        ++insideCount;
        const Eigen::Vector3d p = linear * Eigen::Vector3d(i, j, k) + translation;
        for (int a = 0; a < 3; ++a) {
          const double c = dirs[a].dot(p);
          lo[a] = std::min(lo[a], c);
          hi[a] = std::max(hi[a], c);
        }
      }
  if (insideCount == 0) return R::fail("mask is empty (no nonzero voxel)");
  // The interpolated mask is nonzero only within one voxel step of a nonzero
  // voxel centre: that reach bounds the iso-surface along each direction.
  double reach[3];
  for (int a = 0; a < 3; ++a)
    reach[a] = std::abs(dirs[a].dot(linear.col(0))) + std::abs(dirs[a].dot(linear.col(1))) +
               std::abs(dirs[a].dot(linear.col(2)));

  const Eigen::Vector3d voxelSize = solid.spacing();
  const double h = voxelSize.minCoeff() / options.samplesPerVoxel;
  const long kLo = static_cast<long>(std::ceil((lo[2] - reach[2]) / options.spacing));
  const long kHi = static_cast<long>(std::floor((hi[2] + reach[2]) / options.spacing));
  SampleGrid grid;
  grid.step = h;
  grid.u0 = std::floor((lo[0] - reach[0]) / h - 2) * h;
  grid.v0 = std::floor((lo[1] - reach[1]) / h - 2) * h;
  grid.nx = static_cast<int>(std::ceil((hi[0] + reach[0] - grid.u0) / h)) + 3;
  grid.ny = static_cast<int>(std::ceil((hi[1] + reach[1] - grid.v0) / h)) + 3;
  if (static_cast<double>(grid.nx) * grid.ny > 1e8) return R::fail("section grid too large (over 1e8 samples)");
  grid.values.assign(static_cast<size_t>(grid.nx) * grid.ny, 0.0f);

  SmoothingOptions smoothing;
  smoothing.sampleSpacing = h;
  smoothing.voxelSize = voxelSize.minCoeff();
  smoothing.relativeSmoothing = options.relativeSmoothing;
  smoothing.pointSpacing = options.pointSpacing;
  SmoothingStats smoothStats;
  ContourStats stats;
  stats.sampleSpacing = h;

  const Eigen::Vector3d du = toVoxel * (frame.uAxis * h);
  const Eigen::Vector3d dv = toVoxel * (frame.vAxis * h);
  std::vector<Section> sections;
  const long total = std::max(0L, kHi - kLo + 1);
  sections.reserve(total);
  for (long k = kLo; k <= kHi; ++k) {
    const double offset = static_cast<double>(k) * options.spacing;
    const Eigen::Vector3d corner =
        frame.origin + offset * frame.normal + grid.u0 * frame.uAxis + grid.v0 * frame.vAxis;
    const Eigen::Vector3d base = toVoxel * (corner - translation);
    for (int j = 0; j < grid.ny; ++j) {
      const Eigen::Vector3d row = base + j * dv;
      float* out = &grid.values[static_cast<size_t>(j) * grid.nx];
      for (int i = 0; i < grid.nx; ++i) out[i] = static_cast<float>(sampleTrilinear(solid, row + i * du));
    }
    std::vector<Contour> raw = marchingSquares(grid, 0.5);
    const double minArea = kMinContourAreaCells * h * h;
    std::vector<Contour> kept;
    kept.reserve(raw.size());
    for (auto& c : raw) {
      if (std::abs(signedArea(c)) < minArea) {
        ++stats.droppedSmall;
        continue;
      }
      kept.push_back(std::move(c));
    }
    Section section;
    section.offset = offset;
    section.contours = smoothSectionContours(kept, smoothing, &smoothStats);
    normalizeSection(section);
    sections.push_back(std::move(section));
    progress.report("contours", static_cast<double>(k - kLo + 1) / total);
  }
  size_t first = 0, last = sections.size();
  while (first < last && sections[first].contours.empty()) ++first;
  while (last > first && sections[last - 1].contours.empty()) --last;
  if (first == last) return R::fail("mask has no section with a contour at spacing " + formatNumber(options.spacing) + " mm");

  ContourStack stack;
  stack.name = options.name;
  stack.frame = frame;
  stack.sections.assign(std::make_move_iterator(sections.begin() + first), std::make_move_iterator(sections.begin() + last));
  stack.links = linkAdjacentSections(stack.sections, h);

  stats.sections = static_cast<int>(stack.sections.size());
  for (const auto& s : stack.sections) {
    stats.contours += static_cast<int>(s.contours.size());
    for (const auto& c : s.contours) stats.points += static_cast<int>(c.size());
  }
  stats.refits = smoothStats.refits;
  stats.rawFallbacks = smoothStats.rawFallbacks;
  stats.fitFailures = smoothStats.fitFailures;
  if (statsOut) *statsOut = stats;
  return stack;
}

}  // namespace bf
