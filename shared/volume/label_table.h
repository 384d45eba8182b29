// Atlas label tables: one label per line, "index name code" (the AAL
// `aal.nii.txt` layout; the code is AAL's 4-digit lobe/side code).
#pragma once

#include <map>
#include <string>
#include <string_view>

#include "core/result.h"

namespace bf {

struct AtlasLabel {
  int index = 0;
  std::string name;
  int code = 0;  // AAL: thousands = lobe group, last digit = side (1 left, 2 right, 0 midline)
};

struct LabelTable {
  std::map<int, AtlasLabel> labels;  // by index (the voxel value)
  const AtlasLabel* find(int index) const {
    auto it = labels.find(index);
    return it == labels.end() ? nullptr : &it->second;
  }
};

// AAL lobe groups (thousands digit of the code).
enum class LobeGroup { None = 0, Frontal = 2, Insula = 3, Limbic = 4, Occipital = 5, Parietal = 6,
                       DeepGrey = 7, Temporal = 8, Cerebellum = 9 };
const char* lobeGroupName(int group);

// Parse a table; errors name the line: "line 7: expected 'index name code'".
Result<LabelTable> parseLabelTable(std::string_view text);

}  // namespace bf
