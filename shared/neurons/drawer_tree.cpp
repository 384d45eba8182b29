// The drawer tree in memory (neurons/drawer_tree.h; docs/formats.md "Drawer tree").  Cells are grouped by
// the element of their soma with a counting sort (stable: a drawer lists its cells in input order), each
// drawer's SWC text is made on its own core, and index.json counts every level of the hierarchy.
#include "neurons/drawer_tree.h"

#include <charconv>
#include <cstdio>
#include <map>

#include "core/double_text.h"
#include "core/parallel.h"

namespace bf {
namespace {

std::string number(double d) {
  std::string s;
  appendDouble(s, d);
  return s;
}

// "a/fe-000345.swc" -> "a/fe-000345.local.csv".
std::string localPath(const std::string& swc) { return swc.substr(0, swc.size() - 4) + ".local.csv"; }

struct Level {
  long long cells = 0, elements = 0;
};

}  // namespace

std::string drawerName(const std::string& name) {
  std::string out = name.empty() ? std::string("_") : name;
  for (char& c : out) {
    const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      c == '.' || c == '_' || c == '-';
    if (!keep) c = '_';
  }
  if (out == "." || out == "..") out = "_";
  return out;
}

std::string drawerFileName(int element) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "fe-%06d.swc", element);
  return buf;
}

DrawerTree buildDrawerTree(const HexModel& model, const std::vector<DrawerCell>& cells,
                           const std::vector<std::string>& sources, Json index) {
  DrawerTree tree;
  const size_t E = model.elements.size();
  std::map<int, const ModelLobe*> lobes;
  std::map<int, const ModelGyrus*> gyri;
  for (const ModelLobe& l : model.lobes) lobes[l.id] = &l;
  for (const ModelGyrus& g : model.gyri) gyri[g.id] = &g;
  auto lobeName = [&](int id) { return lobes.count(id) ? lobes[id]->name : "lobe_" + std::to_string(id); };
  auto gyrusName = [&](int id) { return gyri.count(id) ? gyri[id]->name : "gyrus_" + std::to_string(id); };

  // Counting sort by element (0: outside).
  std::vector<size_t> start(E + 2, 0);
  for (const DrawerCell& c : cells) {
    const int e = c.soma.element >= 1 && static_cast<size_t>(c.soma.element) <= E ? c.soma.element : 0;
    ++start[e + 1];
    tree.points += static_cast<long long>(c.cell.points.size());
  }
  for (size_t e = 1; e < start.size(); ++e) start[e] += start[e - 1];
  std::vector<size_t> order(cells.size()), fill(start.begin(), start.end() - 1);
  for (size_t i = 0; i < cells.size(); ++i) {
    const int e = cells[i].soma.element >= 1 && static_cast<size_t>(cells[i].soma.element) <= E
                      ? cells[i].soma.element
                      : 0;
    order[fill[e]++] = i;
  }
  tree.outside = static_cast<long long>(start[1]);
  tree.assigned = static_cast<long long>(cells.size()) - tree.outside;

  std::vector<int> used;  // elements with a drawer, in id order
  for (size_t e = 1; e <= E; ++e)
    if (start[e + 1] > start[e]) used.push_back(static_cast<int>(e));
  std::vector<std::string> paths(used.size()), texts(used.size()), locals(used.size());
  parallelFor(used.size(), [&](size_t k) {
    const HexElement& el = model.elements[used[k] - 1];
    const ModelMacroElement& me = model.macroElements[el.macroElement - 1];
    paths[k] = drawerName(lobeName(el.lobe)) + "/" + drawerName(gyrusName(el.gyrus)) + "/" +
               drawerName(me.name) + "/" + drawerFileName(el.id);
    const size_t b = start[used[k]], n = start[used[k] + 1] - b;
    std::string& out = texts[k];
    size_t points = 0;
    for (size_t j = 0; j < n; ++j) points += cells[order[b + j]].cell.points.size();
    out.reserve(points * 64 + n * 96 + 512);
    out += "# BrainForest drawer: element " + std::to_string(el.id) + ", macro element " +
           std::to_string(me.id) + " (" + me.name + "), gyrus " + std::to_string(el.gyrus) + " (" +
           gyrusName(el.gyrus) + "), lobe " + std::to_string(el.lobe) + " (" + lobeName(el.lobe) + ")\n";
    out += "# units: mm, world coordinates (RAS) of the model; template cells are in um\n";
    out += "# cells: " + std::to_string(n) + "\n";
    // The header lists every cell before the points (SWC readers keep only full-line comments, in order).
    for (size_t j = 0; j < n; ++j) {
      const DrawerCell& c = cells[order[b + j]];
      out += "# cell ";
      out += std::to_string(j + 1);
      out += ": soma (u,v,w) ";
      for (int a = 0; a < 3; ++a) {
        out += number(c.soma.local[a]);
        out += ' ';
      }
      out += "from ";
      out += c.source >= 0 && static_cast<size_t>(c.source) < sources.size() ? sources[c.source] : "?";
      out += " cell ";
      out += std::to_string(c.sourceCell);
      out += '\n';
    }
    long long id = 1;
    bool local = false;
    for (size_t j = 0; j < n; ++j) {
      const SwcCell& cell = cells[order[b + j]].cell;
      appendSwcCell(out, cell, id);
      id += static_cast<long long>(cell.points.size());
      local |= !cells[order[b + j]].pointLocations.empty();
    }
    if (!local) return;
    // The points' own elements and (u, v, w), by the drawer's point ids.
    std::string& csv = locals[k];
    csv.reserve(points * 72 + 32);
    csv += "cell,id,element,u,v,w\n";
    id = 1;
    for (size_t j = 0; j < n; ++j) {
      const DrawerCell& c = cells[order[b + j]];
      for (size_t i = 0; i < c.cell.points.size(); ++i, ++id) {
        csv += std::to_string(j + 1);
        csv += ',';
        csv += std::to_string(id);
        csv += ',';
        const Location* l = i < c.pointLocations.size() ? &c.pointLocations[i] : nullptr;
        if (!l || l->element <= 0) {
          csv += "-1,,,\n";
          continue;
        }
        csv += std::to_string(l->element);
        for (int a = 0; a < 3; ++a) {
          csv += ',';
          csv += number(l->local[a]);
        }
        csv += '\n';
      }
    }
  });

  // index.json: the counts per level and the list of drawer files.
  std::map<int, Level> perLobe, perGyrus, perMe;
  Json elements = Json::array();
  for (size_t k = 0; k < used.size(); ++k) {
    const HexElement& el = model.elements[used[k] - 1];
    const long long n = static_cast<long long>(start[used[k] + 1] - start[used[k]]);
    for (auto* level : {&perLobe[el.lobe], &perGyrus[el.gyrus], &perMe[el.macroElement]}) {
      level->cells += n;
      level->elements += 1;
    }
    Json entry = Json::object()
                     .set("id", el.id)
                     .set("macro_element", el.macroElement)
                     .set("file", paths[k])
                     .set("cells", n);
    if (!locals[k].empty()) entry.set("local_file", localPath(paths[k]));
    elements.push(std::move(entry));
  }
  Json lobeList = Json::array(), gyrusList = Json::array(), meList = Json::array();
  for (const ModelLobe& l : model.lobes) {
    const Level v = perLobe.count(l.id) ? perLobe[l.id] : Level();
    lobeList.push(Json::object()
                      .set("id", l.id)
                      .set("name", l.name)
                      .set("folder", drawerName(l.name))
                      .set("cells", v.cells)
                      .set("elements", v.elements));
  }
  for (const ModelGyrus& g : model.gyri) {
    const Level v = perGyrus.count(g.id) ? perGyrus[g.id] : Level();
    gyrusList.push(Json::object()
                       .set("id", g.id)
                       .set("name", g.name)
                       .set("lobe", g.lobe)
                       .set("folder", drawerName(lobeName(g.lobe)) + "/" + drawerName(g.name))
                       .set("cells", v.cells)
                       .set("elements", v.elements));
  }
  for (const ModelMacroElement& me : model.macroElements) {
    const Level v = perMe.count(me.id) ? perMe[me.id] : Level();
    meList.push(Json::object()
                    .set("id", me.id)
                    .set("name", me.name)
                    .set("gyrus", me.gyrus)
                    .set("folder", drawerName(lobeName(me.lobe)) + "/" + drawerName(gyrusName(me.gyrus)) +
                                       "/" + drawerName(me.name))
                    .set("cells", v.cells)
                    .set("elements", v.elements));
  }
  Json outside = Json::array();
  for (size_t j = 0; j < start[1]; ++j) {
    const DrawerCell& c = cells[order[j]];
    const Eigen::Vector3d& x =
        c.cell.points.empty() ? Eigen::Vector3d::Zero().eval() : c.cell.points[0].position;
    outside.push(Json::object()
                     .set("source", c.source >= 0 && static_cast<size_t>(c.source) < sources.size()
                                        ? sources[c.source]
                                        : "?")
                     .set("cell", c.sourceCell)
                     .set("soma_mm", Json::numbers(x.data(), x.data() + 3)));
  }
  Json head = Json::object().set("format", "brainforest-drawers").set("version", 1).set("units", "mm");
  if (index.isObject())
    for (auto& [key, value] : index.asObject()) head.set(key, value);
  head.set("cells", static_cast<long long>(cells.size()))
      .set("assigned", tree.assigned)
      .set("outside", tree.outside)
      .set("points", tree.points)
      .set("lobes", std::move(lobeList))
      .set("gyri", std::move(gyrusList))
      .set("macro_elements", std::move(meList))
      .set("elements", std::move(elements))
      .set("outside_cells", std::move(outside));
  tree.files.reserve(used.size() + 1);
  for (size_t k = 0; k < used.size(); ++k) {
    if (!locals[k].empty()) tree.files.emplace_back(localPath(paths[k]), std::move(locals[k]));
    tree.files.emplace_back(std::move(paths[k]), std::move(texts[k]));
  }
  tree.files.emplace_back("index.json", head.dump(1));
  tree.index = std::move(head);
  return tree;
}

}  // namespace bf
