// The anatomy stage's data (thesis V-B/C/D, VI-A/B): the neocortex of one
// hemisphere divided into lobes and major gyri on both cortical surfaces,
// with the three kinds of dividing lines of neuroanatomical consistency
// (sulcal boundaries, gyral lines of symmetry, gyral ribs) and the columns
// that join the white surface to the pial one.  Plain structs; every
// per-vertex array is indexed like the vertices of its surface.  The file
// form of this struct is anatomy.json + GIFTI (docs/formats.md "Gyral
// anatomy"); the macro-element stage reads it.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace bf {

using Polyline3 = std::vector<Eigen::Vector3d>;

struct GyralRib {
  Polyline3 pial, white;  // from border to border, across the gyrus
  double bendDeg = 0;     // turn of the line of symmetry at the rib
};

struct Gyrus {
  int id = 0;  // 1..G, the label files' key
  std::string name;  // the atlas's name (Temporal_Mid_R)
  int atlasIndex = 0, atlasCode = 0;
  int lobe = 0;                 // Lobe::id
  std::vector<int> neighbours;  // gyrus ids sharing a border on the white surface, ascending
  double areaPialMm2 = 0, areaWhiteMm2 = 0;
  Polyline3 symmetryPial, symmetryWhite;  // line of symmetry, end to end
  std::vector<GyralRib> ribs;
};

struct Lobe {
  int id = 0;        // 1..L
  std::string name;  // lobeGroupName() of the AAL group
  int group = 0;     // AAL lobe group (thousands digit)
  std::vector<int> gyri;
};

struct SulcalBoundary {
  int gyrusA = 0, gyrusB = 0;  // a < b
  bool onFundus = false;
  double lengthPialMm = 0, lengthWhiteMm = 0;
  Polyline3 pial, white;
};

struct GyralAnatomy {
  std::vector<int> pialLabels, whiteLabels;  // 0 = non-neocortex, else Gyrus::id
  std::vector<Lobe> lobes;
  std::vector<Gyrus> gyri;
  std::vector<SulcalBoundary> boundaries;
  std::vector<Eigen::Vector3d> columnEnds;  // per white vertex: the column's end on the pial surface
  std::vector<Eigen::Vector3d> pialColumnEnds;  // per pial vertex: its column's end on the white surface (traced inward)
  double nonNeocortexPialMm2 = 0, nonNeocortexWhiteMm2 = 0;
};

}  // namespace bf
