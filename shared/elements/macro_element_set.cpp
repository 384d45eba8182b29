// Reading macro_elements.json for the element stage (header:
// elements/macro_element_set.h).
#include "elements/macro_element_set.h"

#include <cmath>
#include <map>

#include "core/json.h"

namespace bf {

Eigen::Vector2d squareSidePoint(int side, double t) {
  switch (side) {
    case 0: return {t, 0.0};
    case 1: return {1.0, t};
    case 2: return {1.0 - t, 1.0};
    default: return {0.0, 1.0 - t};
  }
}

namespace {

using R = Result<MacroElementSet>;

bool integer(const Json* j, int lo, int hi, int& out) {
  if (!j || !j->isNumber()) return false;
  const double d = j->asNumber();
  if (!(d >= lo && d <= hi) || d != std::floor(d)) return false;
  out = static_cast<int>(d);
  return true;
}

// An open clamped cubic knot vector on [0, 1]: 4 zeros, non-decreasing interior in (0, 1), 4 ones.
std::string knotProblem(const std::vector<double>& k) {
  if (k.size() < 8) return "fewer than 8 knots";
  for (size_t i = 0; i < 4; ++i)
    if (k[i] != 0.0 || k[k.size() - 1 - i] != 1.0) return "not open on [0, 1] (4 knots 0, 4 knots 1)";
  for (size_t i = 4; i + 4 < k.size(); ++i)
    if (!(k[i] > 0.0 && k[i] < 1.0) || k[i] < k[i - 1]) return "interior knots not increasing inside (0, 1)";
  return {};
}

std::string readPatch(const Json* j, BSplineSurface& s) {
  if (!j || !j->isObject()) return "missing";
  const Json* degree = j->find("degree");
  if (!degree || !degree->isArray() || degree->size() != 2 || (*degree)[0].asNumber() != 3 ||
      (*degree)[1].asNumber() != 3)
    return "degree: expected [3, 3]";
  s.degreeU = s.degreeV = 3;
  if (const Json* d = j->find("dim"); !d || d->asNumber() != 3) return "dim: expected 3";
  s.dim = 3;
  for (const char* key : {"periodic_u", "periodic_v"})
    if (const Json* p = j->find(key); p && p->asBool()) return std::string(key) + ": expected false";
  for (int dir = 0; dir < 2; ++dir) {
    const char* key = dir == 0 ? "knots_u" : "knots_v";
    const Json* kj = j->find(key);
    if (!kj || !kj->isArray()) return std::string(key) + ": missing";
    auto& k = dir == 0 ? s.knotsU : s.knotsV;
    for (const Json& x : kj->asArray()) {
      if (!x.isNumber() || !std::isfinite(x.asNumber())) return std::string(key) + ": not a number";
      k.push_back(x.asNumber());
    }
    if (auto p = knotProblem(k); !p.empty()) return std::string(key) + ": " + p;
  }
  const Json* c = j->find("coefficients");
  if (!c || !c->isArray()) return "coefficients: missing";
  const size_t want = static_cast<size_t>(s.coefficientsU()) * s.coefficientsV() * 3;
  // Either flat numbers or [x, y, z] triples (the SPLINE.json writer's choice).
  for (const Json& x : c->asArray()) {
    if (x.isNumber()) {
      s.coefficients.push_back(x.asNumber());
    } else if (x.isArray()) {
      for (const Json& y : x.asArray()) s.coefficients.push_back(y.asNumber());
    } else {
      return "coefficients: not numbers";
    }
  }
  if (s.coefficients.size() != want)
    return "coefficients: " + std::to_string(s.coefficients.size()) + " numbers, but the knots need " +
           std::to_string(want);
  for (double x : s.coefficients)  // world mm: a brain spans 200, the nodes' hash grid needs a sane extent
    if (!(std::abs(x) <= 1e6)) return "coefficients: not finite or beyond 1e6 mm";
  return {};
}

Eigen::Vector3d at(const BSplineSurface& s, const Eigen::Vector2d& p) {
  return evaluateSurface(s, p.x(), p.y()).head<3>();
}

int spans(const BSplineSurface& s, int side) {
  const auto& k = side % 2 == 0 ? s.knotsU : s.knotsV;  // sides 0, 2 run along u
  return static_cast<int>(k.size()) - 7;
}

}  // namespace

R parseMacroElementSet(std::string_view text, const std::string& path) {
  auto parsed = parseJson(text);
  if (!parsed) return R::fail(path + ": " + parsed.message());
  const Json& root = *parsed;
  if (const Json* f = root.find("format"); !f || !f->isString() || f->asString() != "brainforest-macro-elements")
    return R::fail(path + ": format: expected \"brainforest-macro-elements\"");
  if (const Json* v = root.find("version"); !v || v->asNumber() != 1)
    return R::fail(path + ": version: expected 1");
  MacroElementSet set;
  if (const Json* h = root.find("hemisphere"); h && h->isString() && (h->asString() == "left" || h->asString() == "right"))
    set.hemisphere = h->asString();
  else
    return R::fail(path + ": hemisphere: expected \"left\" or \"right\"");
  const Json* lobes = root.find("lobes");
  if (!lobes || !lobes->isArray() || lobes->size() == 0)
    return R::fail(path + ": lobes: missing (a file of an older macro-elements stage: run it again)");
  std::map<int, size_t> lobeIndex;
  for (size_t i = 0; i < lobes->size(); ++i) {
    const Json& l = (*lobes)[i];
    ModelLobe lobe;
    const Json* name = l.find("name");
    if (!integer(l.find("id"), 1, 1 << 20, lobe.id) || !name || !name->isString() || lobeIndex.count(lobe.id))
      return R::fail(path + ": lobes[" + std::to_string(i) + "]: expected a new integer id >= 1 and a name");
    lobe.name = name->asString();
    lobeIndex[lobe.id] = i;
    set.lobes.push_back(lobe);
  }
  const Json* mes = root.find("macro_elements");
  if (!mes || !mes->isArray() || mes->size() == 0) return R::fail(path + ": macro_elements: missing or empty");
  const int m = static_cast<int>(mes->size());
  std::map<int, ModelGyrus> gyri;
  for (int i = 0; i < m; ++i) {
    const Json& j = (*mes)[i];
    const std::string at0 = path + ": macro_elements[" + std::to_string(i) + "]";
    MacroElementPair me;
    if (!integer(j.find("id"), 1, m, me.id) || me.id != i + 1)
      return R::fail(at0 + ".id: expected " + std::to_string(i + 1) + " (ids 1..M in order)");
    if (!integer(j.find("gyrus"), 1, 1 << 20, me.gyrus)) return R::fail(at0 + ".gyrus: expected an integer >= 1");
    if (!integer(j.find("lobe"), 1, 1 << 20, me.lobe) || !lobeIndex.count(me.lobe))
      return R::fail(at0 + ".lobe: not a lobe of \"lobes\"");
    const Json* name = j.find("name");
    if (!name || !name->isString() || name->asString().rfind('.') == std::string::npos)
      return R::fail(at0 + ".name: expected \"<gyrus name>.<n>\"");
    me.name = name->asString();
    const std::string gyrusName = me.name.substr(0, me.name.rfind('.'));
    auto [g, added] = gyri.emplace(me.gyrus, ModelGyrus{me.gyrus, me.lobe, gyrusName});
    if (!added && (g->second.lobe != me.lobe || g->second.name != gyrusName))
      return R::fail(at0 + ": gyrus " + std::to_string(me.gyrus) + " is \"" + g->second.name + "\" of lobe " +
                     std::to_string(g->second.lobe) + " in an earlier macro element");
    const Json* nb = j.find("neighbours");
    if (!nb || !nb->isArray() || nb->size() != 4) return R::fail(at0 + ".neighbours: expected 4 entries");
    for (int s = 0; s < 4; ++s) {
      if ((*nb)[s].isNull()) continue;
      if (!integer(&(*nb)[s], 1, m, me.neighbours[s]) || me.neighbours[s] == me.id)
        return R::fail(at0 + ".neighbours[" + std::to_string(s) + "]: expected null or another ME id in 1.." +
                       std::to_string(m));
    }
    const Json* patch = j.find("patch");
    for (int surf = 0; surf < 2; ++surf) {
      const char* key = surf == 0 ? "white" : "pial";
      if (auto p = readPatch(patch ? patch->find(key) : nullptr, surf == 0 ? me.white : me.pial); !p.empty())
        return R::fail(at0 + ".patch." + key + ": " + p);
    }
    if (me.white.knotsU != me.pial.knotsU || me.white.knotsV != me.pial.knotsV)
      return R::fail(at0 + ".patch: mismatched pial/white patches (their knots differ)");
    set.macroElements.push_back(std::move(me));
  }
  for (auto& [id, g] : gyri) set.gyri.push_back(g);
  // Shared sides: symmetric neighbours, one curve, as many knot spans.
  for (const auto& a : set.macroElements) {
    for (int i = 0; i < 4; ++i) {
      if (!a.neighbours[i]) continue;
      const auto& b = set.macroElements[a.neighbours[i] - 1];
      int j = -1;
      for (int s = 0; s < 4; ++s)
        if (b.neighbours[s] == a.id) j = (j < 0 ? s : 4);
      const std::string at0 = path + ": macro_elements[" + std::to_string(a.id - 1) + "] (" + a.name + ") side " +
                              std::to_string(i);
      if (j < 0 || j == 4)
        return R::fail(at0 + ": broken side: macro element " + std::to_string(b.id) + " lists it " +
                       (j < 0 ? "across no side" : "across two sides"));
      if (spans(a.white, i) != spans(b.white, j))
        return R::fail(at0 + ": broken side: " + std::to_string(spans(a.white, i)) + " knot spans, but " +
                       std::to_string(spans(b.white, j)) + " on side " + std::to_string(j) + " of macro element " +
                       std::to_string(b.id));
      for (int surf = 0; surf < 2; ++surf) {
        const auto& pa = surf == 0 ? a.white : a.pial;
        const auto& pb = surf == 0 ? b.white : b.pial;
        double worst = 0, worstT = 0;
        for (int k = 0; k <= 16; ++k) {
          const double t = k / 16.0;
          const double d = (at(pa, squareSidePoint(i, t)) - at(pb, squareSidePoint(j, 1.0 - t))).norm();
          if (!(d <= worst)) worst = d, worstT = t;
        }
        if (!(worst <= kSharedSideToleranceMm))
          return R::fail(at0 + ": broken side: the " + (surf == 0 ? "white" : "pial") + " curve is " +
                         formatNumber(worst) + " mm from side " + std::to_string(j) + " of macro element " +
                         std::to_string(b.id) + " at t = " + formatNumber(worstT) + " (tolerance " +
                         formatNumber(kSharedSideToleranceMm) + " mm)");
      }
    }
  }
  return set;
}

}  // namespace bf
