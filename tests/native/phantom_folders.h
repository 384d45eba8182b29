// The analytic anatomy phantom (tests/support/analytic_anatomy.h) written as
// an anatomy folder (docs/formats.md "Gyral anatomy"), the input of the
// macro-element stage's CLI tests and, through it, of the element stage's.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "anatomy/anatomy_json.h"
#include "core/json.h"
#include "io/file_io.h"
#include "io/gifti_io.h"
#include "io/mesh_writers.h"
#include "../support/analytic_anatomy.h"

namespace bf::test {

inline void writeAnatomyFolder(const std::filesystem::path& dir, const AnatomyPhantom& ph, const GyralAnatomy& a) {
  const std::string d = dir.string() + "/";
  ASSERT_TRUE(io::writeGiftiSurface(d + "white.surf.gii", ph.white, "CortexRight"));
  ASSERT_TRUE(io::writeGiftiSurface(d + "pial.surf.gii", ph.pial, "CortexRight"));
  const auto table = io::gyralLabelTable(a);
  ASSERT_TRUE(io::writeGiftiLabels(d + "white.gyri.label.gii", a.whiteLabels, table, "CortexRight"));
  ASSERT_TRUE(io::writeGiftiLabels(d + "pial.gyri.label.gii", a.pialLabels, table, "CortexRight"));
  auto writeEnds = [&](const std::string& name, const std::vector<Eigen::Vector3d>& ends) {
    std::vector<io::NamedVertexArray> xyz(3);
    const char* names[3] = {"x", "y", "z"};
    for (int c = 0; c < 3; ++c) {
      xyz[c].name = names[c];
      for (const auto& p : ends) xyz[c].values.push_back(p[c]);
    }
    ASSERT_TRUE(io::writeGiftiMetrics(d + name, xyz));
  };
  writeEnds("white.columns.func.gii", a.columnEnds);
  writeEnds("pial.columns.func.gii", a.pialColumnEnds);
  ASSERT_TRUE(io::writeFileAtomic(d + "anatomy.json", anatomyJson(a, "right", Json::object()).dump(1)));
}

}  // namespace bf::test
