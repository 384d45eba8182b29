// Surface .glb (native/io/gltf_writer.h, docs/formats.md "Surface glb"): the
// file is taken apart here by hand (GLB container, JSON through the core's
// parser) and its Draco buffer decoded with libdraco's decoder, then compared
// with the input mesh and features within the stated quantization bounds
// (region type and id exactly).  The Khronos validator (npm gltf-validator)
// must report no error and no warning on what `brainforest curvature` writes,
// and failures must leave nothing behind.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <set>

#include "cli_runner.h"
#include "core/json.h"
#include "draco/compression/decode.h"
#include "feature_meshes.h"
#include "features/surface_features.h"
#include "io/file_io.h"
#include "io/gifti_io.h"
#include "io/gltf_writer.h"
#include "io/mesh_writers.h"
#include "io/nifti_io.h"
#include "volume/volume.h"

namespace bf {
namespace {

namespace fs = std::filesystem;

const char* kScalars[] = {"_SHAPE_INDEX", "_CURVEDNESS", "_MEAN",  "_GAUSS",       "_K1",
                          "_K2",          "_E_MAX",      "_E_MIN", "_REGION_TYPE", "_REGION_ID"};

struct Glb {
  Json json;
  std::string bin;
};

uint32_t u32(const std::string& b, size_t at) {
  uint32_t v;
  std::memcpy(&v, b.data() + at, 4);
  return v;
}

// GLB 2.0 container: 12-byte header, JSON chunk, BIN chunk (glTF 2.0 spec, "Binary glTF Layout").
Glb parseGlb(const std::string& b) {
  Glb g;
  EXPECT_GE(b.size(), 28u);
  EXPECT_EQ(b.compare(0, 4, "glTF"), 0);
  EXPECT_EQ(u32(b, 4), 2u);
  EXPECT_EQ(u32(b, 8), b.size());
  const uint32_t jsonLength = u32(b, 12);
  EXPECT_EQ(u32(b, 16), 0x4E4F534Au);
  EXPECT_EQ(jsonLength % 4, 0u);
  auto parsed = parseJson(b.substr(20, jsonLength));
  EXPECT_TRUE(parsed.isOk()) << parsed.message();
  if (parsed) g.json = *parsed;
  const size_t binAt = 20 + jsonLength;
  EXPECT_GE(b.size(), binAt + 8);
  EXPECT_EQ(u32(b, binAt + 4), 0x004E4942u);
  const uint32_t binLength = u32(b, binAt);
  EXPECT_EQ(binLength % 4, 0u);
  EXPECT_EQ(binAt + 8 + binLength, b.size());
  g.bin = b.substr(binAt + 8, binLength);
  return g;
}

const Json& at(const Json& j, const char* key) {
  static const Json null;
  const Json* f = j.find(key);
  EXPECT_NE(f, nullptr) << "missing key " << key;
  return f ? *f : null;
}

// A test surface with its features, and region ids / types replaced by random
// ones over many regions, so that exactness is tested beyond the few regions
// of a sphere.
struct Fixture {
  test::TestSurface surface;
  SurfaceFeatures features;
};

Fixture sphereFixture(int n, int regions) {
  Fixture f;
  f.surface = test::sphereSurface(50.0, n, 0.4, 7);
  auto features = surfaceFeatures(f.surface.mesh);
  EXPECT_TRUE(features.isOk()) << features.message();
  f.features = *features;
  if (regions > 0) {
    std::mt19937 rng(11);
    TopologicalRegions& r = f.features.regions;
    r.regionType.assign(regions, 0);
    r.regionVertexCount.assign(regions, 0);
    r.regionArea.assign(regions, 1.0);
    for (int i = 0; i < regions; ++i) r.regionType[i] = static_cast<std::uint8_t>(rng() % 4);
    for (size_t v = 0; v < r.vertexRegion.size(); ++v) {
      r.vertexRegion[v] = static_cast<int>(rng() % regions);
      r.vertexType[v] = r.regionType[r.vertexRegion[v]];
      ++r.regionVertexCount[r.vertexRegion[v]];
    }
    r.vertexRegion[0] = regions - 1;  // the largest id occurs
  }
  return f;
}

std::vector<double> scalarValues(const SurfaceFeatures& f, const std::string& name) {
  if (name == "_SHAPE_INDEX") return f.metrics.shapeIndex;
  if (name == "_CURVEDNESS") return f.metrics.curvedness;
  if (name == "_MEAN") return f.metrics.mean;
  if (name == "_GAUSS") return f.metrics.gauss;
  if (name == "_K1") return f.curvatures.k1;
  if (name == "_K2") return f.curvatures.k2;
  if (name == "_E_MAX") return f.extremality.eMax;
  if (name == "_E_MIN") return f.extremality.eMin;
  if (name == "_REGION_TYPE") return {f.regions.vertexType.begin(), f.regions.vertexType.end()};
  return {f.regions.vertexRegion.begin(), f.regions.vertexRegion.end()};
}

// Decoded point -> input vertex, by position (the vertices are ~mm apart, the
// quantization error is ~um): a hash grid of 0.25 mm cells.
std::vector<int> matchPoints(const std::vector<Eigen::Vector3d>& decoded,
                             const std::vector<Eigen::Vector3d>& input, double tolerance) {
  const double cell = 0.25;
  auto key = [&](const Eigen::Vector3d& p) {
    return std::array<long, 3>{std::lround(std::floor(p.x() / cell)), std::lround(std::floor(p.y() / cell)),
                               std::lround(std::floor(p.z() / cell))};
  };
  std::map<std::array<long, 3>, std::vector<int>> grid;
  for (size_t v = 0; v < input.size(); ++v) grid[key(input[v])].push_back(static_cast<int>(v));
  std::vector<int> match(decoded.size(), -1);
  for (size_t i = 0; i < decoded.size(); ++i) {
    const auto k = key(decoded[i]);
    for (long dx = -1; dx <= 1; ++dx)
      for (long dy = -1; dy <= 1; ++dy)
        for (long dz = -1; dz <= 1; ++dz) {
          auto it = grid.find({k[0] + dx, k[1] + dy, k[2] + dz});
          if (it == grid.end()) continue;
          for (int v : it->second)
            if ((input[v] - decoded[i]).cwiseAbs().maxCoeff() <= tolerance) match[i] = v;
        }
  }
  return match;
}

TEST(GltfWriter, SphereRoundTripsThroughTheDracoDecoderWithinTheStatedBounds) {
  const int kRegions = 1000;
  Fixture fx = sphereFixture(41, kRegions);
  const TriangleMesh& mesh = fx.surface.mesh;
  const size_t n = mesh.vertices.size();
  ASSERT_GT(n, 10000u);
  io::GlbStats stats;
  auto bytes =
      io::encodeSurfaceGlb({io::glbSurfaceOf("pial", mesh, fx.features, NeighbourhoodOptions{})}, {}, &stats);
  ASSERT_TRUE(bytes.isOk()) << bytes.message();
  EXPECT_EQ(stats.bytes, bytes->size());
  std::printf(
      "glb: %zu vertices, %zu triangles: %zu bytes; max position error %.3g mm (bound %.3g), normal %.3g "
      "rad, "
      "metric %.3g of range\n",
      n, mesh.triangles.size(), bytes->size(), stats.maxPositionErrorMm, stats.positionBoundMm,
      stats.maxNormalErrorRad, stats.maxMetricRelativeError);

  Glb g = parseGlb(*bytes);
  const Json& j = g.json;
  EXPECT_EQ(at(at(j, "asset"), "generator").asString(), "BrainForest");
  EXPECT_EQ(at(at(j, "asset"), "version").asString(), "2.0");
  for (const char* list : {"extensionsUsed", "extensionsRequired"}) {
    ASSERT_EQ(at(j, list).size(), 1u);
    EXPECT_EQ(at(j, list)[0].asString(), "KHR_draco_mesh_compression");
  }
  ASSERT_EQ(at(j, "nodes").size(), 1u);
  ASSERT_EQ(at(j, "meshes").size(), 1u);
  EXPECT_EQ(at(at(j, "nodes")[0], "name").asString(), "pial");
  EXPECT_EQ(at(at(j, "nodes")[0], "mesh").asNumber(), 0);
  const Json& m = at(j, "meshes")[0];
  EXPECT_EQ(at(m, "name").asString(), "pial");
  ASSERT_EQ(at(m, "primitives").size(), 1u);
  const Json& prim = at(m, "primitives")[0];
  EXPECT_EQ(at(prim, "mode").asNumber(), 4);  // TRIANGLES
  const Json& attributes = at(prim, "attributes");
  const Json& accessors = at(j, "accessors");
  std::set<std::string> names;
  for (const auto& [name, index] : attributes.asObject()) {
    names.insert(name);
    const Json& a = accessors[static_cast<size_t>(index.asNumber())];
    EXPECT_EQ(at(a, "componentType").asNumber(), 5126) << name;  // FLOAT
    EXPECT_EQ(at(a, "count").asNumber(), static_cast<double>(n)) << name;
    EXPECT_EQ(a.find("bufferView"), nullptr) << name;
    EXPECT_EQ(at(a, "type").asString(), name == "POSITION" || name == "NORMAL" ? "VEC3" : "SCALAR") << name;
  }
  std::set<std::string> want = {"POSITION", "NORMAL"};
  for (const char* s : kScalars) want.insert(s);
  EXPECT_EQ(names, want);
  const Json& draco = at(at(prim, "extensions"), "KHR_draco_mesh_compression");
  EXPECT_EQ(at(draco, "attributes").size(), want.size());
  const Json& view = at(j, "bufferViews")[static_cast<size_t>(at(draco, "bufferView").asNumber())];
  const size_t offset =
      view.find("byteOffset") ? static_cast<size_t>(view.find("byteOffset")->asNumber()) : 0;
  const size_t length = static_cast<size_t>(at(view, "byteLength").asNumber());
  ASSERT_LE(offset + length, g.bin.size());

  // Decode with libdraco's decoder.
  draco::DecoderBuffer in;
  in.Init(g.bin.data() + offset, length);
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&in);
  ASSERT_TRUE(decoded.ok()) << decoded.status().error_msg_string();
  const draco::Mesh& d = *decoded.value();
  ASSERT_EQ(d.num_points(), n);
  ASSERT_EQ(d.num_faces(), mesh.triangles.size());
  auto attribute = [&](const char* name) {
    const draco::PointAttribute* a =
        d.GetAttributeByUniqueId(static_cast<uint32_t>(at(at(draco, "attributes"), name).asNumber()));
    EXPECT_NE(a, nullptr) << name;
    return a;
  };

  // Positions: Draco quantizes the bounding cube (side = the largest extent) on 2^16 - 1 steps.
  Eigen::Vector3d lo = mesh.vertices[0], hi = mesh.vertices[0];
  for (const auto& p : mesh.vertices) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const double bound = 0.5 * (hi - lo).maxCoeff() / 65535.0 + 1e-6 * hi.cwiseAbs().maxCoeff();
  std::vector<Eigen::Vector3d> points(n);
  const draco::PointAttribute* pos = attribute("POSITION");
  ASSERT_NE(pos, nullptr);
  for (uint32_t i = 0; i < n; ++i) {
    float p[3];
    pos->GetMappedValue(draco::PointIndex(i), p);
    points[i] = Eigen::Vector3d(p[0], p[1], p[2]);
  }
  const std::vector<int> match = matchPoints(points, mesh.vertices, bound);
  std::vector<int> seen(n, 0);
  double maxError = 0;
  for (uint32_t i = 0; i < n; ++i) {
    ASSERT_GE(match[i], 0) << "decoded point " << i << " is not within " << bound << " mm of an input vertex";
    ++seen[match[i]];
    maxError = std::max(maxError, (points[i] - mesh.vertices[match[i]]).cwiseAbs().maxCoeff());
  }
  for (size_t v = 0; v < n; ++v) ASSERT_EQ(seen[v], 1) << "input vertex " << v;
  EXPECT_LE(maxError, bound);
  EXPECT_LT(maxError, 1e-3);  // 100 mm sphere, 16 bits: 0.76 um
  // Accessor min / max: those of the decoded positions.
  const Json& pa = accessors[static_cast<size_t>(at(attributes, "POSITION").asNumber())];
  for (int c = 0; c < 3; ++c) {
    double dl = std::numeric_limits<double>::infinity(), dh = -dl;
    for (const auto& p : points) dl = std::min(dl, p[c]), dh = std::max(dh, p[c]);
    EXPECT_EQ(at(pa, "min")[c].asNumber(), dl);
    EXPECT_EQ(at(pa, "max")[c].asNumber(), dh);
  }

  // Triangles: the same set, orientation kept.
  auto canonical = [](std::array<int, 3> t) {
    std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    return t;
  };
  std::vector<std::array<int, 3>> a, b;
  for (const auto& t : mesh.triangles) a.push_back(canonical(t));
  for (uint32_t t = 0; t < d.num_faces(); ++t) {
    const auto& f = d.face(draco::FaceIndex(t));
    b.push_back(canonical({match[f[0].value()], match[f[1].value()], match[f[2].value()]}));
  }
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  EXPECT_EQ(a, b);

  // Normals: unit, outward, within the octahedral quantization (12 bits: ~1.5e-3 rad).
  const draco::PointAttribute* nor = attribute("NORMAL");
  ASSERT_NE(nor, nullptr);
  double maxAngle = 0;
  for (uint32_t i = 0; i < n; ++i) {
    float q[3];
    nor->GetMappedValue(draco::PointIndex(i), q);
    const Eigen::Vector3d w(q[0], q[1], q[2]);
    const double* e = fx.features.curvatures.normal.data() + 3 * match[i];
    const Eigen::Vector3d u(e[0], e[1], e[2]);
    EXPECT_NEAR(w.norm(), 1.0, 1e-6);
    EXPECT_GT(w.dot(mesh.vertices[match[i]]), 0);  // outward on a sphere about the origin
    maxAngle = std::max(maxAngle, std::acos(std::min(1.0, u.dot(w) / w.norm())));
  }
  EXPECT_LT(maxAngle, 2e-3);

  // Scalars: metrics within half a step of 16 bits over their range; region type and id exact.
  const Json& ranges = at(at(m, "extras"), "metric_ranges");
  for (const char* name : kScalars) {
    const std::vector<double> values = scalarValues(fx.features, name);
    const draco::PointAttribute* s = attribute(name);
    ASSERT_NE(s, nullptr);
    const double vlo = *std::min_element(values.begin(), values.end());
    const double vhi = *std::max_element(values.begin(), values.end());
    EXPECT_EQ(at(ranges, name)[0].asNumber(), vlo) << name;
    EXPECT_EQ(at(ranges, name)[1].asNumber(), vhi) << name;
    const bool exact = std::string(name) == "_REGION_TYPE" || std::string(name) == "_REGION_ID";
    const double step = (vhi - vlo) / 65535.0;
    double worst = 0;
    for (uint32_t i = 0; i < n; ++i) {
      float x;
      s->GetMappedValue(draco::PointIndex(i), &x);
      const double err = std::abs(x - values[match[i]]);
      worst = std::max(worst, err);
      if (exact) ASSERT_EQ(x, values[match[i]]) << name << " at input vertex " << match[i];
    }
    if (!exact)
      EXPECT_LE(worst, 0.5 * step * (1 + 1e-3) + 1.2e-7 * std::max(std::abs(vlo), std::abs(vhi))) << name;
  }
  EXPECT_EQ(at(ranges, "_REGION_ID")[1].asNumber(), kRegions - 1);

  // Extras.
  const Json& extras = at(m, "extras");
  EXPECT_EQ(at(extras, "surface").asString(), "pial");
  EXPECT_EQ(at(extras, "rings").asNumber(), 2);
  EXPECT_EQ(at(extras, "flatness").asNumber(), fx.features.regions.flatness);
  ASSERT_EQ(at(extras, "regions").size(), static_cast<size_t>(kRegions));
  for (int i = 0; i < kRegions; ++i) {
    const Json& r = at(extras, "regions")[i];
    EXPECT_EQ(at(r, "id").asNumber(), i);
    EXPECT_EQ(at(r, "type").asString(),
              regionTypeName(static_cast<RegionType>(fx.features.regions.regionType[i])));
    EXPECT_EQ(at(r, "vertices").asNumber(), fx.features.regions.regionVertexCount[i]);
    EXPECT_EQ(at(r, "area_mm2").asNumber(), fx.features.regions.regionArea[i]);
  }
  EXPECT_TRUE(at(extras, "crest_points").isArray());
  EXPECT_TRUE(at(extras, "valley_points").isArray());
}

// Crest and valley points are glb vertex indices: decoded there, they sit at
// the input's extremal vertices.  An ellipsoid has crests along its extremal
// ellipses.
TEST(GltfWriter, ExtremalPointsIndexTheDecodedVertices) {
  test::TestSurface s = test::ellipsoidSurface(40, 20, 10, 40, 0.3, 5);
  auto f = surfaceFeatures(s.mesh);
  ASSERT_TRUE(f.isOk()) << f.message();
  std::multiset<std::array<double, 3>> crests, valleys;
  for (size_t i = 0; i < f->extremalPoints.vertex.size(); ++i) {
    const Eigen::Vector3d& p = s.mesh.vertices[f->extremalPoints.vertex[i]];
    (f->extremalPoints.kind[i] == static_cast<std::uint8_t>(ExtremalKind::kCrest) ? crests : valleys)
        .insert({p.x(), p.y(), p.z()});
  }
  ASSERT_GT(crests.size(), 10u);
  auto bytes = io::encodeSurfaceGlb({io::glbSurfaceOf("ellipsoid", s.mesh, *f, NeighbourhoodOptions{})});
  ASSERT_TRUE(bytes.isOk()) << bytes.message();
  Glb g = parseGlb(*bytes);
  const Json& prim = at(at(g.json, "meshes")[0], "primitives")[0];
  const Json& draco = at(at(prim, "extensions"), "KHR_draco_mesh_compression");
  const Json& view = at(g.json, "bufferViews")[static_cast<size_t>(at(draco, "bufferView").asNumber())];
  const size_t offset =
      view.find("byteOffset") ? static_cast<size_t>(view.find("byteOffset")->asNumber()) : 0;
  draco::DecoderBuffer in;
  in.Init(g.bin.data() + offset, static_cast<size_t>(at(view, "byteLength").asNumber()));
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&in);
  ASSERT_TRUE(decoded.ok());
  const draco::PointAttribute* pos = decoded.value()->GetAttributeByUniqueId(
      static_cast<uint32_t>(at(at(draco, "attributes"), "POSITION").asNumber()));
  ASSERT_NE(pos, nullptr);
  const Json& extras = at(at(g.json, "meshes")[0], "extras");
  for (const char* kind : {"crest_points", "valley_points"}) {
    const auto& want = std::string(kind) == "crest_points" ? crests : valleys;
    ASSERT_EQ(at(extras, kind).size(), want.size()) << kind;
    for (const Json& index : at(extras, kind).asArray()) {
      const double k = index.asNumber();
      ASSERT_EQ(k, std::floor(k));
      ASSERT_GE(k, 0);
      ASSERT_LT(k, decoded.value()->num_points());
      float p[3];
      pos->GetMappedValue(draco::PointIndex(static_cast<uint32_t>(k)), p);
      bool found = false;
      for (const auto& w : want)
        found = found || (std::abs(w[0] - p[0]) < 1e-3 && std::abs(w[1] - p[1]) < 1e-3 &&
                          std::abs(w[2] - p[2]) < 1e-3);
      EXPECT_TRUE(found) << kind << " vertex " << k << " decodes to no input extremal vertex";
    }
  }
}

// A vertex shared by two tetrahedra is not manifold: Draco's edgebreaker would
// split it, so the writer falls back to sequential coding in the input order.
TEST(GltfWriter, NonManifoldVertexKeepsTheInputOrder) {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {-1, 0, 0}, {0, -1, 0}, {0, 0, -1}};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}, {0, 5, 4}, {0, 4, 6}, {0, 6, 5}, {4, 5, 6}};
  auto f = surfaceFeatures(m);
  ASSERT_TRUE(f.isOk()) << f.message();
  auto bytes = io::encodeSurfaceGlb({io::glbSurfaceOf("bowtie", m, *f, NeighbourhoodOptions{})});
  ASSERT_TRUE(bytes.isOk()) << bytes.message();
  Glb g = parseGlb(*bytes);
  const Json& extras = at(at(g.json, "meshes")[0], "extras");
  EXPECT_EQ(at(extras, "draco_method").asString(), "sequential");
  const Json& prim = at(at(g.json, "meshes")[0], "primitives")[0];
  const Json& draco = at(at(prim, "extensions"), "KHR_draco_mesh_compression");
  draco::DecoderBuffer in;
  in.Init(g.bin.data(), g.bin.size());
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&in);
  ASSERT_TRUE(decoded.ok());
  ASSERT_EQ(decoded.value()->num_points(), m.vertices.size());
  const draco::PointAttribute* pos = decoded.value()->GetAttributeByUniqueId(
      static_cast<uint32_t>(at(at(draco, "attributes"), "POSITION").asNumber()));
  for (uint32_t i = 0; i < m.vertices.size(); ++i) {
    float p[3];
    pos->GetMappedValue(draco::PointIndex(i), p);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(p[c], m.vertices[i][c], 1e-4) << i;
  }
}

TEST(GltfWriter, InconsistentInputIsRejectedWithAMessage) {
  Fixture fx = sphereFixture(8, 0);
  io::GlbSurface s = io::glbSurfaceOf("pial", fx.surface.mesh, fx.features, NeighbourhoodOptions{});
  std::vector<double> shortNormals(fx.features.curvatures.normal.begin(),
                                   fx.features.curvatures.normal.end() - 3);
  io::GlbSurface bad = s;
  bad.normals = &shortNormals;
  auto r = io::encodeSurfaceGlb({bad});
  ASSERT_FALSE(r.isOk());
  EXPECT_NE(r.message().find("surface \"pial\": normals have"), std::string::npos) << r.message();
  EXPECT_FALSE(io::encodeSurfaceGlb({}).isOk());
  auto twice = io::encodeSurfaceGlb({s, s});
  ASSERT_FALSE(twice.isOk());
  EXPECT_NE(twice.message().find("given twice"), std::string::npos) << twice.message();
  // Two surfaces in one file: two nodes, two meshes.
  io::GlbSurface other = s;
  other.name = "white";
  auto two = io::encodeSurfaceGlb({s, other});
  ASSERT_TRUE(two.isOk()) << two.message();
  Glb g = parseGlb(*two);
  EXPECT_EQ(at(g.json, "nodes").size(), 2u);
  EXPECT_EQ(at(at(g.json, "meshes")[1], "name").asString(), "white");
}

std::string nodeProgram() { return fs::exists("/usr/bin/node") ? "/usr/bin/node" : "node"; }

// Runs tests/support/validate_gltf.mjs on `glb`; its JSON verdict.
Json validatorVerdict(const fs::path& glb, const fs::path& dir) {
  const fs::path reportPath = dir / (glb.filename().string() + ".validation.json");
  const std::string cmd = "cd '" + std::string(BF_SOURCE_DIR) + "' && '" + nodeProgram() +
                          "' tests/support/validate_gltf.mjs '" + glb.string() + "' > '" +
                          reportPath.string() + "' 2>&1";
  const int status = std::system(cmd.c_str());
  const std::string report = test::slurp(reportPath);
  std::printf("gltf-validator: %s", report.c_str());
  EXPECT_TRUE(WIFEXITED(status)) << report;
  auto verdict = parseJson(report);
  EXPECT_TRUE(verdict.isOk()) << report;
  if (!verdict) return Json();
  EXPECT_EQ(at(*verdict, "errors").asNumber(), 0) << report;
  EXPECT_EQ(at(*verdict, "warnings").asNumber(), 0) << report;
  EXPECT_EQ(WEXITSTATUS(status), 0) << report;
  return *verdict;
}

TEST(GltfWriterCli, CurvatureGlbPassesTheKhronosValidator) {
  const fs::path dir = test::scratchDir("gltf_validator");
  test::TestSurface s = test::torusSurface(30, 10, 60, 24);
  ASSERT_TRUE(io::writeSurfaceByExtension((dir / "torus.ply").string(), s.mesh).isOk());
  const fs::path glb = dir / "torus.glb";
  test::CliRun r = test::runCli(
      "curvature --quiet --mesh '" + (dir / "torus.ply").string() + "' --out '" + glb.string() + "'", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_TRUE(fs::exists(glb));
  auto summary = parseJson(r.out);
  ASSERT_TRUE(summary.isOk()) << r.out;
  auto text = io::readTextFile(glb.string());
  ASSERT_TRUE(text.isOk());
  Glb g = parseGlb(*text);
  EXPECT_EQ(at(at(g.json, "nodes")[0], "name").asString(), "torus");  // the input's stem
  const Json& extras = at(at(g.json, "meshes")[0], "extras");
  EXPECT_EQ(at(extras, "regions").size(), at(at(*summary, "regions"), "protrusion").asNumber() +
                                              at(at(*summary, "regions"), "depression").asNumber() +
                                              at(at(*summary, "regions"), "saddle").asNumber() +
                                              at(at(*summary, "regions"), "plain").asNumber());
  EXPECT_EQ(at(extras, "crest_points").size(), at(*summary, "crest_points").asNumber());

  validatorVerdict(glb, dir);
}

// The decoded vertices of mesh 0's Draco buffer, and its scalar attribute `semantic` (null if absent).
struct DecodedGlb {
  std::unique_ptr<draco::Mesh> mesh;
  std::vector<Eigen::Vector3d> positions;
  const draco::PointAttribute* attribute(const Json& json, const char* semantic) const {
    const Json& prim = at(at(json, "meshes")[0], "primitives")[0];
    const Json* id =
        at(at(at(prim, "extensions"), "KHR_draco_mesh_compression"), "attributes").find(semantic);
    return id ? mesh->GetAttributeByUniqueId(static_cast<uint32_t>(id->asNumber())) : nullptr;
  }
};

DecodedGlb decodeFirstMesh(const Glb& g) {
  DecodedGlb d;
  const Json& prim = at(at(g.json, "meshes")[0], "primitives")[0];
  const Json& draco = at(at(prim, "extensions"), "KHR_draco_mesh_compression");
  const Json& view = at(g.json, "bufferViews")[static_cast<size_t>(at(draco, "bufferView").asNumber())];
  const size_t offset =
      view.find("byteOffset") ? static_cast<size_t>(view.find("byteOffset")->asNumber()) : 0;
  draco::DecoderBuffer in;
  in.Init(g.bin.data() + offset, static_cast<size_t>(at(view, "byteLength").asNumber()));
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&in);
  EXPECT_TRUE(decoded.ok());
  if (!decoded.ok()) return d;
  d.mesh = std::move(decoded).value();
  const draco::PointAttribute* pos = d.attribute(g.json, "POSITION");
  EXPECT_NE(pos, nullptr);
  for (uint32_t i = 0; pos && i < d.mesh->num_points(); ++i) {
    float p[3];
    pos->GetMappedValue(draco::PointIndex(i), p);
    d.positions.emplace_back(p[0], p[1], p[2]);
  }
  return d;
}

// Gyrus ids on a sphere: 0 (non-neocortex) on a cap, elsewhere 1..45 by longitude, plus a few random ones so
// that neighbouring vertices differ.
std::vector<int> sphereGyri(const TriangleMesh& m) {
  std::vector<int> ids(m.vertices.size());
  std::mt19937 rng(5);
  for (size_t v = 0; v < ids.size(); ++v) {
    const Eigen::Vector3d& p = m.vertices[v];
    const double lon = std::atan2(p.y(), p.x()) + 3.14159265358979323846;
    ids[v] = p.z() > 0.8 * p.norm() ? 0 : 1 + static_cast<int>(lon / (2 * 3.14159265358979323846) * 45) % 45;
    if (rng() % 10 == 0) ids[v] = static_cast<int>(rng() % 46);
  }
  ids[1] = 45;
  return ids;
}

// _GYRUS_ID decodes to the input's ids in the decoded vertex order; extras.gyri says it is there.
TEST(GltfWriter, GyrusIdsDecodeExactlyInTheDecodedVertexOrder) {
  const test::TestSurface torus = test::torusSurface(30, 10, 60, 24);  // closed, manifold: edgebreaker
  const TriangleMesh& mesh = torus.mesh;
  auto features = surfaceFeatures(mesh);
  ASSERT_TRUE(features.isOk()) << features.message();
  const std::vector<int> ids = sphereGyri(mesh);
  io::GlbSurface s = io::glbSurfaceOf("white", mesh, *features, NeighbourhoodOptions{});
  const auto without = io::encodeSurfaceGlb({s});
  ASSERT_TRUE(without.isOk()) << without.message();
  EXPECT_EQ(at(at(parseGlb(*without).json, "meshes")[0], "extras").find("gyri"), nullptr);
  s.gyrusIds = &ids;
  auto bytes = io::encodeSurfaceGlb({s});
  ASSERT_TRUE(bytes.isOk()) << bytes.message();
  Glb g = parseGlb(*bytes);
  const Json& extras = at(at(g.json, "meshes")[0], "extras");
  ASSERT_NE(extras.find("gyri"), nullptr);
  EXPECT_TRUE(extras.find("gyri")->asBool());
  EXPECT_EQ(at(at(extras, "metric_ranges"), "_GYRUS_ID")[1].asNumber(), 45);
  EXPECT_EQ(at(at(extras, "quantization_bits"), "_GYRUS_ID").asNumber(), 6);  // 2^6 - 1 >= 45
  const Json& prim = at(at(g.json, "meshes")[0], "primitives")[0];
  const Json& accessor =
      at(g.json, "accessors")[static_cast<size_t>(at(at(prim, "attributes"), "_GYRUS_ID").asNumber())];
  EXPECT_EQ(at(accessor, "type").asString(), "SCALAR");
  EXPECT_EQ(at(accessor, "componentType").asNumber(), 5126);
  EXPECT_EQ(at(accessor, "count").asNumber(), static_cast<double>(mesh.vertices.size()));

  DecodedGlb d = decodeFirstMesh(g);
  ASSERT_EQ(d.positions.size(), mesh.vertices.size());
  const std::vector<int> match = matchPoints(d.positions, mesh.vertices, 1e-3);
  const draco::PointAttribute* gyrus = d.attribute(g.json, "_GYRUS_ID");
  ASSERT_NE(gyrus, nullptr);
  std::map<int, int> counts;
  size_t moved = 0;
  for (uint32_t i = 0; i < d.positions.size(); ++i) {
    ASSERT_GE(match[i], 0) << "decoded vertex " << i << " matches no input vertex";
    float x;
    gyrus->GetMappedValue(draco::PointIndex(i), &x);
    ASSERT_EQ(x, static_cast<float>(ids[match[i]]))
        << "decoded vertex " << i << " = input vertex " << match[i];
    ++counts[static_cast<int>(x)];
    moved += match[i] != static_cast<int>(i);
  }
  std::printf("_GYRUS_ID: %s, %zu of %zu vertices renumbered\n",
              at(extras, "draco_method").asString().c_str(), moved, d.positions.size());
  EXPECT_EQ(counts.size(), 46u);

  // Out of range or of the wrong size: rejected, naming the surface.
  std::vector<int> negative = ids;
  negative[7] = -1;
  s.gyrusIds = &negative;
  auto r = io::encodeSurfaceGlb({s});
  ASSERT_FALSE(r.isOk());
  EXPECT_NE(r.message().find("surface \"white\": gyrus id of vertex 7"), std::string::npos) << r.message();
  std::vector<int> shortIds(ids.begin(), ids.end() - 1);
  s.gyrusIds = &shortIds;
  r = io::encodeSurfaceGlb({s});
  ASSERT_FALSE(r.isOk());
  EXPECT_NE(r.message().find("_GYRUS_ID has"), std::string::npos) << r.message();
}

// Macro-element ids next to gyrus ids (what `build` writes after the macro-element stage) on a torus: 0
// (none, non-neocortex) on a cap, elsewhere 1..135 by longitude and tube angle, each ME inside one gyrus as
// the stage's contract has it, and one 300 (more than 8 bits).  _MACRO_ELEMENT_ID decodes exactly in the
// decoded vertex order, _GYRUS_ID still does, extras.macro_elements says it is there, and the file is
// validator-clean.
TEST(GltfWriter, MacroElementIdsDecodeExactlyNextToGyrusIds) {
  const fs::path dir = test::scratchDir("gltf_macro_elements");
  const test::TestSurface torus = test::torusSurface(30, 10, 60, 24);
  const TriangleMesh& mesh = torus.mesh;
  auto features = surfaceFeatures(mesh);
  ASSERT_TRUE(features.isOk()) << features.message();
  constexpr double kPi = 3.14159265358979323846;
  std::vector<int> gyri(mesh.vertices.size());
  std::vector<int> elements(mesh.vertices.size());
  for (size_t v = 0; v < mesh.vertices.size(); ++v) {
    const Eigen::Vector3d& p = mesh.vertices[v];
    const int lon = static_cast<int>((std::atan2(p.y(), p.x()) + kPi) / (2 * kPi) * 30) % 30;  // 0..29
    const double tube = std::atan2(p.z(), std::hypot(p.x(), p.y()) - 30) + kPi;
    const int lat = static_cast<int>(tube / (2 * kPi) * 5) % 5;  // 0..4
    const bool cap = lon < 3;
    gyri[v] = cap ? 0 : lon / 3;                      // 9 gyri of 3 ME columns
    elements[v] = cap ? 0 : 1 + (lon - 3) * 5 + lat;  // 1..135
  }
  elements[3] = 300;
  gyri[3] = 1;
  io::GlbSurface s = io::glbSurfaceOf("pial", mesh, *features, NeighbourhoodOptions{});
  s.gyrusIds = &gyri;
  {
    auto without = io::encodeSurfaceGlb({s});
    ASSERT_TRUE(without.isOk()) << without.message();
    const Glb g = parseGlb(*without);
    EXPECT_EQ(at(at(g.json, "meshes")[0], "extras").find("macro_elements"), nullptr);
    EXPECT_EQ(at(at(at(g.json, "meshes")[0], "primitives")[0], "attributes").find("_MACRO_ELEMENT_ID"),
              nullptr);
  }
  s.macroElementIds = &elements;
  const fs::path glb = dir / "pial.glb";
  ASSERT_TRUE(io::writeSurfaceGlb(glb.string(), {s}).isOk());
  auto text = io::readTextFile(glb.string());
  ASSERT_TRUE(text.isOk());
  const Glb g = parseGlb(*text);
  const Json& extras = at(at(g.json, "meshes")[0], "extras");
  ASSERT_NE(extras.find("macro_elements"), nullptr);
  EXPECT_TRUE(extras.find("macro_elements")->asBool());
  EXPECT_TRUE(extras.find("gyri")->asBool());
  EXPECT_EQ(at(at(extras, "metric_ranges"), "_MACRO_ELEMENT_ID")[0].asNumber(), 0);
  EXPECT_EQ(at(at(extras, "metric_ranges"), "_MACRO_ELEMENT_ID")[1].asNumber(), 300);
  EXPECT_EQ(at(at(extras, "quantization_bits"), "_MACRO_ELEMENT_ID").asNumber(), 9);  // 2^9 - 1 >= 300
  const Json& prim = at(at(g.json, "meshes")[0], "primitives")[0];
  const Json& accessor = at(
      g.json, "accessors")[static_cast<size_t>(at(at(prim, "attributes"), "_MACRO_ELEMENT_ID").asNumber())];
  EXPECT_EQ(at(accessor, "type").asString(), "SCALAR");
  EXPECT_EQ(at(accessor, "componentType").asNumber(), 5126);
  EXPECT_EQ(at(accessor, "count").asNumber(), static_cast<double>(mesh.vertices.size()));

  DecodedGlb d = decodeFirstMesh(g);
  ASSERT_EQ(d.positions.size(), mesh.vertices.size());
  const std::vector<int> match = matchPoints(d.positions, mesh.vertices, 1e-3);
  const draco::PointAttribute* element = d.attribute(g.json, "_MACRO_ELEMENT_ID");
  const draco::PointAttribute* gyrus = d.attribute(g.json, "_GYRUS_ID");
  ASSERT_NE(element, nullptr);
  ASSERT_NE(gyrus, nullptr);
  std::set<int> seen;
  for (uint32_t i = 0; i < d.positions.size(); ++i) {
    ASSERT_GE(match[i], 0) << "decoded vertex " << i << " matches no input vertex";
    float e;
    float x;
    element->GetMappedValue(draco::PointIndex(i), &e);
    gyrus->GetMappedValue(draco::PointIndex(i), &x);
    ASSERT_EQ(e, static_cast<float>(elements[match[i]])) << "decoded vertex " << i << " = input " << match[i];
    ASSERT_EQ(x, static_cast<float>(gyri[match[i]])) << "decoded vertex " << i << " = input " << match[i];
    seen.insert(static_cast<int>(e));
  }
  EXPECT_EQ(seen, std::set<int>(elements.begin(), elements.end()));
  EXPECT_GT(seen.size(), 100u);
  validatorVerdict(glb, dir);

  // Out of range or of the wrong size: rejected, naming the surface; nothing written.
  std::vector<int> negative = elements;
  negative[11] = -2;
  s.macroElementIds = &negative;
  const fs::path bad = dir / "bad.glb";
  Status w = io::writeSurfaceGlb(bad.string(), {s});
  ASSERT_FALSE(w.isOk());
  EXPECT_NE(w.message().find("surface \"pial\": macro element id of vertex 11"), std::string::npos)
      << w.message();
  EXPECT_FALSE(fs::exists(bad));
  std::vector<int> shortIds(elements.begin(), elements.end() - 1);
  s.macroElementIds = &shortIds;
  auto r = io::encodeSurfaceGlb({s});
  ASSERT_FALSE(r.isOk());
  EXPECT_NE(r.message().find("_MACRO_ELEMENT_ID has"), std::string::npos) << r.message();
}

// `curvature --gyri LABELS.label.gii`: the label file's keys become _GYRUS_ID, validator-clean; a label file
// of another size is refused in one line naming it, leaving no glb.
TEST(GltfWriterCli, CurvatureGyriFromALabelFile) {
  const fs::path dir = test::scratchDir("gltf_gyri");
  test::TestSurface s = test::sphereSurface(40, 20, 0.3, 3);
  const std::string ply = (dir / "white.ply").string();
  ASSERT_TRUE(io::writeSurfaceByExtension(ply, s.mesh).isOk());
  const std::vector<int> ids = sphereGyri(s.mesh);
  std::vector<io::GiftiLabel> table;
  for (int k = 0; k <= 45; ++k)
    table.push_back(io::labelWithColour(k, k ? "G" + std::to_string(k) : "non-neocortex"));
  const std::string labels = (dir / "white.gyri.label.gii").string();
  ASSERT_TRUE(io::writeGiftiLabels(labels, ids, table).isOk());
  const fs::path glb = dir / "white.glb";
  test::CliRun r = test::runCli(
      "curvature --quiet --mesh '" + ply + "' --gyri '" + labels + "' --out '" + glb.string() + "'", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  auto text = io::readTextFile(glb.string());
  ASSERT_TRUE(text.isOk());
  Glb g = parseGlb(*text);
  DecodedGlb d = decodeFirstMesh(g);
  const std::vector<int> match = matchPoints(d.positions, s.mesh.vertices, 1e-3);
  const draco::PointAttribute* gyrus = d.attribute(g.json, "_GYRUS_ID");
  ASSERT_NE(gyrus, nullptr);
  ASSERT_EQ(d.positions.size(), ids.size());
  for (uint32_t i = 0; i < d.positions.size(); ++i) {
    ASSERT_GE(match[i], 0);
    float x;
    gyrus->GetMappedValue(draco::PointIndex(i), &x);
    ASSERT_EQ(x, static_cast<float>(ids[match[i]])) << i;
  }
  validatorVerdict(glb, dir);

  test::TestSurface other = test::sphereSurface(40, 12, 0.3, 3);
  const std::string otherPly = (dir / "other.ply").string();
  ASSERT_TRUE(io::writeSurfaceByExtension(otherPly, other.mesh).isOk());
  const fs::path none = dir / "other.glb";
  r = test::runCli(
      "curvature --quiet --mesh '" + otherPly + "' --gyri '" + labels + "' --out '" + none.string() + "'",
      dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(
      r.err.find("brainforest: curvature: " + labels + ": " + std::to_string(ids.size()) + " labels, but"),
      0u)
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(none));
}

// `brainforest build` on a small synthetic brain (two ellipsoidal hemispheres:
// white core, 3 mm grey shell, an atlas labelling the shells by side), whose
// surfaces meet every guarantee: out/pial.glb and out/white.glb are written,
// listed in report.json, valid, and hold the reported surfaces.
TEST(GltfBuild, WrittenSurfacesGetAGlbListedInTheReport) {
  const fs::path dir = test::scratchDir("gltf_build");
  Eigen::Matrix4d affine = Eigen::Matrix4d::Identity();
  affine.diagonal().head<3>().setConstant(0.5);
  affine.block<3, 1>(0, 3) = Eigen::Vector3d(-45, -30, -30);
  ScalarVolume t1({180, 120, 120}, affine, 0.0f);
  LabelVolume atlas({180, 120, 120}, affine, 0);
  std::mt19937 rng(1);
  std::normal_distribution<float> noise(0, 2);
  for (int k = 0; k < t1.dims[2]; ++k)
    for (int j = 0; j < t1.dims[1]; ++j)
      for (int i = 0; i < t1.dims[0]; ++i) {
        const Eigen::Vector3d p = t1.worldOf(i, j, k);
        for (int side : {-1, 1}) {
          const Eigen::Vector3d q(p.x() - 20 * side, p.y(), p.z());
          const double outer = (q.array() / Eigen::Array3d(17, 26, 18)).matrix().squaredNorm();
          const double inner = (q.array() / Eigen::Array3d(14, 23, 15)).matrix().squaredNorm();
          if (inner <= 1)
            t1.at(i, j, k) = 112 + noise(rng);
          else if (outer <= 1) {
            t1.at(i, j, k) = 85 + noise(rng);
            atlas.at(i, j, k) = side > 0 ? 2 : 1;
          }
        }
      }
  ASSERT_TRUE(io::writeScalarVolume((dir / "t1.nii.gz").string(), t1).isOk());
  ASSERT_TRUE(io::writeLabelVolume((dir / "atlas.nii.gz").string(), atlas).isOk());
  ASSERT_TRUE(
      io::writeFileAtomic((dir / "atlas.txt").string(), "1 Frontal_L 2001\n2 Frontal_R 2002\n").isOk());
  const fs::path out = dir / "out";
  test::CliRun r = test::runCli("build --quiet --t1 '" + (dir / "t1.nii.gz").string() + "' --atlas '" +
                                    (dir / "atlas.nii.gz").string() + "' --atlas-table '" +
                                    (dir / "atlas.txt").string() + "' --out '" + out.string() + "'",
                                dir);
  ASSERT_EQ(r.code, 0) << r.err;
  auto text = io::readTextFile((out / "report.json").string());
  ASSERT_TRUE(text.isOk());
  auto report = parseJson(*text);
  ASSERT_TRUE(report.isOk()) << report.message();
  const Json& surfaces = at(*report, "surfaces");
  for (const char* name : {"pial", "white"}) {
    SCOPED_TRACE(name);
    const Json& s = at(surfaces, name);
    ASSERT_TRUE(at(s, "written").asBool())
        << "the fixture's " << name << " surface no longer meets every guarantee: "
        << at(at(s, "guarantees"), "first_failure").asString();
    const fs::path glb = out / (std::string(name) + ".glb");
    EXPECT_EQ(at(s, "glb").asString(), glb.string());
    ASSERT_TRUE(fs::exists(glb));
    EXPECT_EQ(at(s, "glb_bytes").asNumber(), static_cast<double>(fs::file_size(glb)));
    // The curvature fit the default (auto) chose for this surface.
    const std::string fit = at(s, "features_fit").asString();
    EXPECT_TRUE(fit == "interpolate" || fit == "approximate") << fit;
    EXPECT_EQ(at(s, "features_fit_order").asNumber(), fit == "approximate" ? 2 : 4);
    auto bytes = io::readTextFile(glb.string());
    ASSERT_TRUE(bytes.isOk());
    Glb g = parseGlb(*bytes);
    EXPECT_EQ(at(at(g.json, "nodes")[0], "name").asString(), name);
    const Json& mesh = at(g.json, "meshes")[0];
    EXPECT_EQ(at(mesh, "name").asString(), name);
    // The build's millimetre scale (features/surface_features.h), as the extras say it.
    const Json& extras = at(mesh, "extras");
    EXPECT_TRUE(at(extras, "rings").isNull());
    EXPECT_EQ(at(extras, "radius_mm").asNumber(), kFeatureRadiusMm);
    EXPECT_EQ(at(at(extras, "smoothing"), "method").asString(), "taubin");
    EXPECT_EQ(at(at(extras, "smoothing"), "iterations").asNumber(), kFeatureSmoothingIterations);
    EXPECT_GT(at(at(extras, "smoothing"), "rms_shift_mm").asNumber(), 0.0);
    const Json& prim = at(mesh, "primitives")[0];
    const Json& position =
        at(g.json, "accessors")[static_cast<size_t>(at(at(prim, "attributes"), "POSITION").asNumber())];
    EXPECT_EQ(at(position, "count").asNumber(), at(s, "vertices").asNumber());
    const Json& view = at(g.json, "bufferViews")[0];
    draco::DecoderBuffer in;
    in.Init(g.bin.data(), static_cast<size_t>(at(view, "byteLength").asNumber()));
    draco::Decoder decoder;
    auto decoded = decoder.DecodeMeshFromBuffer(&in);
    ASSERT_TRUE(decoded.ok());
    EXPECT_EQ(decoded.value()->num_points(), at(s, "vertices").asNumber());
    EXPECT_EQ(decoded.value()->num_faces(), at(s, "triangles").asNumber());
    validatorVerdict(glb, dir);
  }
}

TEST(GltfWriterCli, FailuresLeaveNoFileAndSayWhy) {
  const fs::path dir = test::scratchDir("gltf_failures");
  test::TestSurface s = test::sphereSurface(10, 8);
  const std::string ply = (dir / "s.ply").string();
  ASSERT_TRUE(io::writeSurfaceByExtension(ply, s.mesh).isOk());

  // Unwritable output: a directory that does not exist.
  const fs::path missing = dir / "no_such_dir" / "s.glb";
  test::CliRun r =
      test::runCli("curvature --quiet --mesh '" + ply + "' --out '" + missing.string() + "'", dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err.find("brainforest: curvature: " + missing.string() + ": cannot write"), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_FALSE(fs::exists(missing.parent_path()));

  // A bad mesh: an index out of range.  An existing output stays as it was, and no temporary is left.
  const std::string bad = (dir / "bad.obj").string();
  {
    std::ofstream o(bad);
    o << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 5\n";
  }
  const fs::path out = dir / "out.glb";
  {
    std::ofstream o(out);
    o << "previous";
  }
  r = test::runCli("curvature --quiet --mesh '" + bad + "' --out '" + out.string() + "'", dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err.find("brainforest: curvature: " + bad + ": "), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(test::slurp(out), "previous");
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();

  // An unknown extension names the accepted ones.
  r = test::runCli("curvature --quiet --mesh '" + ply + "' --out '" + (dir / "s.gltf").string() + "'", dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(".glb"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace bf
