// Gyri on one surface (thesis VI-A, automated): atlas labels as seeds, the
// borders moved onto the sulcal fundi of the surface itself, and every gyrus
// a topological disk.  The steps, each in its own file:
//   1. seeds: each atlas region eroded by seedErosionMm (more than the atlas's
//      misregistration, so that every seed lies inside its true gyrus);
//   2. gyral_watershed: flooding by sulcal depth from the seeds, so that the
//      fronts of neighbouring gyri meet on the fundus between them;
//   3. gyral_disk_cleaning: fragments merged, holes filled;
//   4. label_borders + sulcal_fundus: a border that is not on a fundus (two
//      gyri meeting on a plain or a pole) gets the atlas's border back,
//      smoothed, and the disks are made again.
#pragma once

#include <vector>

#include "anatomy/gyral_disk_cleaning.h"
#include "anatomy/label_borders.h"
#include "anatomy/sulcal_fundus.h"
#include "surfaces/mesh_adjacency.h"

namespace bf {

struct GyralLabellingOptions {
  double seedErosionMm = 3.0;      // atlas borders are off by up to ~2 mm
  double minExcludedAreaMm2 = 50;  // smaller islands of the excluded region are merged into the gyri around them
  int atlasBorderSmoothing = 3;    // majority-filter passes over a kept atlas border
  FundusOptions fundus;
};

struct GyralLabelling {
  std::vector<int> labels;  // per vertex: 0 = excluded, else the atlas label (index) of its gyrus
  std::vector<LabelBorder> borders;      // between gyri (both labels > 0)
  std::vector<FundusVerdict> verdicts;   // per border
  std::vector<char> atlasBorderKept;     // per border: not on a fundus, the atlas border was kept
  int seeds = 0;
  DiskCleaning cleaning;                 // the last cleaning pass (fragments / holes over both passes)
  std::vector<int> unseeded;             // atlas labels whose eroded region was empty (seeded at their core)
};

// atlasLabels: per vertex, the atlas label of the cortex it lies on, 0 = non-neocortex (never flooded).
// positions: the geometry to measure distances on (a smoothed copy of the mesh); depth: sulcal depth (mm);
// vertexArea: mm² per vertex.
GyralLabelling labelGyri(const TriangleMesh& mesh, const MeshAdjacency& adjacency,
                         const std::vector<Eigen::Vector3d>& positions, const std::vector<double>& depth,
                         const std::vector<double>& vertexArea, const std::vector<int>& atlasLabels,
                         const GyralLabellingOptions& options = {});

// Mesh helpers the stage shares: a third of each incident triangle's area per vertex.
std::vector<double> vertexAreas(const TriangleMesh& mesh, const std::vector<Eigen::Vector3d>& positions);

}  // namespace bf
