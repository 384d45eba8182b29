// Model .glb (native/io/model_glb_writer.h): the analytic shell-sector model
// (support/analytic_hex_model.h) written, checked by the Khronos validator
// (npm gltf-validator: no error, no warning) and decoded independently of the
// C++ side by tests/support/decode_model_glb.mjs (three.js's Draco decoder,
// the JSON and property tables read in JavaScript): per gyrus node the
// triangle count (18 per face on the gyrus's boundary: non-interior, or
// interior towards another gyrus), the elements, macro elements, gyrus and
// lobe on it, the same feature IDs on every triangle's corners; each gyrus
// mesh closed (welded by position, every edge used by exactly two triangles
// in opposite directions, a sphere) and outward (its signed volume that of
// its elements); the property tables equal to the model.  Failures leave
// nothing behind.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "../support/analytic_hex_model.h"
#include "cli_runner.h"
#include "core/json.h"
#include "io/model_glb_writer.h"

namespace bf {
namespace {

namespace fs = std::filesystem;

const Json& at(const Json& j, const char* key) {
  static const Json null;
  const Json* f = j.find(key);
  EXPECT_NE(f, nullptr) << "missing key " << key;
  return f ? *f : null;
}

std::string nodeProgram() { return fs::exists("/usr/bin/node") ? "/usr/bin/node" : "node"; }

// Runs `node tests/support/<script> <glb>`; its JSON line and exit status.
Json runNodeScript(const char* script, const fs::path& glb, int* exitCode) {
  const fs::path out = glb.string() + "." + script + ".json";
  const std::string cmd = "cd '" + std::string(BF_SOURCE_DIR) + "' && '" + nodeProgram() +
                          "' tests/support/" + script + " '" + glb.string() + "' > '" + out.string() +
                          "' 2>&1";
  const int status = std::system(cmd.c_str());
  const std::string text = test::slurp(out);
  EXPECT_TRUE(WIFEXITED(status)) << text;
  *exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  auto j = parseJson(text);
  EXPECT_TRUE(j.isOk()) << script << ": " << text.substr(0, 2000);
  return j ? *j : Json();
}

// A model with distinct Jacobian values (the sector leaves them 0), so the tables' columns are told apart.
HexModel sectorModel(const test::ShellSector& s) {
  HexModel m = test::makeShellSectorModel(s);
  for (HexElement& e : m.elements) {
    e.scaledJacobian = 1.0 - 1e-3 * e.id;
    e.minJacobian = e.volume / 27.0 * (1 + 1e-4 * e.id);
  }
  return m;
}

// Faces of e on its gyrus's boundary: not interior, or interior with the neighbour in another gyrus.
int boundaryFaces(const HexModel& m, const HexElement& e) {
  int n = 0;
  for (int f = 0; f < 6; ++f)
    n += e.faces[f] != FaceKind::Interior || m.elements[e.neighbours[f] - 1].gyrus != e.gyrus;
  return n;
}

// Interior faces of e whose neighbour is in another gyrus.
int interGyrusFaces(const HexModel& m, const HexElement& e) {
  int n = 0;
  for (int f = 0; f < 6; ++f)
    n += e.faces[f] == FaceKind::Interior && m.elements[e.neighbours[f] - 1].gyrus != e.gyrus;
  return n;
}

std::vector<double> numbers(const Json& a) {
  std::vector<double> v;
  for (size_t i = 0; i < a.size(); ++i) v.push_back(a[i].asNumber());
  return v;
}

// Everything the decoder reports, against the model.
void checkDecoded(const HexModel& m, const Json& d) {
  EXPECT_EQ(at(d, "root").asString(), m.hemisphere);
  const std::vector<std::string> used = [&] {
    std::vector<std::string> v;
    for (size_t i = 0; i < at(d, "extensionsUsed").size(); ++i)
      v.push_back(at(d, "extensionsUsed")[i].asString());
    return v;
  }();
  for (const char* ext : {"KHR_draco_mesh_compression", "EXT_mesh_features", "EXT_structural_metadata"})
    EXPECT_NE(std::find(used.begin(), used.end(), ext), used.end()) << ext;
  ASSERT_EQ(at(d, "extensionsRequired").size(), 1u);
  EXPECT_EQ(at(d, "extensionsRequired")[0].asString(), "KHR_draco_mesh_compression");
  EXPECT_EQ(at(d, "problems").size(), 0u);

  const Json& gyri = at(d, "gyri");
  ASSERT_EQ(gyri.size(), m.gyri.size());
  double volume = 0;
  for (size_t g = 0; g < m.gyri.size(); ++g) {
    const ModelGyrus& gyrus = m.gyri[g];
    const Json& j = gyri[g];
    EXPECT_EQ(at(j, "node").asString(), gyrus.name);
    EXPECT_EQ(at(j, "mesh").asString(), gyrus.name);
    EXPECT_TRUE(at(j, "consistent").asBool()) << gyrus.name;
    long long triangles = 0;
    double gyrusVolume = 0;
    std::set<double> elements, mes;
    std::map<std::string, double> perElement;
    for (const HexElement& e : m.elements) {
      if (e.gyrus != gyrus.id) continue;
      gyrusVolume += e.volume;
      if (boundaryFaces(m, e) == 0) continue;
      triangles += 18 * boundaryFaces(m, e);
      elements.insert(e.id);
      mes.insert(e.macroElement);
      perElement[std::to_string(e.id)] = 18.0 * boundaryFaces(m, e);
    }
    EXPECT_GT(triangles, 0);
    EXPECT_EQ(at(j, "triangles").asNumber(), triangles) << gyrus.name;
    EXPECT_EQ(numbers(at(j, "elements")), std::vector<double>(elements.begin(), elements.end()))
        << gyrus.name;
    EXPECT_EQ(numbers(at(j, "macroElements")), std::vector<double>(mes.begin(), mes.end())) << gyrus.name;
    EXPECT_EQ(numbers(at(j, "gyrusIds")), std::vector<double>{double(gyrus.id)});
    EXPECT_EQ(numbers(at(j, "lobeIds")), std::vector<double>{double(gyrus.lobe)});
    const Json& pe = at(j, "trianglesPerElement");
    ASSERT_EQ(pe.size(), perElement.size());
    for (const auto& [id, count] : perElement)
      EXPECT_EQ(at(pe, id.c_str()).asNumber(), count) << "element " << id;

    // Closed and consistently oriented: welded, every edge between exactly two triangles walking it in
    // opposite directions; a topological sphere (a gyrus of the sector is a ball of elements); outward,
    // enclosing its elements' volume (flat triangles on the 4 x 4 face nodes: within 1 %).
    const Json& surface = at(j, "surface");
    EXPECT_TRUE(at(surface, "closed").asBool()) << gyrus.name;
    EXPECT_TRUE(at(surface, "manifold").asBool()) << gyrus.name;
    EXPECT_GT(at(surface, "edges").asNumber(), 0) << gyrus.name;
    EXPECT_EQ(at(surface, "paired").asNumber(), at(surface, "edges").asNumber()) << gyrus.name;
    for (const char* k : {"open", "misoriented", "nonManifold", "unbalanced", "degenerate"})
      EXPECT_EQ(at(surface, k).asNumber(), 0) << gyrus.name << " " << k;
    EXPECT_EQ(at(surface, "euler").asNumber(), 2) << gyrus.name;
    EXPECT_NEAR(at(j, "signedVolume").asNumber(), gyrusVolume, 0.01 * gyrusVolume) << gyrus.name;
  }
  for (const HexElement& e : m.elements) volume += e.volume;

  // Property tables: the model's values, doubles bit for bit.
  const Json& tables = at(d, "tables");
  const Json& el = at(tables, "element");
  std::vector<double> id, me, vol, sj, mj;
  for (const HexElement& e : m.elements) {
    id.push_back(e.id);
    me.push_back(e.macroElement);
    vol.push_back(e.volume);
    sj.push_back(e.scaledJacobian);
    mj.push_back(e.minJacobian);
  }
  EXPECT_EQ(numbers(at(el, "id")), id);
  EXPECT_EQ(numbers(at(el, "macro_element")), me);
  EXPECT_EQ(numbers(at(el, "volume")), vol);
  EXPECT_EQ(numbers(at(el, "scaled_jacobian")), sj);
  EXPECT_EQ(numbers(at(el, "min_jacobian")), mj);
  const Json& mt = at(tables, "macro_element");
  ASSERT_EQ(at(mt, "id").size(), m.macroElements.size());
  for (size_t i = 0; i < m.macroElements.size(); ++i) {
    EXPECT_EQ(at(mt, "id")[i].asNumber(), m.macroElements[i].id);
    EXPECT_EQ(at(mt, "name")[i].asString(), m.macroElements[i].name);
    EXPECT_EQ(at(mt, "gyrus")[i].asNumber(), m.macroElements[i].gyrus);
  }
  const Json& gt = at(tables, "gyrus");
  ASSERT_EQ(at(gt, "id").size(), m.gyri.size());
  for (size_t i = 0; i < m.gyri.size(); ++i) {
    EXPECT_EQ(at(gt, "id")[i].asNumber(), m.gyri[i].id);
    EXPECT_EQ(at(gt, "name")[i].asString(), m.gyri[i].name);
    EXPECT_EQ(at(gt, "lobe")[i].asNumber(), m.gyri[i].lobe);
  }
  const Json& lt = at(tables, "lobe");
  ASSERT_EQ(at(lt, "id").size(), m.lobes.size());
  for (size_t i = 0; i < m.lobes.size(); ++i) {
    EXPECT_EQ(at(lt, "id")[i].asNumber(), m.lobes[i].id);
    EXPECT_EQ(at(lt, "name")[i].asString(), m.lobes[i].name);
  }

  // All gyri together: the faces between gyri, written once in each with opposite orientations, cancel,
  // so the triangles enclose the model's volume.
  EXPECT_NEAR(at(d, "signedVolume").asNumber(), volume, 0.01 * volume);
}

void writeValidateDecode(const HexModel& m, const std::string& name) {
  const fs::path dir = test::scratchDir("model_glb");
  const fs::path glb = dir / (name + ".glb");
  io::ModelGlbStats stats;
  Status st = io::writeModelGlb(glb.string(), m, {}, &stats);
  ASSERT_TRUE(st.isOk()) << st.message();
  ASSERT_TRUE(fs::exists(glb));
  EXPECT_EQ(stats.bytes, fs::file_size(glb));
  size_t faces = 0, between = 0;
  for (const HexElement& e : m.elements) {
    faces += boundaryFaces(m, e);
    between += interGyrusFaces(m, e);
  }
  EXPECT_GT(between, 0u);  // the test has gyri that meet
  EXPECT_EQ(stats.boundaryFaces, faces);
  EXPECT_EQ(stats.interGyrusFaces, between);
  EXPECT_EQ(stats.triangles, 18 * faces);
  EXPECT_LE(stats.maxPositionErrorMm, stats.positionBoundMm);
  std::printf(
      "model glb %s: %zu elements, %zu boundary faces (%zu between gyri), %zu triangles, %zu bytes (%.2f per "
      "triangle), max position error %.3g mm (bound %.3g)\n",
      name.c_str(), m.elements.size(), faces, between, stats.triangles, stats.bytes,
      double(stats.bytes) / double(stats.triangles), stats.maxPositionErrorMm, stats.positionBoundMm);

  int code = -1;
  const Json verdict = runNodeScript("validate_gltf.mjs", glb, &code);
  EXPECT_EQ(at(verdict, "errors").asNumber(), 0);
  EXPECT_EQ(at(verdict, "warnings").asNumber(), 0);
  EXPECT_EQ(code, 0);
  std::printf("gltf-validator: %zu infos, %zu hints\n", size_t(at(verdict, "infos").asNumber()),
              size_t(at(verdict, "hints").asNumber()));

  const Json decoded = runNodeScript("decode_model_glb.mjs", glb, &code);
  EXPECT_EQ(code, 0);
  checkDecoded(m, decoded);
}

TEST(ModelGlb, ShellSectorPassesTheValidatorAndDecodesIndependently) {
  const HexModel m = sectorModel(test::ShellSector{});
  ASSERT_EQ(m.elements.size(), 24u);
  // 2 gyri (ME columns) of 2 x 2 MEs of 2 x 3 x 1 elements: 68 white, pial and border faces, and the 6
  // faces where the gyri meet, once in each: 80 faces, 1440 triangles.
  io::ModelGlbStats stats;
  ASSERT_TRUE(io::encodeModelGlb(m, {}, &stats).isOk());
  EXPECT_EQ(stats.boundaryFaces, 80u);
  EXPECT_EQ(stats.interGyrusFaces, 12u);
  EXPECT_EQ(stats.triangles, 1440u);
  writeValidateDecode(m, "sector");
}

// More than 256 elements: the element feature IDs as UNSIGNED_SHORT, two layers (faces between
// them interior), gyri whose ids are not their rows.
TEST(ModelGlb, LargerSectorWithSixteenBitFeatureIds) {
  test::ShellSector s;
  s.meU = 3;
  s.meV = 3;
  s.eu = 3;
  s.ev = 4;
  s.ew = 3;
  HexModel m = sectorModel(s);
  ASSERT_GT(m.elements.size(), 256u);
  // Gyrus ids as anatomy keys (not 1..G), lobes 7 and 9.
  std::map<int, int> gyrusId = {{1, 1012}, {2, 1030}, {3, 1005}};
  for (ModelLobe& l : m.lobes) l.id = l.id == 1 ? 7 : 9;
  for (ModelGyrus& g : m.gyri) {
    g.id = gyrusId[g.id];
    g.lobe = g.lobe == 1 ? 7 : 9;
  }
  for (ModelMacroElement& me : m.macroElements) {
    me.gyrus = gyrusId[me.gyrus];
    me.lobe = me.lobe == 1 ? 7 : 9;
  }
  for (HexElement& e : m.elements) {
    e.gyrus = gyrusId[e.gyrus];
    e.lobe = e.lobe == 1 ? 7 : 9;
  }
  writeValidateDecode(m, "sector_large");
}

// More than 2^16 elements: the element feature IDs as FLOAT32 (exact integers), 16 layers so that
// most faces are interior and the file stays small.
TEST(ModelGlb, ManyElementsWithFloatFeatureIds) {
  test::ShellSector s;
  s.eu = 33;
  s.ev = 33;
  s.ew = 16;
  const HexModel m = test::makeShellSectorModel(s);
  ASSERT_GT(m.elements.size(), 65536u);
  writeValidateDecode(m, "sector_many");
}

TEST(ModelGlb, InconsistentModelFailsAndLeavesNothing) {
  const fs::path dir = test::scratchDir("model_glb");
  const fs::path glb = dir / "bad.glb";
  HexModel m = sectorModel(test::ShellSector{});
  m.elements[5].nodes[17] = static_cast<int>(m.nodes.size());
  Status st = io::writeModelGlb(glb.string(), m);
  EXPECT_FALSE(st.isOk());
  EXPECT_EQ(st.message().rfind(glb.string(), 0), 0u) << st.message();
  EXPECT_NE(st.message().find("element 6"), std::string::npos) << st.message();
  EXPECT_FALSE(fs::exists(glb));

  // An interior face whose neighbour does not list the element back (the neighbour's face made a border).
  HexModel oneSided = sectorModel(test::ShellSector{});
  for (int f = 0; f < 6; ++f)
    if (oneSided.elements[3].faces[f] == FaceKind::Interior) {
      HexElement& n = oneSided.elements[oneSided.elements[3].neighbours[f] - 1];
      for (int g = 0; g < 6; ++g)
        if (n.neighbours[g] == 4) {
          n.neighbours[g] = 0;
          n.faces[g] = FaceKind::Border;
        }
      break;
    }
  st = io::writeModelGlb(glb.string(), oneSided);
  EXPECT_FALSE(st.isOk());
  EXPECT_NE(st.message().find("does not list it"), std::string::npos) << st.message();

  // A face inside a gyrus marked as border: written on one side only, the gyrus's faces do not close.
  HexModel open = sectorModel(test::ShellSector{});
  for (int f = 0; f < 6; ++f) {
    const HexElement& e = open.elements[0];
    if (e.faces[f] == FaceKind::Interior && open.elements[e.neighbours[f] - 1].gyrus == e.gyrus) {
      open.elements[0].faces[f] = FaceKind::Border;
      break;
    }
  }
  st = io::writeModelGlb(glb.string(), open);
  EXPECT_FALSE(st.isOk());
  EXPECT_NE(st.message().find("Gyrus_1): its boundary faces do not close"), std::string::npos)
      << st.message();

  HexModel unknownGyrus = sectorModel(test::ShellSector{});
  unknownGyrus.elements[0].gyrus = 99;
  EXPECT_FALSE(io::writeModelGlb(glb.string(), unknownGyrus).isOk());
  HexModel empty;
  EXPECT_FALSE(io::writeModelGlb(glb.string(), empty).isOk());
  EXPECT_FALSE(fs::exists(glb));
  for (const fs::directory_entry& f : fs::directory_iterator(dir))
    ADD_FAILURE() << "left behind: " << f.path();
}

}  // namespace
}  // namespace bf
