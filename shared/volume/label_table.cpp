// Parsing of "index name code" atlas label tables (AAL's aal.nii.txt).
#include "volume/label_table.h"

#include <sstream>

namespace bf {

const char* lobeGroupName(int group) {
  switch (group) {
    case 2: return "frontal";
    case 3: return "insula";
    case 4: return "limbic";
    case 5: return "occipital";
    case 6: return "parietal";
    case 7: return "deep_grey";
    case 8: return "temporal";
    case 9: return "cerebellum";
    default: return "other";
  }
}

Result<LabelTable> parseLabelTable(std::string_view text) {
  LabelTable table;
  std::istringstream in{std::string(text)};
  std::string line;
  int lineNo = 0;
  while (std::getline(in, line)) {
    ++lineNo;
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t')) line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    AtlasLabel label;
    std::string extra;
    if (!(fields >> label.index >> label.name >> label.code))
      return Result<LabelTable>::fail("line " + std::to_string(lineNo) + ": expected 'index name code'");
    if (fields >> extra)
      return Result<LabelTable>::fail("line " + std::to_string(lineNo) + ": unexpected text '" + extra + "'");
    if (label.index <= 0)
      return Result<LabelTable>::fail("line " + std::to_string(lineNo) + ": label index must be positive");
    if (table.labels.count(label.index))
      return Result<LabelTable>::fail("line " + std::to_string(lineNo) + ": label index " +
                                      std::to_string(label.index) + " repeated");
    table.labels[label.index] = label;
  }
  if (table.labels.empty()) return Result<LabelTable>::fail("no labels in table");
  return table;
}

}  // namespace bf
