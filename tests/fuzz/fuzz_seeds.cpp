// Seed corpora for the fuzz targets, written by our own writers (tools/fuzz.sh runs it into
// build/fuzz/corpus/TARGET/): small valid files of each format, so that the fuzzer starts from inputs
// that reach deep into each reader rather than from random bytes.
//
// usage: fuzz_seeds DIR
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "anatomy/anatomy_json.h"
#include "contours/contour_nesting.h"
#include "contours/contour_stack_io.h"
#include "io/gifti_io.h"
#include "io/mesh_writers.h"
#include "elements/model_files.h"
#include "../support/analytic_macro_folder.h"
#include "io/nifti_io.h"
#include "io/obj_io.h"
#include "io/ply_io.h"

namespace fs = std::filesystem;
using namespace bf;

namespace {

void text(const fs::path& p, const std::string& s) { std::ofstream(p, std::ios::binary) << s; }

TriangleMesh tetrahedron() {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {10, 0, 0}, {0, 10, 0}, {0, 0, 10}};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return m;
}

ContourStack squares() {
  ContourStack s;
  s.name = "seed";
  for (int k = 0; k < 3; ++k) {
    Section sec;
    sec.offset = 0.7 * k;
    const Contour outer = {{0, 0}, {4, 0}, {4, 3}, {0, 3}}, hole = {{1, 1}, {1, 2}, {2, 2}, {2, 1}};
    sec.contours = {outer, hole};
    normalizeSection(sec);
    s.sections.push_back(sec);
  }
  return s;
}

GyralAnatomy twoGyri() {
  GyralAnatomy a;
  Lobe lobe;
  lobe.id = 1;
  lobe.name = "temporal";
  lobe.group = 8;
  lobe.gyri = {1, 2};
  a.lobes = {lobe};
  for (int g = 1; g <= 2; ++g) {
    Gyrus gy;
    gy.id = g;
    gy.name = g == 1 ? "Temporal_Sup_R" : "Temporal_Mid_R";
    gy.atlasIndex = 80 + 2 * g;
    gy.atlasCode = 8100 + 10 * g + 2;
    gy.lobe = 1;
    gy.neighbours = {3 - g};
    gy.areaPialMm2 = 100;
    gy.areaWhiteMm2 = 80;
    gy.symmetryWhite = {{0, 0, 0}, {1, 0, 0}};
    gy.symmetryPial = {{0, 0, 1}, {1, 0, 1}};
    a.gyri.push_back(gy);
  }
  SulcalBoundary b;
  b.gyrusA = 1;
  b.gyrusB = 2;
  b.onFundus = true;
  b.lengthPialMm = b.lengthWhiteMm = 1;
  b.white = {{0, 1, 0}, {1, 1, 0}};
  b.pial = {{0, 1, 1}, {1, 1, 1}};
  a.boundaries = {b};
  return a;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_seeds DIR\n");
    return 2;
  }
  const fs::path dir = argv[1];
  for (const char* t : {"contour_stack", "json", "grid_json", "points_json", "label_table", "anatomy_json", "ply",
                        "obj", "gifti", "nifti", "points_csv", "macro_element_set", "model", "swc", "ntscable"})
    fs::create_directories(dir / t);
  const std::string stack = writeContourStack(squares());
  text(dir / "contour_stack" / "squares.json", stack);
  text(dir / "json" / "stack.json", stack);
  text(dir / "json" / "values.json", R"({"a": [1, -2.5e-3, true, false, null], "b": {"c": "\u00e9\n"}})");
  text(dir / "grid_json" / "grid.json",
       R"({"u": [0, 1, 2, 3], "v": [0, 1, 2, 3], "values": [[0, 1, 0, 1], [1, 2, 1, 2], [0, 1, 0, 1], [1, 2, 1, 2]]})");
  text(dir / "grid_json" / "grid3.json",
       R"({"u": [0, 1], "v": [0, 1], "values": [[[0, 0, 0], [0, 1, 0]], [[1, 0, 0], [1, 1, 1]]], "periodic_u": false})");
  text(dir / "points_json" / "points.json", R"({"points": [[0, 0], [1, 1], [2, 0], [3, 1]], "t": [0, 1, 2, 3]})");
  text(dir / "points_json" / "values.json", R"({"points": [0, 1, 0, 1, 0]})");
  text(dir / "label_table" / "table.txt", "1 Precentral_L 2001\n2 Precentral_R 2002\n");
  text(dir / "anatomy_json" / "anatomy.json", anatomyJson(twoGyri(), "right", Json::object()).dump(1));
  text(dir / "points_csv" / "points.csv", "x,y,z\n1,2,3\n-4.5,1e-3,7\n\n");
  text(dir / "swc" / "cell.swc", "# a template cell\n1 1 0 0 0 5 -1\n2 3 10 0 0 1 1\n3 3 20 0.5 0 1 2\n4 4 0 30 0 2 1\n5 2 0 -8 1e-3 0.25 1\n");
  text(dir / "ntscable" / "small.nrn",
       "create soma, dendrite_1[2]\nproc chkspine() {\n pt3dadd($1,$2,$3,abs($4))\n}\nproc geometry() {\n"
       " soma connect dendrite_1[0] (0), 0.5\n for i = 0,1 {\n  dendrite_1[i] {\n  }\n }\n for i = 1,1 {\n"
       "  dendrite_1[fscan()] connect dendrite_1[i] (0), fscan()\n }\n}\ngeometry()\n"
       "SOMA COORDINATES AND DIAMETERS:\n 2\n -5 0 0 10\n 5 0 0 10\n"
       "NEURITE COORDINATES AND DIAMETERS:\n 1 2\n 0 0 0 2\n 0 10 0 2\n 1 2\n 0 10 0 1\n 5 20 0 -1\n"
       "CONNECTIONS:\n 0 1\n/* end */\n");
  text(dir / "swc" / "drawer.swc", "# units: mm\r\n1 1 1.5 2 3 0.01 -1\r\n2 1 -4 0 0 0.01 -1\r\n3 4 1.5 2.1 3 0.001 1\r\n4 7 -4 0 1 0 2  # custom\n");
  {
    test::SectorMacroFolder folder;  // two macro elements sharing a side
    folder.sector.meU = 2;
    folder.sector.meV = 1;
    folder.spans = 2;
    text(dir / "macro_element_set" / "two.json", folder.json().dump());
    test::ShellSector s;
    s.meU = s.meV = 1;
    s.eu = s.ev = 2;
    const HexModel model = test::makeShellSectorModel(s);
    std::string bytes = modelJson(model, "model.geometry.bin").dump();
    bytes.push_back('\0');
    bytes += modelGeometryBytes(model);
    text(dir / "model" / "sector.bin", bytes);
  }
  const TriangleMesh m = tetrahedron();
  bool ok = true;
  ok &= io::writeSurfaceByExtension((dir / "ply" / "tetra.ply").string(), m).isOk();
  ok &= io::writeObjMesh((dir / "obj" / "tetra.obj").string(), m).isOk();
  ok &= io::writeGiftiSurface((dir / "gifti" / "tetra.surf.gii").string(), m, "CortexRight").isOk();
  ok &= io::writeGiftiMetrics((dir / "gifti" / "tetra.func.gii").string(),
                              {{"u", {0, 1, 0.5, 0.25}, false}, {"v", {1, 0, 0.5, 0.75}, false}})
            .isOk();
  ok &= io::writeGiftiLabels((dir / "gifti" / "tetra.label.gii").string(), {0, 1, 1, 2},
                             {{0, "none", {0.6f, 0.6f, 0.6f, 1}}, {1, "one", {1, 0, 0, 1}}, {2, "two", {0, 1, 0, 1}}})
            .isOk();
  MaskVolume mask({3, 3, 2}, Eigen::Matrix4d::Identity(), 0);
  mask.at(1, 1, 0) = mask.at(1, 1, 1) = 1;
  ok &= io::writeMaskVolume((dir / "nifti" / "mask.nii").string(), mask).isOk();
  if (!ok) {
    std::fprintf(stderr, "fuzz_seeds: a writer failed\n");
    return 1;
  }
  return 0;
}
