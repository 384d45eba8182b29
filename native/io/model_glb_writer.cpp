// Model .glb writer (io/model_glb_writer.h): the boundary faces of each
// gyrus's elements (a closed surface: the faces towards another gyrus
// included) as one draco::Mesh with four feature ID attributes and
// draco::MeshFeatures, the property tables as draco::StructuralMetadata of a
// draco::Scene (gyrus nodes under a hemisphere node), written by libdraco's
// glTF encoder (KHR_draco_mesh_compression, EXT_mesh_features,
// EXT_structural_metadata); then every primitive decoded again and checked.
#include "io/model_glb_writer.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <deque>
#include <exception>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <unordered_map>
#include <vector>

#include "draco/compression/decode.h"
#include "draco/core/encoder_buffer.h"
#include "draco/io/gltf_encoder.h"
#include "draco/mesh/mesh.h"
#include "draco/mesh/mesh_features.h"
#include "draco/metadata/geometry_metadata.h"
#include "draco/metadata/property_table.h"
#include "draco/metadata/structural_metadata.h"
#include "draco/scene/scene.h"
#include "elements/element_adjacency.h"
#include "io/file_io.h"

namespace bf::io {
namespace {

constexpr int kFeatureSets = 4;  // element, macro element, gyrus, lobe
constexpr const char* kFeatureLabels[kFeatureSets] = {"element", "macro_element", "gyrus", "lobe"};

// Feature IDs of one triangle's vertices: the rows of its element, ME, gyrus, lobe.
using FeatureRows = std::array<uint32_t, kFeatureSets>;

// A face's 4 x 4 nodes: local node index (a + 4 b + 16 c) of grid point (s, t), s along
// corner 0 -> 1, t along corner 0 -> 3 of hexFaceCorners, so (s, t) -> (s + 1, t) -> (s + 1, t + 1)
// is counter-clockwise seen from outside.
std::array<int, 16> faceGrid(HexFace face) {
  const std::array<int, 4> corners = hexFaceCorners(face);
  auto abc = [](int n) { return std::array<int, 3>{n % 4, (n / 4) % 4, n / 16}; };
  const auto p0 = abc(corners[0]), p1 = abc(corners[1]), p3 = abc(corners[3]);
  std::array<int, 16> grid{};
  for (int t = 0; t < 4; ++t)
    for (int s = 0; s < 4; ++s) {
      int q[3];
      for (int k = 0; k < 3; ++k) q[k] = p0[k] + s * (p1[k] - p0[k]) / 3 + t * (p3[k] - p0[k]) / 3;
      grid[s + 4 * t] = q[0] + 4 * q[1] + 16 * q[2];
    }
  return grid;
}

// The model, checked, with the row of every gyrus and lobe id.
struct Rows {
  std::map<int, uint32_t> gyrus, lobe;  // id -> row in HexModel::gyri / lobes
};

Result<Rows> checkModel(const HexModel& m) {
  using R = Result<Rows>;
  if (m.elements.empty()) return R::fail("model has no elements");
  if (m.elements.size() >= (1u << 24) ||
      m.nodes.size() >= static_cast<size_t>(std::numeric_limits<int>::max()))
    return R::fail("model too large for one glb (2^24 elements)");
  Rows rows;
  for (size_t i = 0; i < m.lobes.size(); ++i) {
    if (m.lobes[i].id < 0) return R::fail("lobe " + std::to_string(m.lobes[i].id) + " has a negative id");
    if (!rows.lobe.emplace(m.lobes[i].id, static_cast<uint32_t>(i)).second)
      return R::fail("lobe " + std::to_string(m.lobes[i].id) + " given twice");
  }
  for (size_t i = 0; i < m.gyri.size(); ++i) {
    const ModelGyrus& g = m.gyri[i];
    if (g.id < 0) return R::fail("gyrus " + std::to_string(g.id) + " has a negative id");
    if (!rows.gyrus.emplace(g.id, static_cast<uint32_t>(i)).second)
      return R::fail("gyrus " + std::to_string(g.id) + " given twice");
    if (!rows.lobe.count(g.lobe))
      return R::fail("gyrus " + std::to_string(g.id) + " (" + g.name + "): lobe " + std::to_string(g.lobe) +
                     " not in the model");
  }
  for (size_t i = 0; i < m.macroElements.size(); ++i) {
    const ModelMacroElement& me = m.macroElements[i];
    if (me.id != static_cast<int>(i) + 1)
      return R::fail("macro element at position " + std::to_string(i + 1) + " has id " +
                     std::to_string(me.id));
    if (!rows.gyrus.count(me.gyrus))
      return R::fail("macro element " + std::to_string(me.id) + ": gyrus " + std::to_string(me.gyrus) +
                     " not in the model");
  }
  // A STRING column of empty strings would be a zero-length buffer view, which glTF does not allow.
  auto anyName = [](const auto& v) {
    return std::any_of(v.begin(), v.end(), [](const auto& x) { return !x.name.empty(); });
  };
  if (!anyName(m.lobes) || !anyName(m.gyri) || !anyName(m.macroElements))
    return R::fail("model has no lobe, gyrus or macro element names (every one empty)");
  for (const Eigen::Vector3d& p : m.nodes)
    if (!p.allFinite()) return R::fail("model has a non-finite node");
  for (size_t i = 0; i < m.elements.size(); ++i) {
    const HexElement& e = m.elements[i];
    const std::string where = "element " + std::to_string(e.id) + ": ";
    if (e.id != static_cast<int>(i) + 1)
      return R::fail("element at position " + std::to_string(i + 1) + " has id " + std::to_string(e.id));
    if (e.macroElement < 1 || static_cast<size_t>(e.macroElement) > m.macroElements.size())
      return R::fail(where + "macro element " + std::to_string(e.macroElement) + " not in the model");
    const ModelMacroElement& me = m.macroElements[e.macroElement - 1];
    if (e.gyrus != me.gyrus) return R::fail(where + "gyrus differs from its macro element's");
    auto g = rows.gyrus.find(e.gyrus);
    if (g == rows.gyrus.end())
      return R::fail(where + "gyrus " + std::to_string(e.gyrus) + " not in the model");
    if (e.lobe != m.gyri[g->second].lobe) return R::fail(where + "lobe differs from its gyrus's");
    for (int n : e.nodes)
      if (n < 0 || static_cast<size_t>(n) >= m.nodes.size())
        return R::fail(where + "node index " + std::to_string(n) + " out of range");
    for (FaceKind k : e.faces)
      if (static_cast<int>(k) > 3) return R::fail(where + "unknown face kind");
    // An interior face is written when its neighbour is in another gyrus: the neighbour must be
    // another element that lists this one back (elements/element_adjacency.h).
    for (int f = 0; f < 6; ++f) {
      if (e.faces[f] != FaceKind::Interior) continue;
      const int n = e.neighbours[f];
      if (n < 1 || static_cast<size_t>(n) > m.elements.size() || n == e.id)
        return R::fail(where + "face " + std::to_string(f) + " is interior but its neighbour " +
                       std::to_string(n) + " is not another element");
      const auto& back = m.elements[n - 1].neighbours;
      if (std::find(back.begin(), back.end(), e.id) == back.end())
        return R::fail(where + "neighbour " + std::to_string(n) + " across face " + std::to_string(f) +
                       " does not list it as a neighbour");
    }
    for (double x : {e.volume, e.scaledJacobian, e.minJacobian})
      if (!std::isfinite(x)) return R::fail(where + "non-finite volume or Jacobian");
  }
  return rows;
}

// Feature ID storage: the smallest unsigned glTF vertex type that holds the rows (UNSIGNED_INT is not
// allowed for vertex attributes), FLOAT32 (exact integers below 2^24) beyond.
draco::DataType featureType(size_t rowCount) {
  if (rowCount <= (1u << 8)) return draco::DT_UINT8;
  if (rowCount <= (1u << 16)) return draco::DT_UINT16;
  return draco::DT_FLOAT32;
}

struct GyrusMesh {
  std::vector<float> positions;   // 3 per point
  std::vector<FeatureRows> rows;  // per point
  std::vector<std::array<uint32_t, 3>> triangles;
  std::vector<std::array<double, 3>> exact;  // per point: the node position, for the self-check
  size_t faces = 0;                          // element faces written
  size_t interGyrusFaces = 0;                // of which interior faces with the neighbour in another gyrus
};

// Whether face f of element e is on the boundary of its gyrus: not interior, or interior with the
// neighbour (checkModel: an element) in another gyrus.
bool gyrusBoundaryFace(const HexModel& m, const HexElement& e, int f) {
  return e.faces[f] != FaceKind::Interior || m.elements[e.neighbours[f] - 1].gyrus != e.gyrus;
}

// The faces of the gyrus's elements on its boundary (gyrusBoundaryFace), each on its own 16
// points.  Fails unless they close: every segment between two nodes on the faces' edges walked
// as often in one direction as in the other (each face's 12 outer segments counter-clockwise seen
// from outside its element; the segments inside a face cancel by construction), which holds for
// the boundary of any set of elements that share whole faces, non-manifold edges included.
Result<GyrusMesh> buildGyrusMesh(const HexModel& m, const Rows& rows, const ModelGyrus& gyrus) {
  static const std::array<std::array<int, 16>, 6> grids = {faceGrid(HexFace::White), faceGrid(HexFace::Pial),
                                                           faceGrid(HexFace::V0),    faceGrid(HexFace::U1),
                                                           faceGrid(HexFace::V1),    faceGrid(HexFace::U0)};
  // The face grid's outer ring (s + 4 t), counter-clockwise from (0, 0).
  static constexpr std::array<int, 12> ring = {0, 1, 2, 3, 7, 11, 15, 14, 13, 12, 8, 4};
  GyrusMesh g;
  std::unordered_map<uint64_t, int> segments;  // (smaller node << 32 | larger) -> walks up minus walks down
  for (const HexElement& e : m.elements) {
    if (e.gyrus != gyrus.id) continue;
    const FeatureRows r = {static_cast<uint32_t>(e.id - 1), static_cast<uint32_t>(e.macroElement - 1),
                           rows.gyrus.at(e.gyrus), rows.lobe.at(e.lobe)};
    for (int f = 0; f < 6; ++f) {
      if (!gyrusBoundaryFace(m, e, f)) continue;
      ++g.faces;
      if (e.faces[f] == FaceKind::Interior) ++g.interGyrusFaces;
      const uint32_t base = static_cast<uint32_t>(g.rows.size());
      for (int n : grids[f]) {
        const Eigen::Vector3d& p = m.nodes[e.nodes[n]];
        for (int c = 0; c < 3; ++c) g.positions.push_back(static_cast<float>(p[c]));
        g.exact.push_back({p[0], p[1], p[2]});
        g.rows.push_back(r);
      }
      for (uint32_t t = 0; t < 3; ++t)
        for (uint32_t s = 0; s < 3; ++s) {
          const uint32_t a = base + s + 4 * t, b = a + 1, c = a + 5, d = a + 4;
          g.triangles.push_back({a, b, c});
          g.triangles.push_back({a, c, d});
        }
      for (size_t k = 0; k < ring.size(); ++k) {
        const uint32_t a = static_cast<uint32_t>(e.nodes[grids[f][ring[k]]]),
                       b = static_cast<uint32_t>(e.nodes[grids[f][ring[(k + 1) % ring.size()]]]);
        segments[uint64_t(std::min(a, b)) << 32 | std::max(a, b)] += a < b ? 1 : -1;
      }
    }
  }
  for (const auto& [key, balance] : segments)
    if (balance != 0)
      return Result<GyrusMesh>::fail("gyrus " + std::to_string(gyrus.id) + " (" + gyrus.name +
                                     "): its boundary faces do not close (the edge between nodes " +
                                     std::to_string(key >> 32) + " and " + std::to_string(key & 0xffffffffu) +
                                     " is walked " + std::to_string(std::abs(balance)) +
                                     " more times one way than the other)");
  return g;
}

template <class T>
void setFeatureValues(draco::PointAttribute* att, const std::vector<FeatureRows>& rows, int set) {
  for (size_t p = 0; p < rows.size(); ++p) {
    const T v = static_cast<T>(rows[p][set]);
    att->SetAttributeValue(draco::AttributeValueIndex(static_cast<uint32_t>(p)), &v);
  }
}

std::unique_ptr<draco::Mesh> dracoMesh(const GyrusMesh& g,
                                       const std::array<draco::DataType, kFeatureSets>& types,
                                       const ModelGlbOptions& options) {
  auto mesh = std::make_unique<draco::Mesh>();
  const uint32_t n = static_cast<uint32_t>(g.rows.size());
  mesh->set_num_points(n);
  for (const auto& t : g.triangles) {
    draco::Mesh::Face face;
    for (int c = 0; c < 3; ++c) face[c] = draco::PointIndex(t[c]);
    mesh->AddFace(face);
  }
  {
    draco::GeometryAttribute ga;
    ga.Init(draco::GeometryAttribute::POSITION, nullptr, 3, draco::DT_FLOAT32, false, 12, 0);
    const int id = mesh->AddAttribute(ga, true, n);
    draco::PointAttribute* att = mesh->attribute(id);
    for (uint32_t p = 0; p < n; ++p)
      att->SetAttributeValue(draco::AttributeValueIndex(p), &g.positions[3 * p]);
  }
  for (int k = 0; k < kFeatureSets; ++k) {
    draco::GeometryAttribute ga;
    ga.Init(draco::GeometryAttribute::GENERIC, nullptr, 1, types[k], false, draco::DataTypeLength(types[k]),
            0);
    const int id = mesh->AddAttribute(ga, true, n);
    draco::PointAttribute* att = mesh->attribute(id);
    if (types[k] == draco::DT_UINT8)
      setFeatureValues<uint8_t>(att, g.rows, k);
    else if (types[k] == draco::DT_UINT16)
      setFeatureValues<uint16_t>(att, g.rows, k);
    else
      setFeatureValues<float>(att, g.rows, k);
    // The glTF encoder names a generic attribute _FEATURE_ID_k after this entry and leaves it unquantized.
    auto metadata = std::make_unique<draco::AttributeMetadata>();
    metadata->AddEntryString("attribute_name", "_FEATURE_ID_" + std::to_string(k));
    mesh->AddAttributeMetadata(id, std::move(metadata));

    std::set<uint32_t> distinct;
    for (const FeatureRows& r : g.rows) distinct.insert(r[k]);
    auto features = std::make_unique<draco::MeshFeatures>();
    features->SetLabel(kFeatureLabels[k]);
    features->SetFeatureCount(static_cast<int>(distinct.size()));
    features->SetAttributeIndex(k);
    features->SetPropertyTableIndex(k);
    mesh->AddMeshFeatures(std::move(features));
  }
  mesh->SetCompressionEnabled(true);
  draco::DracoCompressionOptions& c = mesh->GetCompressionOptions();
  c.compression_level = options.compressionLevel;
  c.quantization_position.SetQuantizationBits(options.positionBits);
  return mesh;
}

// ---- EXT_structural_metadata: schema and tables -----------------------------------------------

using SchemaObject = draco::PropertyTable::Schema::Object;

SchemaObject schemaProperty(const std::string& name, const char* type, const char* componentType,
                            const std::string& description) {
  SchemaObject p(name);
  p.SetObjects().emplace_back("description", description);
  p.SetObjects().emplace_back("type", type);
  if (componentType) p.SetObjects().emplace_back("componentType", componentType);
  return p;
}

struct Column {
  std::string name;
  const char* type;           // SCALAR or STRING
  const char* componentType;  // UINT32, FLOAT64, or null for STRING
  std::string description;
  std::vector<uint32_t> u32;
  std::vector<double> f64;
  std::vector<std::string> strings;
};

struct Table {
  std::string name, className, description;
  int count = 0;
  std::vector<Column> columns;
};

template <class T>
std::vector<uint8_t> bytesOf(const std::vector<T>& v) {
  std::vector<uint8_t> b(v.size() * sizeof(T));
  if (!v.empty()) std::memcpy(b.data(), v.data(), b.size());
  return b;
}

std::vector<Table> tables(const HexModel& m) {
  std::vector<Table> out(4);
  Table& el = out[0];
  el = {"elements",
        "element",
        "A tricubic hexahedral finite element (HexModel::elements)",
        static_cast<int>(m.elements.size()),
        {}};
  el.columns = {
      {"id", "SCALAR", "UINT32", "Element id, 1..N (feature ID + 1)", {}, {}, {}},
      {"macro_element", "SCALAR", "UINT32", "Id of its macro element", {}, {}, {}},
      {"volume", "SCALAR", "FLOAT64", "Volume, mm^3", {}, {}, {}},
      {"scaled_jacobian", "SCALAR", "FLOAT64", "Scaled Jacobian of the 8 corners (Verdict)", {}, {}, {}},
      {"min_jacobian", "SCALAR", "FLOAT64", "Smallest sampled det(dx/d(a,b,c)), mm^3", {}, {}, {}}};
  for (const HexElement& e : m.elements) {
    el.columns[0].u32.push_back(static_cast<uint32_t>(e.id));
    el.columns[1].u32.push_back(static_cast<uint32_t>(e.macroElement));
    el.columns[2].f64.push_back(e.volume);
    el.columns[3].f64.push_back(e.scaledJacobian);
    el.columns[4].f64.push_back(e.minJacobian);
  }
  Table& me = out[1];
  me = {"macro_elements",
        "macro_element",
        "A hexahedral macro element (HexModel::macroElements)",
        static_cast<int>(m.macroElements.size()),
        {}};
  me.columns = {{"id", "SCALAR", "UINT32", "Macro element id, 1..M (feature ID + 1)", {}, {}, {}},
                {"name", "STRING", nullptr, "Macro element name", {}, {}, {}},
                {"gyrus", "SCALAR", "UINT32", "Id of its gyrus", {}, {}, {}}};
  for (const ModelMacroElement& x : m.macroElements) {
    me.columns[0].u32.push_back(static_cast<uint32_t>(x.id));
    me.columns[1].strings.push_back(x.name);
    me.columns[2].u32.push_back(static_cast<uint32_t>(x.gyrus));
  }
  Table& gy = out[2];
  gy = {"gyri", "gyrus", "A gyrus (HexModel::gyri; feature ID = row)", static_cast<int>(m.gyri.size()), {}};
  gy.columns = {{"id", "SCALAR", "UINT32", "Gyrus id (anatomy label key)", {}, {}, {}},
                {"name", "STRING", nullptr, "Gyrus name", {}, {}, {}},
                {"lobe", "SCALAR", "UINT32", "Id of its lobe", {}, {}, {}}};
  for (const ModelGyrus& x : m.gyri) {
    gy.columns[0].u32.push_back(static_cast<uint32_t>(x.id));
    gy.columns[1].strings.push_back(x.name);
    gy.columns[2].u32.push_back(static_cast<uint32_t>(x.lobe));
  }
  Table& lo = out[3];
  lo = {"lobes", "lobe", "A lobe (HexModel::lobes; feature ID = row)", static_cast<int>(m.lobes.size()), {}};
  lo.columns = {{"id", "SCALAR", "UINT32", "Lobe id", {}, {}, {}},
                {"name", "STRING", nullptr, "Lobe name", {}, {}, {}}};
  for (const ModelLobe& x : m.lobes) {
    lo.columns[0].u32.push_back(static_cast<uint32_t>(x.id));
    lo.columns[1].strings.push_back(x.name);
  }
  return out;
}

// A column's buffer view bytes (EXT_structural_metadata binary table format): values, and for
// strings the UINT32 offsets (count + 1) into the UTF-8 bytes.
struct ColumnBytes {
  std::vector<uint8_t> values, stringOffsets;
};

ColumnBytes columnBytes(const Column& c) {
  ColumnBytes b;
  if (std::string(c.type) == "STRING") {
    std::string all;
    std::vector<uint32_t> offsets = {0};
    for (const std::string& s : c.strings) {
      all += s;
      offsets.push_back(static_cast<uint32_t>(all.size()));
    }
    b.values.assign(all.begin(), all.end());
    b.stringOffsets = bytesOf(offsets);
  } else if (std::string(c.componentType) == "UINT32") {
    b.values = bytesOf(c.u32);
  } else {
    b.values = bytesOf(c.f64);
  }
  return b;
}

void setStructuralMetadata(draco::StructuralMetadata& sm, const std::vector<Table>& tabs) {
  draco::PropertyTable::Schema schema;
  std::vector<SchemaObject>& top = schema.json.SetObjects();
  top.emplace_back("id", "brainforest_model");
  top.emplace_back("name", "BrainForest finite-element model");
  SchemaObject classes("classes");
  for (const Table& t : tabs) {
    SchemaObject cls(t.className);
    cls.SetObjects().emplace_back("description", t.description);
    SchemaObject props("properties");
    for (const Column& c : t.columns)
      props.SetObjects().push_back(schemaProperty(c.name, c.type, c.componentType, c.description));
    cls.SetObjects().push_back(std::move(props));
    classes.SetObjects().push_back(std::move(cls));
  }
  top.push_back(std::move(classes));
  sm.SetPropertyTableSchema(schema);

  for (const Table& t : tabs) {
    auto table = std::make_unique<draco::PropertyTable>();
    table->SetName(t.name);
    table->SetClass(t.className);
    table->SetCount(t.count);
    for (const Column& c : t.columns) {
      auto p = std::make_unique<draco::PropertyTable::Property>();
      p->SetName(c.name);
      ColumnBytes b = columnBytes(c);
      p->GetData().data = std::move(b.values);
      if (!b.stringOffsets.empty()) {
        p->GetStringOffsets().data.data = std::move(b.stringOffsets);
        p->GetStringOffsets().type = "UINT32";
      }
      table->AddProperty(std::move(p));
    }
    sm.AddPropertyTable(std::move(table));
  }
}

// ---- self-check -------------------------------------------------------------------------------

uint32_t readU32(const std::string& b, size_t at) {
  uint32_t v;
  std::memcpy(&v, b.data() + at, 4);  // glb is little-endian, as is every target we build for
  return v;
}

void appendU32(std::string& b, uint32_t v) { b.append(reinterpret_cast<const char*>(&v), 4); }

// Draco's glTF encoder aligns buffer views to 4 bytes and pads the GLB chunks to 4;
// EXT_structural_metadata wants each view aligned to its component size (8 for FLOAT64) and
// both chunks padded to 8 ("Binary Data Storage").  So the BIN chunk is laid out again: every
// view copied to an 8-byte boundary, the property tables' views at their exact lengths
// (checked against the bytes we gave Draco); asset.generator names us.  `doc` and `bin` are the
// result's JSON and BIN chunk.
Result<std::string> relayout(const std::string& glb, const std::vector<Table>& tabs, nlohmann::json& doc,
                             std::string& bin) {
  using R = Result<std::string>;
  if (glb.size() < 28 || glb.compare(0, 4, "glTF") != 0 || readU32(glb, 16) != 0x4E4F534Au)
    return R::fail("glb: Draco wrote no glb");
  const size_t jsonLength = readU32(glb, 12);
  if (28 + jsonLength > glb.size() || readU32(glb, 20 + jsonLength + 4) != 0x004E4942u ||
      28 + jsonLength + readU32(glb, 20 + jsonLength) > glb.size())
    return R::fail("glb: Draco wrote no BIN chunk");
  doc = nlohmann::json::parse(glb.substr(20, jsonLength), nullptr, false);
  if (doc.is_discarded() || !doc.contains("bufferViews") || !doc["bufferViews"].is_array())
    return R::fail("glb: Draco wrote unreadable JSON");
  const std::string in = glb.substr(28 + jsonLength, readU32(glb, 20 + jsonLength));

  nlohmann::json& views = doc["bufferViews"];
  std::vector<const std::vector<uint8_t>*> exact(views.size(), nullptr);  // a property view's bytes
  std::deque<ColumnBytes> bytes;  // push_back keeps references to earlier elements valid
  const nlohmann::json& tables = doc["extensions"]["EXT_structural_metadata"]["propertyTables"];
  if (!tables.is_array() || tables.size() != tabs.size()) return R::fail("glb: Draco lost a property table");
  for (size_t t = 0; t < tabs.size(); ++t)
    for (const Column& c : tabs[t].columns) {
      const nlohmann::json& p = tables.at(t).at("properties").at(c.name);
      bytes.push_back(columnBytes(c));
      for (auto [key, data] : {std::pair{"values", &bytes.back().values},
                               std::pair{"stringOffsets", &bytes.back().stringOffsets}}) {
        if (data->empty()) continue;
        const size_t v = p.at(key).get<size_t>();
        if (v >= views.size()) return R::fail("glb: Draco wrote a bad buffer view index");
        exact[v] = data;
      }
    }
  bin.clear();
  for (size_t v = 0; v < views.size(); ++v) {
    const size_t offset = views[v].value("byteOffset", size_t(0)),
                 length = views[v].at("byteLength").get<size_t>();
    if (offset + length > in.size()) return R::fail("glb: Draco wrote a buffer view outside its buffer");
    size_t keep = length;
    if (exact[v]) {
      keep = exact[v]->size();
      if (keep > length || std::memcmp(in.data() + offset, exact[v]->data(), keep) != 0)
        return R::fail("glb: a property table column differs from what was written");
    }
    bin.resize((bin.size() + 7) / 8 * 8, '\0');
    views[v]["byteOffset"] = bin.size();
    views[v]["byteLength"] = keep;
    bin.append(in, offset, keep);
  }
  // The padding to 8 is part of the buffer: the validator warns about BIN chunk bytes beyond
  // buffer.byteLength rounded up to 4.
  bin.resize((bin.size() + 7) / 8 * 8, '\0');
  doc["buffers"] = nlohmann::json::array({nlohmann::json{{"byteLength", bin.size()}}});
  doc["asset"]["generator"] = "BrainForest model glb (libdraco glTF encoder)";

  std::string json = doc.dump();
  json.resize((json.size() + 7) / 8 * 8, ' ');
  std::string out = "glTF";
  appendU32(out, 2);
  appendU32(out, static_cast<uint32_t>(12 + 8 + json.size() + 8 + bin.size()));
  appendU32(out, static_cast<uint32_t>(json.size()));
  appendU32(out, 0x4E4F534Au);  // "JSON"
  out += json;
  appendU32(out, static_cast<uint32_t>(bin.size()));
  appendU32(out, 0x004E4942u);  // "BIN"
  out += bin;
  return out;
}

// Decodes the primitive of gyrus mesh `gi` of the glb and compares it with what was encoded.
Status checkPrimitive(const nlohmann::json& doc, const std::string& bin, size_t meshIndex, const GyrusMesh& g,
                      double positionBound, double& maxErr, const std::string& where) {
  const nlohmann::json& prim = doc.at("meshes").at(meshIndex).at("primitives").at(0);
  const nlohmann::json& ext = prim.at("extensions").at("KHR_draco_mesh_compression");
  const nlohmann::json& view = doc.at("bufferViews").at(ext.at("bufferView").get<size_t>());
  const size_t offset = view.value("byteOffset", size_t(0)), length = view.at("byteLength").get<size_t>();
  if (offset + length > bin.size()) return Status::fail(where + "Draco buffer view outside the BIN chunk");
  draco::DecoderBuffer in;
  in.Init(bin.data() + offset, length);
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&in);
  if (!decoded.ok()) return Status::fail(where + "Draco self-check: " + decoded.status().error_msg_string());
  const draco::Mesh& d = *decoded.value();
  if (d.num_faces() != g.triangles.size())
    return Status::fail(where + "Draco self-check: " + std::to_string(d.num_faces()) + " triangles, wrote " +
                        std::to_string(g.triangles.size()));
  const nlohmann::json& ids = ext.at("attributes");
  const draco::PointAttribute* pos = d.GetAttributeByUniqueId(ids.at("POSITION").get<uint32_t>());
  std::array<const draco::PointAttribute*, kFeatureSets> fid{};
  for (int k = 0; k < kFeatureSets; ++k) {
    const std::string name = "_FEATURE_ID_" + std::to_string(k);
    if (!ids.contains(name) || !prim.at("attributes").contains(name))
      return Status::fail(where + "Draco self-check: " + name + " not declared");
    fid[k] = d.GetAttributeByUniqueId(ids.at(name).get<uint32_t>());
    if (!fid[k]) return Status::fail(where + "Draco self-check: " + name + " lost");
  }
  if (!pos) return Status::fail(where + "Draco self-check: positions lost");
  // Triangles per feature-ID tuple must match, every triangle's corners must agree, and every
  // corner must lie within the bound of one of its element's nodes on the encoded faces.
  std::map<FeatureRows, long long> want, got;
  std::unordered_map<uint32_t, std::vector<uint32_t>> pointsOfElement;  // encoded points by element row
  for (uint32_t p = 0; p < g.rows.size(); ++p) pointsOfElement[g.rows[p][0]].push_back(p);
  for (const auto& t : g.triangles) ++want[g.rows[t[0]]];
  std::vector<char> checked(d.num_points(), 0);
  for (draco::FaceIndex f(0); f < d.num_faces(); ++f) {
    FeatureRows r0{};
    for (int c = 0; c < 3; ++c) {
      const draco::PointIndex p = d.face(f)[c];
      FeatureRows r{};
      for (int k = 0; k < kFeatureSets; ++k) {
        double v = -1;
        if (!fid[k]->ConvertValue<double>(fid[k]->mapped_index(p), 1, &v) || v < 0 || v != std::floor(v))
          return Status::fail(where + "Draco self-check: a feature ID does not decode to an integer");
        r[k] = static_cast<uint32_t>(v);
      }
      if (c == 0)
        r0 = r;
      else if (r != r0)
        return Status::fail(where + "Draco self-check: feature IDs differ within a triangle");
      if (checked[p.value()]) continue;
      checked[p.value()] = 1;
      auto it = pointsOfElement.find(r[0]);
      if (it == pointsOfElement.end())
        return Status::fail(where + "Draco self-check: element feature ID " + std::to_string(r[0]) +
                            " not written in this gyrus");
      float x[3];
      if (!pos->ConvertValue<float>(pos->mapped_index(p), 3, x))
        return Status::fail(where + "Draco self-check: unreadable position");
      double best = std::numeric_limits<double>::infinity();
      for (uint32_t q : it->second) {
        const auto& e = g.exact[q];
        best =
            std::min(best, std::max({std::abs(x[0] - e[0]), std::abs(x[1] - e[1]), std::abs(x[2] - e[2])}));
      }
      if (best > positionBound)
        return Status::fail(where + "Draco self-check: position error " + std::to_string(best) +
                            " mm above the bound " + std::to_string(positionBound) + " mm");
      maxErr = std::max(maxErr, best);
    }
    ++got[r0];
  }
  if (want != got)
    return Status::fail(where + "Draco self-check: triangles per element differ from the input's");
  return Status::ok();
}

Result<std::string> encode(const HexModel& m, const ModelGlbOptions& options, ModelGlbStats* stats) {
  using R = Result<std::string>;
  if (options.positionBits < 8 || options.positionBits > 30 || options.compressionLevel < 0 ||
      options.compressionLevel > 10)
    return R::fail("glb: options out of range (position bits 8..30, compression level 0..10)");
  auto rows = checkModel(m);
  if (!rows) return R::failFrom(rows);
  const std::array<draco::DataType, kFeatureSets> types = {
      featureType(m.elements.size()), featureType(m.macroElements.size()), featureType(m.gyri.size()),
      featureType(m.lobes.size())};
  ModelGlbStats local;
  draco::Scene scene;
  const draco::SceneNodeIndex root = scene.AddNode();
  scene.GetNode(root)->SetName(m.hemisphere);
  scene.AddRootNodeIndex(root);
  std::vector<GyrusMesh> meshes;  // in glTF mesh order
  std::vector<size_t> meshGyrus;  // its gyrus row
  for (size_t gi = 0; gi < m.gyri.size(); ++gi) {
    const ModelGyrus& gyrus = m.gyri[gi];
    const draco::SceneNodeIndex node = scene.AddNode();
    scene.GetNode(node)->SetName(gyrus.name);
    scene.GetNode(node)->AddParentIndex(root);
    scene.GetNode(root)->AddChildIndex(node);
    auto built = buildGyrusMesh(m, *rows, gyrus);
    if (!built) return R::failFrom(built);
    GyrusMesh g = std::move(*built);
    if (g.triangles.empty()) continue;  // a gyrus without elements: a node without a mesh
    local.boundaryFaces += g.faces;
    local.interGyrusFaces += g.interGyrusFaces;
    local.triangles += g.triangles.size();
    const draco::MeshIndex mi = scene.AddMesh(dracoMesh(g, types, options));
    const draco::MeshGroupIndex group = scene.AddMeshGroup();
    scene.GetMeshGroup(group)->SetName(gyrus.name);
    scene.GetMeshGroup(group)->AddMeshInstance(draco::MeshGroup::MeshInstance(mi, -1));
    scene.GetNode(node)->SetMeshGroupIndex(group);
    meshes.push_back(std::move(g));
    meshGyrus.push_back(gi);
  }
  if (meshes.empty()) return R::fail("model has no boundary faces (every face is interior)");
  const std::vector<Table> tabs = tables(m);
  setStructuralMetadata(scene.GetStructuralMetadata(), tabs);

  draco::EncoderBuffer buffer;
  draco::GltfEncoder encoder;
  const draco::Status st = encoder.EncodeToBuffer(scene, &buffer);
  if (!st.ok()) return R::fail("glb: Draco's glTF encoder failed: " + st.error_msg_string());
  nlohmann::json doc;
  std::string bin;
  auto glb = relayout(std::string(buffer.data(), buffer.size()), tabs, doc, bin);
  if (!glb) return glb;

  // Self-check: every primitive decodes to what was written.
  if (!doc.contains("meshes") || doc["meshes"].size() != meshes.size())
    return R::fail("glb: Draco wrote unexpected JSON");
  try {
    for (size_t i = 0; i < meshes.size(); ++i) {
      const ModelGyrus& gyrus = m.gyri[meshGyrus[i]];
      if (doc.at("meshes").at(i).value("name", std::string()) != gyrus.name)
        return R::fail("glb: mesh " + std::to_string(i) + " is not gyrus " + gyrus.name);
      double lo[3], hi[3];
      for (int c = 0; c < 3; ++c) lo[c] = std::numeric_limits<double>::infinity(), hi[c] = -lo[c];
      double maxAbs = 0;
      for (const auto& p : meshes[i].exact)
        for (int c = 0; c < 3; ++c) {
          lo[c] = std::min(lo[c], p[c]);
          hi[c] = std::max(hi[c], p[c]);
          maxAbs = std::max(maxAbs, std::abs(p[c]));
        }
      const double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
      const double bound = 0.5 * extent / ((1u << options.positionBits) - 1) * (1 + 1e-4) +
                           4 * std::numeric_limits<float>::epsilon() * maxAbs;
      local.positionBoundMm = std::max(local.positionBoundMm, bound);
      if (Status s = checkPrimitive(doc, bin, i, meshes[i], bound, local.maxPositionErrorMm,
                                    "gyrus \"" + gyrus.name + "\": ");
          !s)
        return R::fail(s.message());
    }
  } catch (const nlohmann::json::exception& e) {
    return R::fail(std::string("glb: Draco wrote unexpected JSON: ") + e.what());
  }
  local.bytes = glb->size();
  if (stats) *stats = local;
  return glb;
}

}  // namespace

Result<std::string> encodeModelGlb(const HexModel& model, const ModelGlbOptions& options,
                                   ModelGlbStats* stats) {
  try {
    return encode(model, options, stats);
  } catch (const std::exception& e) {
    return Result<std::string>::fail(std::string("glb: ") + e.what());
  }
}

Status writeModelGlb(const std::string& path, const HexModel& model, const ModelGlbOptions& options,
                     ModelGlbStats* stats) {
  auto bytes = encodeModelGlb(model, options, stats);
  if (!bytes) return Status::fail(path + ": " + bytes.message());
  return writeFileAtomic(path, *bytes);
}

}  // namespace bf::io
