// The element stage's core against analytic truth: tricubic maps reproduce
// cubic polynomials, a spherical shell sector's elements sum to its exact
// volume, Verdict's scaled Jacobian of sheared boxes, the symmetric knot cuts,
// point location recovering the analytic element and parameters, and the
// subdivision of two flat macro elements meeting face to face (plus the
// reader's refusals: a broken side, mismatched pial/white patches).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "core/json.h"
#include "elements/element_adjacency.h"
#include "elements/element_quality.h"
#include "elements/hex_subdivision.h"
#include "elements/macro_element_set.h"
#include "elements/model_files.h"
#include "elements/point_location.h"
#include "elements/tricubic_map.h"
#include "../support/analytic_hex_model.h"

namespace bf {
namespace {

Eigen::Vector3d cubicMap(const Eigen::Vector3d& p) {
  const double a = p.x(), b = p.y(), c = p.z();
  return {3 * a + 0.2 * a * a * a - 0.1 * b * c, 2 * b + 0.3 * a * b * b + 0.05 * c * c * c,
          1.5 * c + 0.2 * a * b * c + 0.1 * b * b * b};
}

TEST(ElementsCore, TricubicMapReproducesACubicPolynomialAndItsJacobian) {
  ElementNodes nodes;
  for (int c = 0; c < 4; ++c)
    for (int b = 0; b < 4; ++b)
      for (int a = 0; a < 4; ++a) nodes[a + 4 * b + 16 * c] = cubicMap(Eigen::Vector3d(a, b, c) / 3.0);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    const auto s = sampleTricubic(nodes, p);
    EXPECT_LT((s.x - cubicMap(p)).norm(), 1e-12);
    EXPECT_LT((mapTricubic(nodes, p) - s.x).norm(), 1e-12);
    const double h = 1e-6;
    for (int d = 0; d < 3; ++d) {
      Eigen::Vector3d e = Eigen::Vector3d::Zero();
      e[d] = h;
      const Eigen::Vector3d fd = (cubicMap(p + e) - cubicMap(p - e)) / (2 * h);
      EXPECT_LT((s.jacobian.col(d) - fd).norm(), 1e-7);
    }
  }
}

TEST(ElementsCore, ShellSectorElementsSumToTheExactVolumeAndConform) {
  test::ShellSector s;
  HexModel m = test::makeShellSectorModel(s);
  const auto q = measureElementQuality(m);
  EXPECT_EQ(q.inverted, 0);
  EXPECT_NEAR(q.volume, s.volume(), 1e-4 * s.volume());
  EXPECT_GT(q.minScaledJacobian, 0.8);
  auto adj = connectElements(m);
  ASSERT_TRUE(adj) << adj.message();
  const int nu = s.eu * s.meU, nv = s.ev * s.meV;
  EXPECT_EQ(adj->whiteFaces, nu * nv);
  EXPECT_EQ(adj->pialFaces, nu * nv);
  EXPECT_EQ(adj->borderFaces, 2 * (nu + nv) * s.ew);
  EXPECT_EQ(adj->interiorFaces, (nu - 1) * nv + nu * (nv - 1));
}

TEST(ElementsCore, ScaledJacobianOfShearedBoxesIsVerdicts) {
  // A box sheared by s in x along y: every corner's unit-edge determinant is 1 / sqrt(1 + s^2).
  for (double sh : {0.0, 0.5, 1.0, 2.0}) {
    std::array<Eigen::Vector3d, 8> x;
    const int ijk[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
    for (int i = 0; i < 8; ++i) x[i] = Eigen::Vector3d(2.0 * ijk[i][0] + sh * ijk[i][1], ijk[i][1], 3.0 * ijk[i][2]);
    EXPECT_NEAR(hexScaledJacobian(x), 1 / std::sqrt(1 + sh * sh), 1e-12) << sh;
    std::swap(x[1], x[3]);
    std::swap(x[5], x[7]);  // mirrored: inverted
    EXPECT_LT(hexScaledJacobian(x), 0);
  }
}

TEST(ElementsCore, KnotCutsAreSymmetricAndAtEverySecondKnot) {
  for (int spans = 1; spans <= 30; ++spans)
    for (int split = 1; split <= 4; ++split) {
      const auto b = knotCuts(spans, split);
      const int n = static_cast<int>(b.size()) - 1;
      ASSERT_GE(n, 1);
      EXPECT_EQ(b.front(), 0);
      EXPECT_EQ(b.back(), spans);
      for (int k = 0; k <= n; ++k) EXPECT_EQ(b[n - k], spans - b[k]) << spans << " " << split;
      for (int k = 0; k < n; ++k) EXPECT_LT(b[k], b[k + 1]);
      EXPECT_LE(std::abs(n - static_cast<double>(spans) / split), 1.0);
    }
  const auto b = knotCuts(20, 2);  // even: exactly every second knot (thesis VI-E)
  for (size_t k = 0; k < b.size(); ++k) EXPECT_EQ(b[k], 2 * static_cast<int>(k));
}

TEST(ElementsCore, PointLocationRecoversTheAnalyticElementAndParameters) {
  test::ShellSector s;
  s.ew = 2;
  HexModel m = test::makeShellSectorModel(s);
  PointLocator loc(m);
  const int nu = s.eu * s.meU, nv = s.ev * s.meV;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int located = 0, right = 0;
  double worstRoundTrip = 0;
  for (int i = 0; i < 2000; ++i) {
    const double U = u(rng), V = u(rng), W = u(rng);
    const Eigen::Vector3d x = s.map(U, V, W);
    const Location l = loc.locate(x);
    if (!l.element) continue;
    ++located;
    const int gi = std::min(static_cast<int>(U * nu), nu - 1), gj = std::min(static_cast<int>(V * nv), nv - 1),
              gk = std::min(static_cast<int>(W * s.ew), s.ew - 1);
    const HexElement& e = m.elements[l.element - 1];
    const int mu = gi / s.eu, mv = gj / s.ev;
    if (e.macroElement == mu * s.meV + mv + 1 && e.index[0] == gi % s.eu && e.index[1] == gj % s.ev &&
        e.index[2] == gk)
      ++right;
    const Eigen::Vector3d back = mapTricubic(elementNodes(m, e), l.local);
    worstRoundTrip = std::max(worstRoundTrip, (back - x).norm());
  }
  EXPECT_EQ(located, 2000);
  EXPECT_GE(right, 1990);  // the interpolated faces are ~1e-3 mm from the analytic ones: a point that close may fall next door
  EXPECT_LT(worstRoundTrip, 1e-6);
  EXPECT_EQ(loc.locate(s.map(0.5, 0.5, 1.2)).element, 0);  // beyond the pial
  EXPECT_EQ(loc.locate(s.map(0.5, 0.5, -0.2)).element, 0);
  EXPECT_EQ(loc.locate(Eigen::Vector3d(1e3, 0, 0)).element, 0);
  // A node on a shared face is held by both elements (overlap counting sees two, not more).
  const auto both = loc.locateAll(m.nodes[m.elements[0].nodes[3 + 4 * 1 + 16 * 1]]);
  EXPECT_EQ(both.size(), 2u);
}

// Two flat macro elements side by side: white z = 0, pial z = 2, x in [0, 10] and [10, 20], y in [0, 10].
Json patchJson(double x0, double z, const std::vector<double>& knots, double bump = 0) {
  const int n = static_cast<int>(knots.size()) - 4;
  auto greville = [&](int i) { return (knots[i + 1] + knots[i + 2] + knots[i + 3]) / 3.0; };
  Json coeffs = Json::array();
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      coeffs.push(x0 + 10 * greville(i));
      coeffs.push(10 * greville(j));
      coeffs.push(z + (i == 0 ? bump : 0.0));
    }
  const std::vector<int> deg = {3, 3};
  Json p = Json::object();
  p.set("degree", Json::numbers(deg.begin(), deg.end()))
      .set("knots_u", Json::numbers(knots.begin(), knots.end()))
      .set("knots_v", Json::numbers(knots.begin(), knots.end()))
      .set("periodic_u", false)
      .set("periodic_v", false)
      .set("dim", 3)
      .set("coefficients", coeffs);
  return p;
}

std::string twoFlatMacroElements(double bump = 0, bool mismatch = false) {
  const std::vector<double> k = {0, 0, 0, 0, 0.2, 0.4, 0.6, 0.8, 1, 1, 1, 1};
  const std::vector<double> k2 = {0, 0, 0, 0, 0.25, 0.5, 0.75, 1, 1, 1, 1};
  Json mes = Json::array();
  for (int id = 1; id <= 2; ++id) {
    const double x0 = id == 1 ? 0 : 10;
    std::vector<Json> nb = {Json(), Json(), Json(), Json()};
    if (id == 1) nb[1] = Json(2); else nb[3] = Json(1);
    Json neighbours = Json::array();
    for (auto& x : nb) neighbours.push(x);
    mes.push(Json::object()
                 .set("id", id)
                 .set("gyrus", id)
                 .set("lobe", 1)
                 .set("name", std::string(id == 1 ? "G_A" : "G_B") + ".1")
                 .set("neighbours", neighbours)
                 .set("patch", Json::object()
                                   .set("white", patchJson(x0, 0, k))
                                   .set("pial", patchJson(x0, 2, mismatch && id == 2 ? k2 : k, id == 2 ? bump : 0))));
  }
  Json lobes = Json::array();
  lobes.push(Json::object().set("id", 1).set("name", "frontal"));
  return Json::object()
      .set("format", "brainforest-macro-elements")
      .set("version", 1)
      .set("hemisphere", "right")
      .set("lobes", lobes)
      .set("macro_elements", mes)
      .dump();
}

TEST(ElementsCore, FlatMacroElementsMeetFaceToFaceWithTheExactVolume) {
  auto set = parseMacroElementSet(twoFlatMacroElements(), "flat.json");
  ASSERT_TRUE(set) << set.message();
  ASSERT_EQ(set->gyri.size(), 2u);
  EXPECT_EQ(set->gyri[1].name, "G_B");
  for (int layers : {1, 3}) {
    SubdivisionOptions o;
    o.layers = layers;
    o.layering = Layering::Equivolume;  // equal areas: the equidistant layers
    auto m = subdivideMacroElements(*set, o);
    ASSERT_TRUE(m) << m.message();
    // 5 spans cut at knots 0, 2, 3, 5: 3 x 3 elements per ME.
    EXPECT_EQ(m->macroElements[0].elements, (std::array<int, 3>{3, 3, layers}));
    ASSERT_EQ(m->elements.size(), static_cast<size_t>(18 * layers));
    const auto q = measureElementQuality(*m);
    EXPECT_EQ(q.inverted, 0);
    EXPECT_NEAR(q.volume, 400.0, 1e-9);
    EXPECT_NEAR(m->elements[0].volume, 4.0 * 4.0 * 2.0 / layers, 1e-9);  // knots 0..0.4: 4 mm x 4 mm
    EXPECT_NEAR(q.minScaledJacobian, 1.0, 1e-12);
    // The 3 x layers faces on the shared side are interior: element 3 (i = 2, j = 0) meets element 10.
    EXPECT_EQ(m->elements[2].neighbours[static_cast<int>(HexFace::U1)], 9 * layers + 1);
    long long interior = 0;
    for (const auto& e : m->elements)
      for (auto f : e.faces) interior += f == FaceKind::Interior;
    EXPECT_EQ(interior / 2, (2 * 12 + 3) * layers + 18 * (layers - 1));  // 12 inside each ME, 3 shared
  }
}

TEST(ElementsCore, EquivolumeLayersFollowBoksPrinciple) {
  // Pial twice the white's size (a frustum-like pair of flat patches): the layer boundary of half the
  // volume is where the area is the root-mean-square of the two.
  MacroElementPair me;
  const std::vector<double> k = {0, 0, 0, 0, 1, 1, 1, 1};
  for (int s = 0; s < 2; ++s) {
    BSplineSurface& p = s == 0 ? me.white : me.pial;
    p.dim = 3;
    p.knotsU = p.knotsV = k;
    const double scale = s == 0 ? 1.0 : 2.0;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j)
        for (double c : {scale * 10 * i / 3.0, scale * 10 * j / 3.0, s * 3.0}) p.coefficients.push_back(c);
  }
  SubdivisionOptions o;
  o.layers = 2;
  o.layering = Layering::Equivolume;
  const auto w = layerBoundaries(me, 0.5, 0.5, o);
  ASSERT_EQ(w.size(), 3u);
  // a_w = 100, a_p = 400 per unit parameter area: alpha = 1/2 -> rho = (sqrt(0.5*400^2 + 0.5*100^2) - 400) / (100 - 400).
  const double rho = (std::sqrt(0.5 * 400 * 400 + 0.5 * 100 * 100) - 400) / (100 - 400.0);
  EXPECT_NEAR(w[1], 1 - rho, 1e-12);
  o.layering = Layering::Equidistant;
  EXPECT_NEAR(layerBoundaries(me, 0.5, 0.5, o)[1], 0.5, 1e-15);
}

TEST(ElementsCore, RefusesABrokenSideAndMismatchedPatches) {
  auto broken = parseMacroElementSet(twoFlatMacroElements(0.01), "f.json");
  ASSERT_FALSE(broken);
  EXPECT_NE(broken.message().find("f.json: macro_elements[0] (G_A.1) side 1: broken side: the pial curve is"),
            std::string::npos)
      << broken.message();
  auto mismatch = parseMacroElementSet(twoFlatMacroElements(0, true), "f.json");
  ASSERT_FALSE(mismatch);
  EXPECT_NE(mismatch.message().find("f.json: macro_elements[1].patch: mismatched pial/white patches"),
            std::string::npos)
      << mismatch.message();
  // Fuzzing found coordinates of 1e16 mm overflowing the node welder's integer grid: refused at the reader.
  {
    Json j = *parseJson(twoFlatMacroElements());
    Json& c = *j.find("macro_elements")->asArray()[0].find("patch")->find("white")->find("coefficients");
    c.asArray()[5] = Json(1.2e16);
    auto far = parseMacroElementSet(j.dump(), "f.json");
    ASSERT_FALSE(far);
    EXPECT_NE(far.message().find("f.json: macro_elements[0].patch.white: coefficients: not finite or beyond 1e6 mm"),
              std::string::npos)
        << far.message();
  }
  auto notJson = parseMacroElementSet("{\"format\": 1", "f.json");
  ASSERT_FALSE(notJson);
  EXPECT_EQ(notJson.message().rfind("f.json: ", 0), 0u);
}

TEST(ElementsCore, ModelFilesReadBackAndRefuseNodesBeyondABrain) {
  test::ShellSector s;
  const HexModel m = test::makeShellSectorModel(s);
  const std::string json = modelJson(m, "g.bin").dump();
  std::string geometry = modelGeometryBytes(m);
  auto back = parseModel(json, "m.json", geometry, "g.bin");
  ASSERT_TRUE(back) << back.message();
  ASSERT_EQ(back->elements.size(), m.elements.size());
  for (size_t i = 0; i < m.elements.size(); ++i) {
    EXPECT_EQ(back->elements[i].nodes, m.elements[i].nodes);
    EXPECT_EQ(back->elements[i].neighbours, m.elements[i].neighbours);
    EXPECT_EQ(back->elements[i].faces, m.elements[i].faces);
  }
  for (size_t i = 0; i < m.nodes.size(); ++i) EXPECT_EQ(back->nodes[i], m.nodes[i]);
  // Fuzzing found a node at 2.7e15 mm overflowing the locator's grid counts: refused at the reader.
  const double far = 2.7e15;
  std::memcpy(&geometry[16], &far, sizeof far);
  auto bad = parseModel(json, "m.json", geometry, "g.bin");
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.message(), "g.bin: a node position is not finite or beyond 1e6 mm");
  // Fuzzing found a face kind of 7.8e32 converted to int (undefined behaviour): every integer is checked first.
  {
    Json j = *parseJson(json);
    j.find("elements")->find("faces")->asArray()[0] = Json(7.7777e32);
    auto huge = parseModel(j.dump(), "m.json", modelGeometryBytes(m), "g.bin");
    ASSERT_FALSE(huge);
    EXPECT_EQ(huge.message(), "m.json: elements.faces[0]: expected 0..3");
    Json k = *parseJson(json);
    k.find("macro_elements")->asArray()[0].find("elements")->asArray()[0] = Json(3e9);
    auto many = parseModel(k.dump(), "m.json", modelGeometryBytes(m), "g.bin");
    ASSERT_FALSE(many);
    EXPECT_EQ(many.message(), "m.json: macro_elements[0].elements: expected 3 counts in 1..100000");
  }
  auto truncated = parseModel(json, "m.json", geometry.substr(0, 100), "g.bin");
  ASSERT_FALSE(truncated);
  EXPECT_EQ(truncated.message().rfind("g.bin: 100 bytes, expected", 0), 0u) << truncated.message();
}

}  // namespace
}  // namespace bf
