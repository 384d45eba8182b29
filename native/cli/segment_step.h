// The segmentation step shared by `segment` and `build`: read inputs, segment,
// write the solids and the report.
#pragma once

#include <string>

#include "cli/args.h"
#include "core/json.h"
#include "core/result.h"
#include "volume/hemisphere_segmentation.h"

namespace bf::cli {

struct SegmentRequest {
  std::string t1, atlas, atlasTable;
  SegmentationOptions options;
};

// From --t1/--atlas/--atlas-table/--hemisphere/--atlas-shift with the defaults.
Result<SegmentRequest> segmentRequestFrom(const Args& args);

// Writes outDir/{white,pial,ribbon}.nii.gz and outDir/segment.json; returns
// the report.  `solids` (optional) receives the segmentation for later steps.
Result<Json> runSegmentStep(const SegmentRequest& request, const std::string& outDir, const Progress& progress,
                            HemisphereSegmentation* solids = nullptr);

}  // namespace bf::cli
