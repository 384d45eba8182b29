// The model as a Gmsh MSH 4.1 mesh of 64-node hexahedra (header: io/model_msh_writer.h).
#include "io/model_msh_writer.h"

#include <algorithm>
#include <charconv>
#include <limits>
#include <map>
#include <vector>

#include "io/file_io.h"

namespace bf::io {

namespace {

constexpr int kGmshHex64 = 92;

// Lattice position (a, b, c) of Gmsh hexahedron vertex v.
constexpr std::array<std::array<int, 3>, 8> kVertex = {
    {{0, 0, 0}, {3, 0, 0}, {3, 3, 0}, {0, 3, 0}, {0, 0, 3}, {3, 0, 3}, {3, 3, 3}, {0, 3, 3}}};
constexpr std::array<std::array<int, 2>, 12> kEdges = {
    {{0, 1}, {0, 3}, {0, 4}, {1, 2}, {1, 5}, {2, 3}, {2, 6}, {3, 7}, {4, 5}, {4, 7}, {5, 6}, {6, 7}}};
constexpr std::array<std::array<int, 4>, 6> kFaces = {
    {{0, 3, 2, 1}, {0, 1, 5, 4}, {0, 4, 7, 3}, {1, 2, 6, 5}, {2, 3, 7, 6}, {4, 5, 6, 7}}};

std::array<int, 64> buildGmshOrder() {
  std::array<int, 64> order{};
  int n = 0;
  auto put = [&](const std::array<int, 3>& p) { order[n++] = p[0] + 4 * p[1] + 16 * p[2]; };
  // A vertex coordinate moved one lattice step inwards: the interior nodes of a
  // face or of the volume form the first-order element next to its vertices.
  auto inward = [](int x) { return x == 0 ? 1 : 2; };
  for (const auto& v : kVertex) put(v);
  for (const auto& e : kEdges)
    for (int t : {1, 2}) {
      std::array<int, 3> p;
      for (int d = 0; d < 3; ++d) p[d] = kVertex[e[0]][d] + (kVertex[e[1]][d] - kVertex[e[0]][d]) * t / 3;
      put(p);
    }
  for (const auto& f : kFaces)
    for (int v : f) {
      std::array<int, 3> p = kVertex[v];
      for (int d = 0; d < 3; ++d) {
        const bool fixed = kVertex[f[0]][d] == kVertex[f[1]][d] && kVertex[f[0]][d] == kVertex[f[2]][d];
        if (!fixed) p[d] = inward(p[d]);
      }
      put(p);
    }
  for (const auto& v : kVertex) put({inward(v[0]), inward(v[1]), inward(v[2])});
  return order;
}

template <class T>
void appendNumber(std::string& out, T value) {
  char buffer[32];
  const auto r = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, r.ptr);
}

}  // namespace

const std::array<int, 64>& gmshHex64Order() {
  static const std::array<int, 64> order = buildGmshOrder();
  return order;
}

Status writeModelMsh(const std::string& path, const HexModel& model) {
  std::map<int, size_t> gyrusIndex;
  for (size_t g = 0; g < model.gyri.size(); ++g) gyrusIndex[model.gyri[g].id] = g;
  const size_t entities = model.gyri.size();

  // Per gyrus: its elements and the nodes classified on it.
  std::vector<std::vector<const HexElement*>> elementsOf(entities);
  std::vector<int> owner(model.nodes.size(), -1);  // gyrus index, -1: in no element
  for (const HexElement& e : model.elements) {
    const auto g = gyrusIndex.find(e.gyrus);
    if (g == gyrusIndex.end())
      return Status::fail(path + ": element " + std::to_string(e.id) + " is in gyrus " +
                          std::to_string(e.gyrus) + ", which the model does not list");
    elementsOf[g->second].push_back(&e);
    for (int node : e.nodes) {
      if (node < 0 || static_cast<size_t>(node) >= model.nodes.size())
        return Status::fail(path + ": element " + std::to_string(e.id) + " refers to node " +
                            std::to_string(node) + " of " + std::to_string(model.nodes.size()));
      // Lowest gyrus id, not first seen: the file does not depend on element order.
      int& o = owner[node];
      if (o < 0 || model.gyri[g->second].id < model.gyri[o].id) o = static_cast<int>(g->second);
    }
  }
  std::vector<std::vector<int>> nodesOf(entities);
  for (size_t p = 0; p < owner.size(); ++p)
    if (owner[p] >= 0) nodesOf[owner[p]].push_back(static_cast<int>(p));

  std::string out;
  out.reserve(model.nodes.size() * 64 + model.elements.size() * 64 * 8 + 4096);
  out += "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";

  out += "$PhysicalNames\n" + std::to_string(entities) + "\n";
  for (const ModelGyrus& g : model.gyri) {
    std::string name = g.name;
    std::replace(name.begin(), name.end(), '"', '\'');  // MSH names are quoted, with no escape
    out += "3 " + std::to_string(g.id) + " \"" + name + "\"\n";
  }
  out += "$EndPhysicalNames\n";

  out += "$Entities\n0 0 0 " + std::to_string(entities) + "\n";
  for (size_t g = 0; g < entities; ++g) {
    Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
    bool first = true;
    for (const HexElement* e : elementsOf[g])
      for (int node : e->nodes) {
        const Eigen::Vector3d& x = model.nodes[node];
        lo = first ? x : lo.cwiseMin(x);
        hi = first ? x : hi.cwiseMax(x);
        first = false;
      }
    const std::string tag = std::to_string(model.gyri[g].id);
    out += tag;
    for (double v : {lo.x(), lo.y(), lo.z(), hi.x(), hi.y(), hi.z()}) {
      out += ' ';
      appendNumber(out, v);
    }
    out += " 1 " + tag + " 0\n";
  }
  out += "$EndEntities\n";

  size_t nodeBlocks = 0, nodeCount = 0;
  int minNode = std::numeric_limits<int>::max(), maxNode = 0;
  for (const auto& nodes : nodesOf)
    if (!nodes.empty()) {
      ++nodeBlocks;
      nodeCount += nodes.size();
      minNode = std::min(minNode, nodes.front() + 1);
      maxNode = std::max(maxNode, nodes.back() + 1);
    }
  if (!nodeCount) minNode = 0;
  out += "$Nodes\n" + std::to_string(nodeBlocks) + " " + std::to_string(nodeCount) + " " +
         std::to_string(minNode) + " " + std::to_string(maxNode) + "\n";
  for (size_t g = 0; g < entities; ++g) {
    if (nodesOf[g].empty()) continue;
    out += "3 " + std::to_string(model.gyri[g].id) + " 0 " + std::to_string(nodesOf[g].size()) + "\n";
    for (int p : nodesOf[g]) {
      appendNumber(out, p + 1);
      out += '\n';
    }
    for (int p : nodesOf[g]) {
      const Eigen::Vector3d& x = model.nodes[p];
      appendNumber(out, x.x());
      out += ' ';
      appendNumber(out, x.y());
      out += ' ';
      appendNumber(out, x.z());
      out += '\n';
    }
  }
  out += "$EndNodes\n";

  size_t elementBlocks = 0;
  int minElement = std::numeric_limits<int>::max(), maxElement = 0;
  for (const auto& elements : elementsOf)
    if (!elements.empty()) ++elementBlocks;
  for (const HexElement& e : model.elements) {
    minElement = std::min(minElement, e.id);
    maxElement = std::max(maxElement, e.id);
  }
  if (model.elements.empty()) minElement = 0;
  const std::array<int, 64>& order = gmshHex64Order();
  out += "$Elements\n" + std::to_string(elementBlocks) + " " + std::to_string(model.elements.size()) + " " +
         std::to_string(minElement) + " " + std::to_string(maxElement) + "\n";
  for (size_t g = 0; g < entities; ++g) {
    if (elementsOf[g].empty()) continue;
    out += "3 " + std::to_string(model.gyri[g].id) + " " + std::to_string(kGmshHex64) + " " +
           std::to_string(elementsOf[g].size()) + "\n";
    for (const HexElement* e : elementsOf[g]) {
      appendNumber(out, e->id);
      for (int k : order) {
        out += ' ';
        appendNumber(out, e->nodes[k] + 1);
      }
      out += '\n';
    }
  }
  out += "$EndElements\n";
  return writeFileAtomic(path, out);
}

}  // namespace bf::io
