// One numbering of the slabs' vertices (see slab_set.h).
#include "reconstruct/slab_set.h"

#include <algorithm>
#include <unordered_map>
#include <utility>

namespace bf {
namespace {

struct TripleHash {
  size_t operator()(const std::array<int, 3>& t) const {
    return (static_cast<size_t>(t[0]) * 73856093u) ^ (static_cast<size_t>(t[1]) * 19349663u) ^
           (static_cast<size_t>(t[2]) * 83492791u);
  }
};

}  // namespace

void SlabSet::addSection(SectionMesh&& mesh) {
  const int k = sectionCount();
  base.push_back(static_cast<int>(position.size()));
  for (const auto& p : mesh.points) {
    position.emplace_back(p.x(), p.y(), mesh.offset);
    section.push_back(k);
  }
  sections.push_back(std::move(mesh));
}

void SlabSet::join(std::vector<std::array<int, 3>>& faces, std::vector<std::array<int, 4>>& tets,
                   const std::vector<Eigen::Vector3d>& points, int firstNewId) {
  const int shift = static_cast<int>(position.size()) - firstNewId;
  for (auto& f : faces)
    for (int& g : f)
      if (g >= firstNewId) g += shift;
  for (auto& t : tets)
    for (int& g : t)
      if (g >= firstNewId) g += shift;
  position.insert(position.end(), points.begin(), points.end());
  section.insert(section.end(), points.size(), -1);
}

void SlabSet::install(int k, PrismSlab& prism, int firstNewId) {
  join(prism.faces, prism.tets, prism.newPoints, firstNewId);
  slabs[k].faces = std::move(prism.faces);
  slabs[k].tets = std::move(prism.tets);
  slabs[k].prism = true;
  slabs[k].strips = std::move(prism.strips);
}

std::vector<char> SlabSet::cancelledFaces(const std::vector<std::array<int, 3>>& faces) const {
  std::unordered_map<std::array<int, 3>, int, TripleHash> seen;
  std::vector<char> drop(faces.size(), 0);
  for (size_t f = 0; f < faces.size(); ++f) {
    auto key = faces[f];
    if (section[key[0]] < 0 || section[key[0]] != section[key[1]] || section[key[0]] != section[key[2]])
      continue;
    std::sort(key.begin(), key.end());
    auto [it, fresh] = seen.emplace(key, static_cast<int>(f));
    if (!fresh && !drop[it->second]) {
      drop[it->second] = 1;
      drop[f] = 1;
    }
  }
  return drop;
}

}  // namespace bf
