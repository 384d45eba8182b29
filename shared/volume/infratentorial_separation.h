// The cerebellum and brainstem told from the cerebrum by the image itself,
// for atlases that do not label them (many cortical parcellations): without
// infratentorial labels the geodesic Voronoi of the segmentation gives the
// cerebellum to the nearest cortical label (occipital, fusiform, lingual),
// and the pial solid takes in tens of millilitres of it.
//
// Method: first, tissue more than 3 mm below the occipital and temporal
// labels of its vertical column (the lobes that rest on the tentorium, so
// only the cerebellum lies under them) is infratentorial.  Then: the
// tentorium cerebelli and the CSF around it are dark in a T1, so
// paths through tissue (voxels brighter than the grey/CSF partial-volume
// boundary, half the grey mean of a two-class mixture of the brain's
// intensities: the boundary the pial growth itself uses) cross from the
// cerebrum to the cerebellum only through the brainstem and where the gap is
// not resolved.  A geodesic Voronoi restricted to that tissue, seeded by the
// cortical labels and by the infratentorial tissue so far (below the
// columns' floors and below the lowest cerebral label), gives it every
// tissue voxel it reaches first; those voxels then seed the segmentation's
// own Voronoi as infratentorial.  (Geodesic, tissue-constrained region
// competition as in brain-extraction and parcellation tools, e.g. the
// watershed of Hahn & Peitgen 2000; the tentorium as the separating dark
// sheet, as cerebellum-removal steps use it.)
#pragma once

#include "core/json.h"
#include "core/result.h"
#include "volume/volume.h"

namespace bf {

struct InfratentorialSeeds {
  int64_t columnSeedVoxels = 0;  // below the occipital and temporal labels of their column
  int64_t addedVoxels = 0;       // then reached first through tissue from the infratentorial seeds
  double tissueThreshold = 0;    // intensity: tissue above it
  Json report;                   // {"method": "image", "tissue_threshold", "seed_ml"}
};

// `seeds`: the segmentation's Voronoi seeds (atlas indices > 0, `infratentorialSeed` below the cerebrum,
// 0 unlabelled); `domain`: the voxels its Voronoi may cross; `t1`: the brain-extracted T1 on the same
// grid.  Sets every unlabelled tissue voxel the infratentorial seed reaches first to
// `infratentorialSeed`.  Fails when the brain has too few distinct intensities for the mixture.
// `roof`: voxels of the atlas labels of the lobes over the tentorium (occipital, temporal).
Result<InfratentorialSeeds> seedInfratentorialFromImage(const ScalarVolume& t1, const MaskVolume& domain,
                                                        const MaskVolume& roof, LabelVolume& seeds,
                                                        int32_t infratentorialSeed);

}  // namespace bf
