// Fluid voxels labelled by their nearest lining tissue (see header).
#include "volume/ventricle_fill.h"

#include "volume/distance_transform.h"
#include "volume/geodesic_voronoi.h"

namespace bf {

MaskVolume ventriclesNearestToWhite(const MaskVolume& pockets, const MaskVolume& white, const MaskVolume& tissue,
                                    double rimMm) {
  constexpr int32_t kWhite = 1, kOther = 2;
  const Volume<float> toWhite = squaredDistanceTo(white, 1);
  const float rim2 = static_cast<float>(rimMm * rimMm);
  LabelVolume seeds = pockets.like<int32_t>(0);
  MaskVolume domain = pockets.like<uint8_t>(0);
  for (size_t s = 0; s < pockets.size(); ++s) {
    if (tissue.data[s]) seeds.data[s] = toWhite.data[s] <= rim2 ? kWhite : kOther;
    domain.data[s] = (pockets.data[s] || tissue.data[s]) ? 1 : 0;
  }
  VoronoiPartition lining = geodesicVoronoi(seeds, domain);
  MaskVolume out = pockets.like<uint8_t>(0);
  for (size_t s = 0; s < pockets.size(); ++s)
    out.data[s] = (pockets.data[s] && !tissue.data[s] && lining.label.data[s] == kWhite) ? 1 : 0;
  return out;
}

}  // namespace bf
