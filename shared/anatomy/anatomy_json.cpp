// anatomy.json writing and validating reading (see anatomy_json.h).  The
// reader checks the document in the order a reader of the file would look:
// each entry's own fields first, then the references between entries (ids,
// lobes, neighbours, boundaries), so that the first error reported is the
// most local one.
#include "anatomy/anatomy_json.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <map>
#include <set>
#include <utility>

namespace bf {
namespace {

constexpr const char* kFormat = "brainforest-anatomy";
constexpr int kVersion = 1;

// The lobe groups of the neocortex (AAL's thousands digit; volume/label_table.h).
const std::pair<int, const char*> kNeocorticalGroups[] = {{2, "frontal"},   {3, "insula"},   {4, "limbic"},
                                                          {5, "occipital"}, {6, "parietal"}, {8, "temporal"}};

Json point(const Eigen::Vector3d& p) { return Json::numbers(p.data(), p.data() + 3); }

Json polyline(const Polyline3& line) {
  Json a = Json::array();
  for (const auto& p : line) a.push(point(p));
  return a;
}

Json pialWhite(Json pial, Json white) {
  Json j = Json::object();
  j.set("pial", std::move(pial)).set("white", std::move(white));
  return j;
}

Json ints(const std::vector<int>& v) { return Json::numbers(v.begin(), v.end()); }

const char* typeName(const Json& v) {
  switch (v.type()) {
    case Json::Type::Null:
      return "null";
    case Json::Type::Bool:
      return "a boolean";
    case Json::Type::Number:
      return "a number";
    case Json::Type::String:
      return "a string";
    case Json::Type::Array:
      return "an array";
    case Json::Type::Object:
      return "an object";
  }
  return "?";
}

std::string numberText(double d) { return std::isfinite(d) ? formatNumber(d) : "a non-finite number"; }

// Field readers: each returns false after recording the first error, which
// names the place ("gyri[3].lobe") and the problem.
class Reader {
 public:
  const std::string& error() const { return error_; }

  bool fail(const std::string& where, const std::string& what) {
    if (error_.empty()) error_ = (where.empty() ? std::string("document") : where) + ": " + what;
    return false;
  }

  // The member `key` of the object at `where`, of the given type.
  const Json* member(const Json& object, const std::string& where, const char* key, Json::Type type,
                     const char* expected) {
    const Json* v = object.find(key);
    if (!v) {
      fail(where, std::string("missing \"") + key + "\"");
      return nullptr;
    }
    if (v->type() != type) {
      fail(at(where, key), std::string("expected ") + expected + ", got " + typeName(*v));
      return nullptr;
    }
    return v;
  }
  const Json* object(const Json& o, const std::string& where, const char* key) {
    return member(o, where, key, Json::Type::Object, "an object");
  }
  const Json* array(const Json& o, const std::string& where, const char* key) {
    return member(o, where, key, Json::Type::Array, "an array");
  }

  bool string(const Json& o, const std::string& where, const char* key, std::string& out) {
    const Json* v = member(o, where, key, Json::Type::String, "a string");
    if (!v) return false;
    out = v->asString();
    return true;
  }

  bool boolean(const Json& o, const std::string& where, const char* key, bool& out) {
    const Json* v = member(o, where, key, Json::Type::Bool, "true or false");
    if (!v) return false;
    out = v->asBool();
    return true;
  }

  bool integer(const Json& v, const std::string& where, int& out) {
    if (!v.isNumber()) return fail(where, std::string("expected an integer, got ") + typeName(v));
    const double d = v.asNumber();
    if (!std::isfinite(d) || d != std::floor(d) || d < INT_MIN || d > INT_MAX)
      return fail(where, "expected an integer, got " + numberText(d));
    out = static_cast<int>(d);
    return true;
  }
  bool integer(const Json& o, const std::string& where, const char* key, int& out) {
    const Json* v = o.find(key);
    if (!v) return fail(where, std::string("missing \"") + key + "\"");
    return integer(*v, at(where, key), out);
  }

  bool integers(const Json& o, const std::string& where, const char* key, std::vector<int>& out) {
    const Json* a = array(o, where, key);
    if (!a) return false;
    out.resize(a->size());
    for (size_t i = 0; i < a->size(); ++i)
      if (!integer((*a)[i], index(at(where, key), i), out[i])) return false;
    return true;
  }

  bool nonNegative(const Json& o, const std::string& where, const char* key, double& out) {
    const Json* v = o.find(key);
    if (!v) return fail(where, std::string("missing \"") + key + "\"");
    if (!v->isNumber()) return fail(at(where, key), std::string("expected a number, got ") + typeName(*v));
    out = v->asNumber();
    if (!std::isfinite(out) || out < 0)
      return fail(at(where, key), numberText(out) + " is not a finite number >= 0");
    return true;
  }

  bool finite(const Json& o, const std::string& where, const char* key, double& out) {
    const Json* v = o.find(key);
    if (!v) return fail(where, std::string("missing \"") + key + "\"");
    if (!v->isNumber()) return fail(at(where, key), std::string("expected a number, got ") + typeName(*v));
    out = v->asNumber();
    if (!std::isfinite(out)) return fail(at(where, key), "not a finite number");
    return true;
  }

  // {"pial": a, "white": b}, both finite and >= 0.
  bool nonNegativePair(const Json& o, const std::string& where, const char* key, double& pial,
                       double& white) {
    const Json* p = object(o, where, key);
    return p && nonNegative(*p, at(where, key), "pial", pial) &&
           nonNegative(*p, at(where, key), "white", white);
  }

  bool polyline(const Json& o, const std::string& where, const char* key, Polyline3& out) {
    const Json* a = array(o, where, key);
    if (!a) return false;
    const std::string here = at(where, key);
    out.resize(a->size());
    for (size_t i = 0; i < a->size(); ++i) {
      const Json& p = (*a)[i];
      if (!p.isArray() || p.size() != 3)
        return fail(index(here, i),
                    std::string("expected [x, y, z], got ") +
                        (p.isArray() ? "an array of " + std::to_string(p.size()) : typeName(p)));
      for (int k = 0; k < 3; ++k) {
        if (!p[k].isNumber() || !std::isfinite(p[k].asNumber()))
          return fail(index(here, i), std::string("coordinate ") + "xyz"[k] + " is not a finite number");
        out[i][k] = p[k].asNumber();
      }
    }
    return true;
  }

  // {"pial": [...], "white": [...]}.
  bool polylinePair(const Json& o, const std::string& where, const char* key, Polyline3& pial,
                    Polyline3& white) {
    const Json* p = object(o, where, key);
    return p && polyline(*p, at(where, key), "pial", pial) && polyline(*p, at(where, key), "white", white);
  }

  static std::string at(const std::string& where, const char* key) {
    return where.empty() ? std::string(key) : where + "." + key;
  }
  static std::string index(const std::string& where, size_t i) {
    return where + "[" + std::to_string(i) + "]";
  }

 private:
  std::string error_;
};

bool readLobe(Reader& r, const Json& j, const std::string& where, Lobe& lobe) {
  if (!j.isObject()) return r.fail(where, std::string("expected an object, got ") + typeName(j));
  if (!r.integer(j, where, "id", lobe.id) || !r.string(j, where, "name", lobe.name)) return false;
  lobe.group = 0;
  for (const auto& [group, name] : kNeocorticalGroups)
    if (lobe.name == name) lobe.group = group;
  if (!lobe.group)
    return r.fail(Reader::at(where, "name"),
                  "\"" + lobe.name +
                      "\" is not a neocortical lobe group (frontal, insula, limbic, "
                      "occipital, parietal, temporal)");
  if (!r.integers(j, where, "gyri", lobe.gyri)) return false;
  if (lobe.gyri.empty()) return r.fail(Reader::at(where, "gyri"), "empty (a lobe has at least one gyrus)");
  return true;
}

bool readGyrus(Reader& r, const Json& j, const std::string& where, Gyrus& g) {
  if (!j.isObject()) return r.fail(where, std::string("expected an object, got ") + typeName(j));
  if (!r.integer(j, where, "id", g.id) || !r.string(j, where, "name", g.name) ||
      !r.integer(j, where, "atlas_index", g.atlasIndex) || !r.integer(j, where, "atlas_code", g.atlasCode) ||
      !r.integer(j, where, "lobe", g.lobe) || !r.integers(j, where, "neighbours", g.neighbours) ||
      !r.nonNegativePair(j, where, "area_mm2", g.areaPialMm2, g.areaWhiteMm2) ||
      !r.polylinePair(j, where, "line_of_symmetry", g.symmetryPial, g.symmetryWhite))
    return false;
  if (g.name.empty()) return r.fail(Reader::at(where, "name"), "empty");
  const Json* ribs = r.array(j, where, "ribs");
  if (!ribs) return false;
  g.ribs.resize(ribs->size());
  for (size_t i = 0; i < ribs->size(); ++i) {
    const Json& rib = (*ribs)[i];
    const std::string here = Reader::index(Reader::at(where, "ribs"), i);
    if (!rib.isObject()) return r.fail(here, std::string("expected an object, got ") + typeName(rib));
    if (!r.polyline(rib, here, "pial", g.ribs[i].pial) || !r.polyline(rib, here, "white", g.ribs[i].white) ||
        !r.finite(rib, here, "bend_deg", g.ribs[i].bendDeg))
      return false;
  }
  return true;
}

bool readBoundary(Reader& r, const Json& j, const std::string& where, SulcalBoundary& b) {
  if (!j.isObject()) return r.fail(where, std::string("expected an object, got ") + typeName(j));
  std::vector<int> pair;
  if (!r.integers(j, where, "gyri", pair)) return false;
  if (pair.size() != 2)
    return r.fail(Reader::at(where, "gyri"), "expected [a, b], got " + std::to_string(pair.size()) + " ids");
  b.gyrusA = pair[0];
  b.gyrusB = pair[1];
  if (b.gyrusA >= b.gyrusB)
    return r.fail(Reader::at(where, "gyri"),
                  "[" + std::to_string(b.gyrusA) + ", " + std::to_string(b.gyrusB) + "]: expected a < b");
  return r.boolean(j, where, "on_fundus", b.onFundus) &&
         r.nonNegativePair(j, where, "length_mm", b.lengthPialMm, b.lengthWhiteMm) &&
         r.polyline(j, where, "pial", b.pial) && r.polyline(j, where, "white", b.white);
}

// Ids 1..n, each once; `what` names the array ("gyri").  Sets order[id - 1] =
// the entry's index.
template <class T>
bool checkIds(Reader& r, const std::vector<T>& items, const char* what, std::vector<size_t>& order) {
  const size_t n = items.size();
  order.assign(n, n);
  for (size_t i = 0; i < n; ++i) {
    const int id = items[i].id;
    const std::string where = Reader::index(what, i) + ".id";
    if (id < 1 || static_cast<size_t>(id) > n)
      return r.fail(where, std::to_string(id) + " is not in 1.." + std::to_string(n) +
                               " (ids are 1 to the number of " + what + ")");
    if (order[id - 1] != n)
      return r.fail(where, std::to_string(id) + " repeats " + Reader::index(what, order[id - 1]) + ".id");
    order[id - 1] = i;
  }
  return true;
}

}  // namespace

Json anatomyJson(const GyralAnatomy& a, const std::string& hemisphere, const Json& extra) {
  Json lobes = Json::array();
  for (const Lobe& l : a.lobes) {
    Json j = Json::object();
    j.set("id", l.id).set("name", l.name).set("gyri", ints(l.gyri));
    lobes.push(std::move(j));
  }
  Json gyri = Json::array();
  for (const Gyrus& g : a.gyri) {
    Json ribs = Json::array();
    for (const GyralRib& rib : g.ribs) {
      Json j = Json::object();
      j.set("pial", polyline(rib.pial)).set("white", polyline(rib.white)).set("bend_deg", rib.bendDeg);
      ribs.push(std::move(j));
    }
    Json j = Json::object();
    j.set("id", g.id)
        .set("name", g.name)
        .set("atlas_index", g.atlasIndex)
        .set("atlas_code", g.atlasCode)
        .set("lobe", g.lobe)
        .set("neighbours", ints(g.neighbours))
        .set("area_mm2", pialWhite(g.areaPialMm2, g.areaWhiteMm2))
        .set("line_of_symmetry", pialWhite(polyline(g.symmetryPial), polyline(g.symmetryWhite)))
        .set("ribs", std::move(ribs));
    gyri.push(std::move(j));
  }
  Json boundaries = Json::array();
  for (const SulcalBoundary& b : a.boundaries) {
    Json j = Json::object();
    j.set("gyri", ints({b.gyrusA, b.gyrusB}))
        .set("on_fundus", b.onFundus)
        .set("length_mm", pialWhite(b.lengthPialMm, b.lengthWhiteMm))
        .set("pial", polyline(b.pial))
        .set("white", polyline(b.white));
    boundaries.push(std::move(j));
  }
  Json nonNeocortex = Json::object();
  nonNeocortex.set("area_mm2", pialWhite(a.nonNeocortexPialMm2, a.nonNeocortexWhiteMm2));

  Json doc = Json::object();
  doc.set("format", kFormat)
      .set("version", kVersion)
      .set("hemisphere", hemisphere)
      .set("lobes", std::move(lobes))
      .set("gyri", std::move(gyri))
      .set("sulcal_boundaries", std::move(boundaries))
      .set("non_neocortex", std::move(nonNeocortex));
  for (const auto& [key, value] : extra.asObject())
    if (!doc.find(key)) doc.set(key, value);
  return doc;
}

Result<GyralAnatomy> parseAnatomyJson(std::string_view text) {
  auto json = parseJson(text);
  if (!json) return Result<GyralAnatomy>::failFrom(json);
  return anatomyFromJson(*json);
}

Result<GyralAnatomy> anatomyFromJson(const Json& doc) {
  using R = Result<GyralAnatomy>;
  Reader r;
  if (!doc.isObject()) return R::fail(std::string("document: expected an object, got ") + typeName(doc));
  std::string format, hemisphere;
  int version = 0;
  if (!r.string(doc, "", "format", format)) return R::fail(r.error());
  if (format != kFormat) return R::fail("format: \"" + format + "\" is not \"" + kFormat + "\"");
  if (!r.integer(doc, "", "version", version)) return R::fail(r.error());
  if (version != kVersion)
    return R::fail("version: " + std::to_string(version) + " is not supported (this reader reads version " +
                   std::to_string(kVersion) + ")");
  if (!r.string(doc, "", "hemisphere", hemisphere)) return R::fail(r.error());
  if (hemisphere != "left" && hemisphere != "right")
    return R::fail("hemisphere: \"" + hemisphere + "\" is not \"left\" or \"right\"");

  GyralAnatomy a;
  const Json* lobes = r.array(doc, "", "lobes");
  const Json* gyri = lobes ? r.array(doc, "", "gyri") : nullptr;
  const Json* boundaries = gyri ? r.array(doc, "", "sulcal_boundaries") : nullptr;
  const Json* nonNeocortex = boundaries ? r.object(doc, "", "non_neocortex") : nullptr;
  if (!nonNeocortex || !r.nonNegativePair(*nonNeocortex, "non_neocortex", "area_mm2", a.nonNeocortexPialMm2,
                                          a.nonNeocortexWhiteMm2))
    return R::fail(r.error());
  if (lobes->size() == 0) return R::fail("lobes: empty (an anatomy has at least one lobe)");
  if (gyri->size() == 0) return R::fail("gyri: empty (an anatomy has at least one gyrus)");

  a.lobes.resize(lobes->size());
  for (size_t i = 0; i < lobes->size(); ++i)
    if (!readLobe(r, (*lobes)[i], Reader::index("lobes", i), a.lobes[i])) return R::fail(r.error());
  a.gyri.resize(gyri->size());
  for (size_t i = 0; i < gyri->size(); ++i)
    if (!readGyrus(r, (*gyri)[i], Reader::index("gyri", i), a.gyri[i])) return R::fail(r.error());
  a.boundaries.resize(boundaries->size());
  for (size_t i = 0; i < boundaries->size(); ++i)
    if (!readBoundary(r, (*boundaries)[i], Reader::index("sulcal_boundaries", i), a.boundaries[i]))
      return R::fail(r.error());

  // References, by id: lobeAt[id - 1] / gyrusAt[id - 1] = the entry's index in the file.
  std::vector<size_t> lobeAt, gyrusAt;
  if (!checkIds(r, a.lobes, "lobes", lobeAt) || !checkIds(r, a.gyri, "gyri", gyrusAt))
    return R::fail(r.error());
  const int nLobes = static_cast<int>(a.lobes.size()), nGyri = static_cast<int>(a.gyri.size());
  auto gyrusExists = [&](int id) { return id >= 1 && id <= nGyri; };
  auto gyrusText = [](int id) { return "gyrus " + std::to_string(id); };

  for (size_t i = 0; i < a.gyri.size(); ++i) {
    const Gyrus& g = a.gyri[i];
    const std::string where = Reader::index("gyri", i);
    if (g.lobe < 1 || g.lobe > nLobes)
      return R::fail(where + ".lobe: lobe " + std::to_string(g.lobe) + " does not exist");
    const Lobe& lobe = a.lobes[lobeAt[g.lobe - 1]];
    if (g.atlasCode / 1000 != lobe.group)
      return R::fail(where + ".atlas_code: " + std::to_string(g.atlasCode) + " is of AAL lobe group " +
                     std::to_string(g.atlasCode / 1000) + ", but its lobe " + std::to_string(g.lobe) +
                     " is " + lobe.name + " (group " + std::to_string(lobe.group) + ")");
  }
  // Every gyrus in exactly one lobe's list: the one its "lobe" names.
  std::vector<int> listedIn(nGyri, 0);
  for (size_t l = 0; l < a.lobes.size(); ++l) {
    const Lobe& lobe = a.lobes[l];
    for (size_t k = 0; k < lobe.gyri.size(); ++k) {
      const int id = lobe.gyri[k];
      const std::string where = Reader::index(Reader::index("lobes", l) + ".gyri", k);
      if (!gyrusExists(id)) return R::fail(where + ": " + gyrusText(id) + " does not exist");
      if (listedIn[id - 1])
        return R::fail(where + ": " + gyrusText(id) + " is already in lobe " +
                       std::to_string(listedIn[id - 1]) +
                       (listedIn[id - 1] == lobe.id ? " (listed twice)" : ""));
      listedIn[id - 1] = lobe.id;
      const int own = a.gyri[gyrusAt[id - 1]].lobe;
      if (own != lobe.id)
        return R::fail(where + ": " + gyrusText(id) + " names lobe " + std::to_string(own) + ", not lobe " +
                       std::to_string(lobe.id));
    }
  }
  for (size_t i = 0; i < a.gyri.size(); ++i)
    if (!listedIn[a.gyri[i].id - 1])
      return R::fail(Reader::index("gyri", i) + ": " + gyrusText(a.gyri[i].id) +
                     " is in no lobe's \"gyri\" (lobe " + std::to_string(a.gyri[i].lobe) +
                     " does not list it)");

  // Neighbours: existing, ascending, not itself, symmetric.
  std::set<std::pair<int, int>> neighbourPairs;
  for (size_t i = 0; i < a.gyri.size(); ++i) {
    const Gyrus& g = a.gyri[i];
    for (size_t k = 0; k < g.neighbours.size(); ++k) {
      const int n = g.neighbours[k];
      const std::string where = Reader::index(Reader::index("gyri", i) + ".neighbours", k);
      if (!gyrusExists(n)) return R::fail(where + ": " + gyrusText(n) + " does not exist");
      if (n == g.id) return R::fail(where + ": " + gyrusText(n) + " is the gyrus itself");
      if (k && n <= g.neighbours[k - 1])
        return R::fail(where + ": " + std::to_string(n) + " after " + std::to_string(g.neighbours[k - 1]) +
                       " (neighbours are ascending, without repeats)");
      const auto& theirs = a.gyri[gyrusAt[n - 1]].neighbours;
      if (std::find(theirs.begin(), theirs.end(), g.id) == theirs.end())
        return R::fail(where + ": " + gyrusText(n) + " does not list " + gyrusText(g.id) +
                       " among its neighbours");
      if (g.id < n) neighbourPairs.emplace(g.id, n);
    }
  }
  // One boundary per neighbouring pair.
  std::map<std::pair<int, int>, size_t> boundaryOf;
  for (size_t i = 0; i < a.boundaries.size(); ++i) {
    const SulcalBoundary& b = a.boundaries[i];
    const std::string where = Reader::index("sulcal_boundaries", i) + ".gyri";
    for (int id : {b.gyrusA, b.gyrusB})
      if (!gyrusExists(id)) return R::fail(where + ": " + gyrusText(id) + " does not exist");
    const std::pair<int, int> pair(b.gyrusA, b.gyrusB);
    if (!neighbourPairs.count(pair))
      return R::fail(where + ": gyri " + std::to_string(b.gyrusA) + " and " + std::to_string(b.gyrusB) +
                     " are not neighbours");
    if (auto [it, fresh] = boundaryOf.emplace(pair, i); !fresh)
      return R::fail(where + ": gyri " + std::to_string(b.gyrusA) + " and " + std::to_string(b.gyrusB) +
                     " already have sulcal_boundaries[" + std::to_string(it->second) + "]");
  }
  for (const auto& pair : neighbourPairs)
    if (!boundaryOf.count(pair))
      return R::fail("sulcal_boundaries: gyri " + std::to_string(pair.first) + " and " +
                     std::to_string(pair.second) + " are neighbours but have no entry");

  // Sorted by id, so that the next stage can index lobes[id - 1], gyri[id - 1].
  std::sort(a.lobes.begin(), a.lobes.end(), [](const Lobe& x, const Lobe& y) { return x.id < y.id; });
  std::sort(a.gyri.begin(), a.gyri.end(), [](const Gyrus& x, const Gyrus& y) { return x.id < y.id; });
  return a;
}

}  // namespace bf
