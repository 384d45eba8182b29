// Surface .glb writer (io/gltf_writer.h): Draco-compress each surface's
// triangle mesh with its per-vertex attributes (libdraco ExpertEncoder;
// edgebreaker in its measured vertex order, sequential coding in the input
// order as the fallback), decode the result again to check it, and wrap the
// Draco buffers into glTF 2.0 with KHR_draco_mesh_compression (tinygltf).
// Contract: docs/formats.md "Surface glb".
#include "io/gltf_writer.h"

#include <tiny_gltf.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <set>
#include <sstream>

#include <Eigen/Geometry>

#include "draco/compression/config/compression_shared.h"
#include "draco/compression/decode.h"
#include "draco/compression/expert_encode.h"
#include "draco/mesh/mesh.h"
#include "io/file_io.h"

namespace bf::io {
namespace {

constexpr double kPi = 3.14159265358979323846;

// One scalar float attribute of the contract.
struct ScalarAttribute {
  const char* semantic;
  std::vector<double> values;
  bool exact;  // region type / id: integers on a grid of step 1
};

std::vector<ScalarAttribute> scalarAttributes(const GlbSurface& s) {
  const SurfaceFeatures& f = *s.features;
  const auto& r = f.regions;
  std::vector<ScalarAttribute> out = {
      {"_SHAPE_INDEX", f.metrics.shapeIndex, false},
      {"_CURVEDNESS", f.metrics.curvedness, false},
      {"_MEAN", f.metrics.mean, false},
      {"_GAUSS", f.metrics.gauss, false},
      {"_K1", f.curvatures.k1, false},
      {"_K2", f.curvatures.k2, false},
      {"_E_MAX", f.extremality.eMax, false},
      {"_E_MIN", f.extremality.eMin, false},
      {"_REGION_TYPE", std::vector<double>(r.vertexType.begin(), r.vertexType.end()), true},
      {"_REGION_ID", std::vector<double>(r.vertexRegion.begin(), r.vertexRegion.end()), true},
  };
  if (s.gyrusIds)
    out.push_back({"_GYRUS_ID", std::vector<double>(s.gyrusIds->begin(), s.gyrusIds->end()), true});
  if (s.macroElementIds)
    out.push_back({"_MACRO_ELEMENT_ID",
                   std::vector<double>(s.macroElementIds->begin(), s.macroElementIds->end()), true});
  return out;
}

// Bits b with 2^b - 1 >= maxValue (at least 1): the grid 0, 1, ..., 2^b - 1 of step 1.
int exactBits(double maxValue) {
  int b = 1;
  while (b < 30 && static_cast<double>((1u << b) - 1) < maxValue) ++b;
  return b;
}

Status checkSurface(const GlbSurface& s) {
  const std::string where = "surface \"" + s.name + "\": ";
  if (s.name.empty()) return Status::fail("surface without a name");
  if (!s.mesh || !s.normals || !s.features) return Status::fail(where + "missing mesh, normals or features");
  const TriangleMesh& m = *s.mesh;
  if (Status v = validateTriangleMesh(m); !v) return Status::fail(where + v.message());
  if (m.vertices.empty() || m.triangles.empty()) return Status::fail(where + "no triangles");
  if (m.vertices.size() > static_cast<size_t>(std::numeric_limits<int>::max() / 4))
    return Status::fail(where + "too many vertices for one glTF primitive");
  const size_t n = m.vertices.size();
  if (s.normals->size() != 3 * n)
    return Status::fail(where + "normals have " + std::to_string(s.normals->size()) +
                        " values, expected 3 x " + std::to_string(n));
  for (size_t v = 0; v < n; ++v) {
    const double* p = s.normals->data() + 3 * v;
    const double len = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    if (!std::isfinite(len) || std::abs(len - 1) > 1e-3)
      return Status::fail(where + "normal of vertex " + std::to_string(v) + " is not a unit vector (length " +
                          std::to_string(len) + ")");
  }
  const SurfaceFeatures& f = *s.features;
  const TopologicalRegions& r = f.regions;
  const size_t regions = r.regionType.size();
  if (r.regionVertexCount.size() != regions || r.regionArea.size() != regions)
    return Status::fail(where + "region arrays differ in size");
  for (const ScalarAttribute& a : scalarAttributes(s)) {
    if (a.values.size() != n)
      return Status::fail(where + a.semantic + " has " + std::to_string(a.values.size()) +
                          " values, expected " + std::to_string(n) + " (one per vertex)");
    for (size_t v = 0; v < n; ++v)
      if (!std::isfinite(a.values[v]))
        return Status::fail(where + a.semantic + " of vertex " + std::to_string(v) + " is not finite");
  }
  for (size_t v = 0; v < n; ++v) {
    if (r.vertexType[v] > 3)
      return Status::fail(where + "region type of vertex " + std::to_string(v) + " is not 0..3");
    if (r.vertexRegion[v] < 0 || static_cast<size_t>(r.vertexRegion[v]) >= regions)
      return Status::fail(where + "region id of vertex " + std::to_string(v) + " out of range (" +
                          std::to_string(regions) + " regions)");
  }
  if (regions > (1u << 24))
    return Status::fail(where + "more than 2^24 regions (float32 ids would not be exact)");
  if (s.gyrusIds)
    for (size_t v = 0; v < s.gyrusIds->size(); ++v)
      if ((*s.gyrusIds)[v] < 0 || (*s.gyrusIds)[v] >= (1 << 24))
        return Status::fail(where + "gyrus id of vertex " + std::to_string(v) + " is not in 0..2^24 - 1");
  if (s.macroElementIds)
    for (size_t v = 0; v < s.macroElementIds->size(); ++v)
      if ((*s.macroElementIds)[v] < 0 || (*s.macroElementIds)[v] >= (1 << 24))
        return Status::fail(where + "macro element id of vertex " + std::to_string(v) +
                            " is not in 0..2^24 - 1");
  const ExtremalPoints& e = f.extremalPoints;
  if (e.kind.size() != e.vertex.size()) return Status::fail(where + "extremal point arrays differ in size");
  for (int v : e.vertex)
    if (v < 0 || static_cast<size_t>(v) >= n)
      return Status::fail(where + "extremal point at vertex " + std::to_string(v) + " out of range");
  return Status::ok();
}

// An attribute of `components` values per point, identity-mapped.
template <class T>
int addAttribute(draco::Mesh& mesh, draco::GeometryAttribute::Type type, draco::DataType dataType,
                 int components, const std::vector<T>& data) {
  draco::GeometryAttribute ga;
  ga.Init(type, nullptr, static_cast<uint8_t>(components), dataType, false,
          static_cast<int64_t>(sizeof(T) * components), 0);
  const int id = mesh.AddAttribute(ga, true, mesh.num_points());
  draco::PointAttribute* att = mesh.attribute(id);
  for (uint32_t v = 0; v < mesh.num_points(); ++v)
    att->SetAttributeValue(draco::AttributeValueIndex(v), data.data() + static_cast<size_t>(components) * v);
  return id;
}

// The faces of `m` relabelled by newIndex, in input order.
void setFaces(draco::Mesh& mesh, const TriangleMesh& m, const std::vector<uint32_t>& newIndex) {
  mesh.SetNumFaces(m.triangles.size());
  for (size_t t = 0; t < m.triangles.size(); ++t) {
    draco::Mesh::Face face;
    for (int c = 0; c < 3; ++c) face[c] = draco::PointIndex(newIndex[m.triangles[t][c]]);
    mesh.SetFace(draco::FaceIndex(static_cast<uint32_t>(t)), face);
  }
}

void setMethod(draco::ExpertEncoder& encoder, bool edgebreaker) {
  encoder.SetSpeedOptions(0, 0);
  if (edgebreaker) {
    encoder.SetEncodingMethod(draco::MESH_EDGEBREAKER_ENCODING);
    encoder.SetEncodingSubmethod(draco::MESH_EDGEBREAKER_VALENCE_ENCODING);
  } else {
    encoder.SetEncodingMethod(draco::MESH_SEQUENTIAL_ENCODING);
  }
}

// Edgebreaker numbers the decoded points in its traversal order, which
// depends on the connectivity (and face order) only.  Encoding the
// connectivity with each vertex's index as a lossless attribute and decoding
// it gives that order: order[i] = the input vertex decoded as point i.  Empty
// when the decoder would not give back exactly one point per input vertex
// (edgebreaker splits non-manifold vertices and drops unreferenced ones).
std::vector<uint32_t> edgebreakerOrder(const TriangleMesh& m) {
  const uint32_t n = static_cast<uint32_t>(m.vertices.size());
  draco::Mesh mesh;
  mesh.set_num_points(n);
  std::vector<uint32_t> identity(n);
  for (uint32_t v = 0; v < n; ++v) identity[v] = v;
  setFaces(mesh, m, identity);
  // Edgebreaker builds its corner table on the POSITION attribute's values (one per point here).
  std::vector<float> positions(3 * static_cast<size_t>(n));
  for (uint32_t v = 0; v < n; ++v)
    for (int c = 0; c < 3; ++c) positions[3 * v + c] = static_cast<float>(m.vertices[v][c]);
  const int positionAtt =
      addAttribute(mesh, draco::GeometryAttribute::POSITION, draco::DT_FLOAT32, 3, positions);
  const int id = addAttribute(mesh, draco::GeometryAttribute::GENERIC, draco::DT_UINT32, 1, identity);
  draco::ExpertEncoder encoder(mesh);
  setMethod(encoder, true);
  encoder.SetAttributeQuantization(positionAtt, 8);
  draco::EncoderBuffer encoded;
  if (!encoder.EncodeToBuffer(&encoded).ok()) return {};
  draco::DecoderBuffer in;
  in.Init(encoded.data(), encoded.size());
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&in);
  if (!decoded.ok() || decoded.value()->num_points() != n) return {};
  const draco::PointAttribute* att = decoded.value()->GetAttributeByUniqueId(mesh.attribute(id)->unique_id());
  if (!att) return {};
  std::vector<uint32_t> order(n);
  std::vector<char> seen(n, 0);
  for (uint32_t p = 0; p < n; ++p) {
    uint32_t v = 0;
    att->GetMappedValue(draco::PointIndex(p), &v);
    if (v >= n || seen[v]) return {};
    seen[v] = 1;
    order[p] = v;
  }
  return order;
}

struct EncodedSurface {
  std::string draco;               // the Draco bitstream
  bool edgebreaker = false;        // else sequential
  std::vector<uint32_t> newIndex;  // input vertex -> glb vertex (decoded point)
  int positionId = -1, normalId = -1;
  std::vector<std::pair<std::string, int>> scalarIds;  // semantic -> Draco unique id
  std::vector<double> positionMin, positionMax;        // of the decoded positions (accessor min / max)
  std::vector<std::pair<std::string, std::array<double, 2>>> ranges;  // metric_ranges, of the input values
  std::vector<std::pair<std::string, int>> bits;                      // quantization bits per attribute
};

// A triangle as (smallest index first, orientation kept), for comparing faces as sets.
std::array<uint32_t, 3> canonical(uint32_t a, uint32_t b, uint32_t c) {
  if (b < a && b < c) return {b, c, a};
  if (c < a && c < b) return {c, a, b};
  return {a, b, c};
}

// Encodes with the vertices in `order` (glb vertex i = input vertex
// order[i]), then decodes and checks every attribute against the input.
Result<EncodedSurface> encodeInOrder(const GlbSurface& s, const GlbOptions& options,
                                     const std::vector<uint32_t>& order, bool edgebreaker, GlbStats& stats) {
  const std::string where = "surface \"" + s.name + "\": ";
  const TriangleMesh& m = *s.mesh;
  const uint32_t n = static_cast<uint32_t>(m.vertices.size());
  EncodedSurface out;
  out.edgebreaker = edgebreaker;
  out.newIndex.resize(n);
  for (uint32_t i = 0; i < n; ++i) out.newIndex[order[i]] = i;
  draco::Mesh mesh;
  mesh.set_num_points(n);
  setFaces(mesh, m, out.newIndex);
  std::vector<float> buf(3 * static_cast<size_t>(n));
  for (uint32_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) buf[3 * i + c] = static_cast<float>(m.vertices[order[i]][c]);
  const int positionAtt = addAttribute(mesh, draco::GeometryAttribute::POSITION, draco::DT_FLOAT32, 3, buf);
  for (uint32_t i = 0; i < n; ++i) {
    const double* p = s.normals->data() + 3 * static_cast<size_t>(order[i]);
    const double len = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    for (int c = 0; c < 3; ++c) buf[3 * i + c] = static_cast<float>(p[c] / len);
  }
  const int normalAtt = addAttribute(mesh, draco::GeometryAttribute::NORMAL, draco::DT_FLOAT32, 3, buf);

  const std::vector<ScalarAttribute> scalars = scalarAttributes(s);
  std::vector<int> scalarAtts;
  std::vector<std::array<double, 2>> ranges;
  buf.resize(n);
  for (const ScalarAttribute& a : scalars) {
    for (uint32_t i = 0; i < n; ++i) buf[i] = static_cast<float>(a.values[order[i]]);
    scalarAtts.push_back(addAttribute(mesh, draco::GeometryAttribute::GENERIC, draco::DT_FLOAT32, 1, buf));
    const auto mm = std::minmax_element(a.values.begin(), a.values.end());
    ranges.push_back({*mm.first, *mm.second});
  }

  draco::ExpertEncoder encoder(mesh);
  setMethod(encoder, edgebreaker);
  encoder.SetAttributeQuantization(positionAtt, options.positionBits);
  encoder.SetAttributeQuantization(normalAtt, options.normalBits);
  out.bits.push_back({"POSITION", options.positionBits});
  out.bits.push_back({"NORMAL", options.normalBits});
  for (size_t i = 0; i < scalars.size(); ++i) {
    if (scalars[i].exact) {
      // Origin 0, range 2^b - 1 on 2^b - 1 steps: Draco's step is exactly 1.0f, so q = value.
      const int b = exactBits(ranges[i][1]);
      const float origin = 0;
      encoder.SetAttributeExplicitQuantization(scalarAtts[i], b, 1, &origin,
                                               static_cast<float>((1u << b) - 1));
      out.bits.push_back({scalars[i].semantic, b});
    } else {
      encoder.SetAttributeQuantization(scalarAtts[i], options.metricBits);
      out.bits.push_back({scalars[i].semantic, options.metricBits});
    }
  }
  draco::EncoderBuffer encoded;
  if (draco::Status st = encoder.EncodeToBuffer(&encoded); !st.ok())
    return Result<EncodedSurface>::fail(where + "Draco encoding failed: " + st.error_msg_string());
  out.draco.assign(encoded.data(), encoded.size());

  // Self-check: decode and compare with the input.
  draco::DecoderBuffer in;
  in.Init(out.draco.data(), out.draco.size());
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&in);
  if (!decoded.ok())
    return Result<EncodedSurface>::fail(
        where + "Draco self-check: cannot decode: " + decoded.status().error_msg_string());
  const draco::Mesh& d = *decoded.value();
  if (d.num_points() != n || d.num_faces() != m.triangles.size())
    return Result<EncodedSurface>::fail(where + "Draco self-check: decoded " +
                                        std::to_string(d.num_points()) + " points, " +
                                        std::to_string(d.num_faces()) + " faces; expected " +
                                        std::to_string(n) + ", " + std::to_string(m.triangles.size()));
  {
    std::vector<std::array<uint32_t, 3>> want, got;
    want.reserve(m.triangles.size());
    got.reserve(m.triangles.size());
    for (const auto& t : m.triangles)
      want.push_back(canonical(out.newIndex[t[0]], out.newIndex[t[1]], out.newIndex[t[2]]));
    for (uint32_t t = 0; t < d.num_faces(); ++t) {
      const auto& f = d.face(draco::FaceIndex(t));
      got.push_back(canonical(f[0].value(), f[1].value(), f[2].value()));
    }
    std::sort(want.begin(), want.end());
    std::sort(got.begin(), got.end());
    if (want != got)
      return Result<EncodedSurface>::fail(where +
                                          "Draco self-check: the decoded triangles differ from the input's");
  }
  auto att = [&](int id) { return d.GetAttributeByUniqueId(mesh.attribute(id)->unique_id()); };
  const draco::PointAttribute* pos = att(positionAtt);
  const draco::PointAttribute* nor = att(normalAtt);
  if (!pos || !nor)
    return Result<EncodedSurface>::fail(where + "Draco self-check: position or normal attribute lost");
  double lo[3], hi[3];
  for (int c = 0; c < 3; ++c) {
    lo[c] = std::numeric_limits<double>::infinity();
    hi[c] = -lo[c];
  }
  Eigen::Vector3d a = m.vertices[0], b = m.vertices[0];
  double maxAbs = 0;
  for (const auto& p : m.vertices) {
    a = a.cwiseMin(p);
    b = b.cwiseMax(p);
    maxAbs = std::max(maxAbs, p.cwiseAbs().maxCoeff());
  }
  const double extent = (b - a).maxCoeff();
  const double positionBound = 0.5 * extent / ((1u << options.positionBits) - 1) * (1 + 1e-4) +
                               4 * std::numeric_limits<float>::epsilon() * maxAbs;
  double maxPos = 0, maxAngle = 0;
  for (uint32_t i = 0; i < n; ++i) {
    float p[3], q[3];
    pos->GetMappedValue(draco::PointIndex(i), p);
    nor->GetMappedValue(draco::PointIndex(i), q);
    const uint32_t v = order[i];
    for (int c = 0; c < 3; ++c) {
      lo[c] = std::min(lo[c], static_cast<double>(p[c]));
      hi[c] = std::max(hi[c], static_cast<double>(p[c]));
      maxPos = std::max(maxPos, std::abs(p[c] - m.vertices[v][c]));
    }
    const double* nn = s.normals->data() + 3 * static_cast<size_t>(v);
    const Eigen::Vector3d u(nn[0], nn[1], nn[2]), w(q[0], q[1], q[2]);
    maxAngle = std::max(maxAngle, std::atan2(u.cross(w).norm(), u.dot(w)));
  }
  if (maxPos > positionBound)
    return Result<EncodedSurface>::fail(where + "Draco self-check: position error " + std::to_string(maxPos) +
                                        " mm above the bound " + std::to_string(positionBound) + " mm");
  // Octahedral quantization: cells of about pi / 2^(bits - 1) radians; 4 x that is a loose sanity bound.
  const double normalBound = 4 * kPi / (1u << (options.normalBits - 1));
  if (maxAngle > normalBound)
    return Result<EncodedSurface>::fail(where + "Draco self-check: normal error " + std::to_string(maxAngle) +
                                        " rad above " + std::to_string(normalBound));
  double maxRel = 0;
  for (size_t k = 0; k < scalars.size(); ++k) {
    const draco::PointAttribute* sa = att(scalarAtts[k]);
    if (!sa)
      return Result<EncodedSurface>::fail(where + "Draco self-check: attribute " + scalars[k].semantic +
                                          " lost");
    const double range = ranges[k][1] - ranges[k][0];
    const double scale = std::max(std::abs(ranges[k][0]), std::abs(ranges[k][1]));
    const double bound = 0.5 * range / ((1u << options.metricBits) - 1) * (1 + 1e-4) +
                         4 * std::numeric_limits<float>::epsilon() * scale;
    for (uint32_t i = 0; i < n; ++i) {
      float x;
      sa->GetMappedValue(draco::PointIndex(i), &x);
      const double want = scalars[k].values[order[i]];
      const double err = std::abs(x - want);
      if (scalars[k].exact ? err != 0 : err > bound)
        return Result<EncodedSurface>::fail(where + "Draco self-check: " + scalars[k].semantic +
                                            " of vertex " + std::to_string(order[i]) + " decodes to " +
                                            std::to_string(x) + ", not " + std::to_string(want));
      if (!scalars[k].exact && range > 0) maxRel = std::max(maxRel, err / range);
    }
  }
  stats.maxPositionErrorMm = std::max(stats.maxPositionErrorMm, maxPos);
  stats.positionBoundMm = std::max(stats.positionBoundMm, positionBound);
  stats.maxNormalErrorRad = std::max(stats.maxNormalErrorRad, maxAngle);
  stats.maxMetricRelativeError = std::max(stats.maxMetricRelativeError, maxRel);

  out.positionId = mesh.attribute(positionAtt)->unique_id();
  out.normalId = mesh.attribute(normalAtt)->unique_id();
  for (size_t k = 0; k < scalars.size(); ++k) {
    out.scalarIds.push_back(
        {scalars[k].semantic, static_cast<int>(mesh.attribute(scalarAtts[k])->unique_id())});
    out.ranges.push_back({scalars[k].semantic, ranges[k]});
  }
  out.positionMin.assign(lo, lo + 3);
  out.positionMax.assign(hi, hi + 3);
  return out;
}

// Edgebreaker (about half the size of sequential coding on these meshes) in
// its own vertex order; sequential coding in the input order when edgebreaker
// cannot keep the vertices one to one or its decode does not check out.
Result<EncodedSurface> encodeSurface(const GlbSurface& s, const GlbOptions& options, GlbStats& stats) {
  std::vector<uint32_t> order = edgebreakerOrder(*s.mesh);
  if (!order.empty()) {
    GlbStats trial = stats;
    auto e = encodeInOrder(s, options, order, true, trial);
    if (e) {
      // The second encoding must decode in the order the first one measured.
      stats = trial;
      return e;
    }
  }
  order.resize(s.mesh->vertices.size());
  for (uint32_t v = 0; v < order.size(); ++v) order[v] = v;
  return encodeInOrder(s, options, order, false, stats);
}

tinygltf::Value meshExtras(const GlbSurface& s, const EncodedSurface& e) {
  using Value = tinygltf::Value;
  const SurfaceFeatures& f = *s.features;
  const TopologicalRegions& r = f.regions;
  Value::Object extras;
  extras["surface"] = Value(s.name);
  if (s.rings > 0)
    extras["rings"] = Value(s.rings);
  else
    extras["rings"] = Value();
  if (s.radiusMm > 0) extras["radius_mm"] = Value(s.radiusMm);
  extras["flatness"] = Value(r.flatness);
  // The scale of the metrics: the surface they were measured on (features/surface_features.h).
  Value::Object smoothing;
  if (f.smoothing.iterations > 0) {
    smoothing["method"] = Value(std::string("taubin"));
    smoothing["iterations"] = Value(f.smoothing.iterations);
    smoothing["lambda"] = Value(f.smoothing.lambda);
    smoothing["mu"] = Value(f.smoothing.mu);
    smoothing["rms_shift_mm"] = Value(f.smoothingShiftMm);
  } else {
    smoothing["method"] = Value(std::string("none"));
    smoothing["iterations"] = Value(0);
  }
  extras["smoothing"] = Value(std::move(smoothing));
  Value::Array regions;
  regions.reserve(r.regionType.size());
  for (size_t i = 0; i < r.regionType.size(); ++i) {
    Value::Object o;
    o["id"] = Value(static_cast<int>(i));
    o["type"] = Value(std::string(regionTypeName(static_cast<RegionType>(r.regionType[i]))));
    o["area_mm2"] = Value(r.regionArea[i]);
    o["vertices"] = Value(r.regionVertexCount[i]);
    regions.emplace_back(std::move(o));
  }
  extras["regions"] = Value(std::move(regions));
  Value::Array crests, valleys;
  const ExtremalPoints& p = f.extremalPoints;
  for (size_t i = 0; i < p.vertex.size(); ++i)
    (p.kind[i] == static_cast<std::uint8_t>(ExtremalKind::kCrest) ? crests : valleys)
        .emplace_back(static_cast<int>(e.newIndex[p.vertex[i]]));
  extras["crest_points"] = Value(std::move(crests));
  extras["valley_points"] = Value(std::move(valleys));
  Value::Object ranges;
  for (const auto& [name, mm] : e.ranges) ranges[name] = Value(Value::Array{Value(mm[0]), Value(mm[1])});
  extras["metric_ranges"] = Value(std::move(ranges));
  Value::Object bits;
  for (const auto& [name, b] : e.bits) bits[name] = Value(b);
  extras["quantization_bits"] = Value(std::move(bits));
  extras["draco_method"] = Value(std::string(e.edgebreaker ? "edgebreaker" : "sequential"));
  if (s.gyrusIds) extras["gyri"] = Value(true);
  if (s.macroElementIds) extras["macro_elements"] = Value(true);
  return Value(std::move(extras));
}

int addAccessor(tinygltf::Model& model, int componentType, int type, size_t count) {
  tinygltf::Accessor a;
  a.componentType = componentType;
  a.type = type;
  a.count = count;  // no bufferView: the data comes from the Draco extension
  model.accessors.push_back(std::move(a));
  return static_cast<int>(model.accessors.size()) - 1;
}

uint32_t readU32(const std::string& b, size_t at) {
  uint32_t v;
  std::memcpy(&v, b.data() + at, 4);  // glb is little-endian, as is every target we build for
  return v;
}

void appendU32(std::string& b, uint32_t v) { b.append(reinterpret_cast<const char*>(&v), 4); }

// tinygltf 2.7.0 serializes an empty array (or object) Value as null and
// drops null Values, so the extras' arrays are put right in the JSON chunk of
// its .glb: missing or null `regions`, `crest_points`, `valley_points` become
// [], and `rings` is null when a radius was used.  The BIN chunk is copied.
Result<std::string> fixExtras(const std::string& glb, const std::vector<GlbSurface>& surfaces) {
  if (glb.size() < 28 || glb.compare(0, 4, "glTF") != 0)
    return Result<std::string>::fail("glb: tinygltf wrote no glb");
  const uint32_t jsonLength = readU32(glb, 12);
  if (readU32(glb, 16) != 0x4E4F534Au || 20 + static_cast<size_t>(jsonLength) > glb.size())
    return Result<std::string>::fail("glb: tinygltf wrote no JSON chunk");
  nlohmann::json doc = nlohmann::json::parse(glb.substr(20, jsonLength), nullptr, false);
  if (doc.is_discarded() || !doc.contains("meshes") || doc["meshes"].size() != surfaces.size())
    return Result<std::string>::fail("glb: tinygltf wrote unreadable JSON");
  for (size_t i = 0; i < surfaces.size(); ++i) {
    nlohmann::json& extras = doc["meshes"][i]["extras"];
    for (const char* key : {"regions", "crest_points", "valley_points"})
      if (!extras.contains(key) || extras[key].is_null()) extras[key] = nlohmann::json::array();
    if (!extras.contains("rings")) extras["rings"] = nullptr;
  }
  std::string json = doc.dump();
  json.resize((json.size() + 3) / 4 * 4, ' ');
  const std::string bin =
      glb.substr(20 + static_cast<size_t>(jsonLength));  // BIN chunk header and data, padded
  std::string out = "glTF";
  appendU32(out, 2);
  appendU32(out, static_cast<uint32_t>(12 + 8 + json.size() + bin.size()));
  appendU32(out, static_cast<uint32_t>(json.size()));
  appendU32(out, 0x4E4F534Au);  // "JSON"
  out += json;
  out += bin;
  return out;
}

}  // namespace

GlbSurface glbSurfaceOf(const std::string& name, const TriangleMesh& mesh, const SurfaceFeatures& features,
                        const NeighbourhoodOptions& neighbourhood) {
  GlbSurface s;
  s.name = name;
  s.mesh = &mesh;
  s.normals = &features.curvatures.normal;
  s.features = &features;
  s.radiusMm = neighbourhood.radius > 0 ? neighbourhood.radius : 0;
  s.rings = neighbourhood.radius > 0 ? 0 : neighbourhood.rings;
  return s;
}

Result<std::string> encodeSurfaceGlb(const std::vector<GlbSurface>& surfaces, const GlbOptions& options,
                                     GlbStats* stats) {
  if (surfaces.empty()) return Result<std::string>::fail("glb: no surface to write");
  if (options.positionBits < 8 || options.positionBits > 30 || options.normalBits < 4 ||
      options.normalBits > 30 || options.metricBits < 8 || options.metricBits > 30)
    return Result<std::string>::fail("glb: quantization bits out of range");
  std::set<std::string> names;
  for (const GlbSurface& s : surfaces) {
    if (Status st = checkSurface(s); !st) return Result<std::string>::fail(st.message());
    if (!names.insert(s.name).second)
      return Result<std::string>::fail("surface \"" + s.name + "\" given twice");
  }
  GlbStats local;
  tinygltf::Model model;
  model.asset.generator = "BrainForest";
  model.asset.version = "2.0";
  model.extensionsUsed = {"KHR_draco_mesh_compression"};
  model.extensionsRequired = {"KHR_draco_mesh_compression"};
  tinygltf::Buffer buffer;
  tinygltf::Scene scene;
  for (const GlbSurface& s : surfaces) {
    auto e = encodeSurface(s, options, local);
    if (!e) return Result<std::string>::failFrom(e);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = buffer.data.size();
    view.byteLength = e->draco.size();
    buffer.data.insert(buffer.data.end(), e->draco.begin(), e->draco.end());
    buffer.data.resize((buffer.data.size() + 3) / 4 * 4, 0);
    model.bufferViews.push_back(view);
    const int viewIndex = static_cast<int>(model.bufferViews.size()) - 1;

    const size_t n = s.mesh->vertices.size();
    tinygltf::Primitive prim;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    prim.indices = addAccessor(model, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR,
                               3 * s.mesh->triangles.size());
    const int position = addAccessor(model, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, n);
    model.accessors[position].minValues = e->positionMin;
    model.accessors[position].maxValues = e->positionMax;
    prim.attributes["POSITION"] = position;
    prim.attributes["NORMAL"] = addAccessor(model, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, n);
    tinygltf::Value::Object dracoAttributes;
    dracoAttributes["POSITION"] = tinygltf::Value(e->positionId);
    dracoAttributes["NORMAL"] = tinygltf::Value(e->normalId);
    for (const auto& [semantic, id] : e->scalarIds) {
      prim.attributes[semantic] = addAccessor(model, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_SCALAR, n);
      dracoAttributes[semantic] = tinygltf::Value(id);
    }
    tinygltf::Value::Object draco;
    draco["bufferView"] = tinygltf::Value(viewIndex);
    draco["attributes"] = tinygltf::Value(std::move(dracoAttributes));
    prim.extensions["KHR_draco_mesh_compression"] = tinygltf::Value(std::move(draco));

    tinygltf::Mesh mesh;
    mesh.name = s.name;
    mesh.primitives.push_back(std::move(prim));
    mesh.extras = meshExtras(s, *e);
    model.meshes.push_back(std::move(mesh));
    tinygltf::Node node;
    node.name = s.name;
    node.mesh = static_cast<int>(model.meshes.size()) - 1;
    model.nodes.push_back(std::move(node));
    scene.nodes.push_back(static_cast<int>(model.nodes.size()) - 1);
  }
  model.buffers.push_back(std::move(buffer));
  model.scenes.push_back(std::move(scene));
  model.defaultScene = 0;

  std::ostringstream glb;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&model, glb, false, true))
    return Result<std::string>::fail("glb: tinygltf could not serialize the model");
  auto bytes = fixExtras(glb.str(), surfaces);
  if (!bytes) return bytes;
  local.bytes = bytes->size();
  if (stats) *stats = local;
  return bytes;
}

Status writeSurfaceGlb(const std::string& path, const std::vector<GlbSurface>& surfaces,
                       const GlbOptions& options, GlbStats* stats) {
  auto bytes = encodeSurfaceGlb(surfaces, options, stats);
  if (!bytes) return Status::fail(path + ": " + bytes.message());
  return writeFileAtomic(path, *bytes);
}

}  // namespace bf::io
