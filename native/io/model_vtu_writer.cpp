// The model as VTK XML UnstructuredGrid of Lagrange hexahedra (header: io/model_vtu_writer.h).
#include "io/model_vtu_writer.h"

#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>
#include <vector>

#include "io/file_io.h"

namespace bf::io {

// The appended block is the in-memory representation of the values.
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "model.vtu is written little endian from memory");

namespace {

constexpr int kVtkLagrangeHexahedron = 72;

std::array<int, 64> buildVtkOrder() {
  std::array<int, 64> order{};
  int n = 0;
  auto put = [&](int a, int b, int c) { order[n++] = a + 4 * b + 16 * c; };
  // Corners, VTK hexahedron order.
  for (int c : {0, 3})
    for (const auto& ab : {std::array<int, 2>{0, 0}, {3, 0}, {3, 3}, {0, 3}}) put(ab[0], ab[1], c);
  // Edges of the faces k = 0 and k = 1: around the face, but every edge runs
  // along increasing i or j (not around the loop).
  for (int c : {0, 3}) {
    for (int a : {1, 2}) put(a, 0, c);
    for (int b : {1, 2}) put(3, b, c);
    for (int a : {1, 2}) put(a, 3, c);
    for (int b : {1, 2}) put(0, b, c);
  }
  for (const auto& ab : {std::array<int, 2>{0, 0}, {3, 0}, {3, 3}, {0, 3}})
    for (int c : {1, 2}) put(ab[0], ab[1], c);
  // Faces: i-normal, j-normal, k-normal, each low then high.
  for (int a : {0, 3})
    for (int c : {1, 2})
      for (int b : {1, 2}) put(a, b, c);
  for (int b : {0, 3})
    for (int c : {1, 2})
      for (int a : {1, 2}) put(a, b, c);
  for (int c : {0, 3})
    for (int b : {1, 2})
      for (int a : {1, 2}) put(a, b, c);
  for (int c : {1, 2})
    for (int b : {1, 2})
      for (int a : {1, 2}) put(a, b, c);
  return order;
}

// One appended array: its XML element (with its offset into the block) and its bytes.
class AppendedData {
 public:
  template <class T>
  void add(std::string& xml, const char* name, const char* type, int components,
           const std::vector<T>& values) {
    static_assert(std::is_arithmetic_v<T>);
    xml += "        <DataArray type=\"";
    xml += type;
    xml += "\" Name=\"";
    xml += name;
    xml += "\" NumberOfComponents=\"" + std::to_string(components) + "\" format=\"appended\" offset=\"" +
           std::to_string(block_.size()) + "\"/>\n";
    const std::uint64_t bytes = values.size() * sizeof(T);
    append(&bytes, sizeof bytes);
    append(values.data(), bytes);
  }
  const std::string& block() const { return block_; }

 private:
  void append(const void* data, size_t bytes) {
    const size_t at = block_.size();
    block_.resize(at + bytes);
    if (bytes) std::memcpy(&block_[at], data, bytes);
  }
  std::string block_;
};

}  // namespace

const std::array<int, 64>& vtkLagrangeHexOrder() {
  static const std::array<int, 64> order = buildVtkOrder();
  return order;
}

Status writeModelVtu(const std::string& path, const HexModel& model) {
  const size_t cells = model.elements.size();
  if (cells * 64 > static_cast<size_t>(std::numeric_limits<std::int32_t>::max()))
    return Status::fail(path + ": " + std::to_string(cells) + " elements are too many for Int32 offsets");
  const std::array<int, 64>& order = vtkLagrangeHexOrder();

  std::vector<double> points;
  points.reserve(3 * model.nodes.size());
  for (const Eigen::Vector3d& x : model.nodes) points.insert(points.end(), {x.x(), x.y(), x.z()});

  std::vector<std::int32_t> connectivity, offsets, lobe, gyrus, macro, id;
  std::vector<std::uint8_t> types(cells, kVtkLagrangeHexahedron);
  std::vector<double> scaledJacobian, volume;
  connectivity.reserve(64 * cells);
  for (const HexElement& e : model.elements) {
    for (int k : order) {
      const int node = e.nodes[k];
      if (node < 0 || static_cast<size_t>(node) >= model.nodes.size())
        return Status::fail(path + ": element " + std::to_string(e.id) + " refers to node " +
                            std::to_string(node) + " of " + std::to_string(model.nodes.size()));
      connectivity.push_back(node);
    }
    offsets.push_back(static_cast<std::int32_t>(connectivity.size()));
    lobe.push_back(e.lobe);
    gyrus.push_back(e.gyrus);
    macro.push_back(e.macroElement);
    id.push_back(e.id);
    scaledJacobian.push_back(e.scaledJacobian);
    volume.push_back(e.volume);
  }

  AppendedData data;
  std::string xml =
      "<?xml version=\"1.0\"?>\n"
      "<!-- BrainForest finite-element model (" +
      model.hemisphere +
      " hemisphere): tricubic Lagrange hexahedra -->\n"
      "<VTKFile type=\"UnstructuredGrid\" version=\"2.1\" byte_order=\"LittleEndian\" "
      "header_type=\"UInt64\">\n"
      "  <UnstructuredGrid>\n"
      "    <Piece NumberOfPoints=\"" +
      std::to_string(model.nodes.size()) + "\" NumberOfCells=\"" + std::to_string(cells) +
      "\">\n"
      "      <Points>\n";
  data.add(xml, "Points", "Float64", 3, points);
  xml += "      </Points>\n      <Cells>\n";
  data.add(xml, "connectivity", "Int32", 1, connectivity);
  data.add(xml, "offsets", "Int32", 1, offsets);
  data.add(xml, "types", "UInt8", 1, types);
  xml += "      </Cells>\n      <CellData Scalars=\"gyrus\">\n";
  data.add(xml, "lobe", "Int32", 1, lobe);
  data.add(xml, "gyrus", "Int32", 1, gyrus);
  data.add(xml, "macro_element", "Int32", 1, macro);
  data.add(xml, "element", "Int32", 1, id);
  data.add(xml, "scaled_jacobian", "Float64", 1, scaledJacobian);
  data.add(xml, "volume", "Float64", 1, volume);
  xml += "      </CellData>\n    </Piece>\n  </UnstructuredGrid>\n  <AppendedData encoding=\"raw\">\n   _";
  xml += data.block();
  xml += "\n  </AppendedData>\n</VTKFile>\n";
  return writeFileAtomic(path, xml);
}

}  // namespace bf::io
