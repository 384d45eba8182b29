// Checks of a macro-element folder (docs/formats.md "Macro elements") by
// code that does not share the stage's: the patches read back from
// macro_elements.json and evaluated here; shared sides found by their
// corners and compared at 21 parameters (gap, angle between the unit
// normals); every labelled vertex compared with its patch at the (u, v) of
// the uv file; the (u, v) triangles of every triangle inside one element
// checked counter-clockwise.  Used on the phantom and on Colin27.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "core/json.h"
#include "io/file_io.h"
#include "io/gifti_io.h"
#include "io/mesh_reader.h"
#include "splines/bspline_surface.h"

namespace bf::test {

inline BSplineSurface macroSplineOf(const Json& j) {
  BSplineSurface s;
  s.dim = 3;
  for (const Json& k : j.find("knots_u")->asArray()) s.knotsU.push_back(k.asNumber());
  for (const Json& k : j.find("knots_v")->asArray()) s.knotsV.push_back(k.asNumber());
  for (const Json& c : j.find("coefficients")->asArray()) s.coefficients.push_back(c.asNumber());
  return s;
}

inline Eigen::Vector3d macroVec(const Json& j) { return {j[0].asNumber(), j[1].asNumber(), j[2].asNumber()}; }

// (u, v) of side i at parameter t (corner i to corner i + 1).
inline Eigen::Vector2d macroOnSide(int i, double t) {
  switch (i) {
    case 0: return {t, 0};
    case 1: return {1, t};
    case 2: return {1 - t, 1};
    default: return {0, 1 - t};
  }
}

inline double macroP95(std::vector<double> x) {
  if (x.empty()) return 0;
  std::sort(x.begin(), x.end());
  return x[std::min(x.size() - 1, static_cast<size_t>(std::ceil(0.95 * x.size())) - 1)];
}

struct SeamCheck {
  int sharedSides = 0;
  double gapMax = 0, angleP95 = 0, angleMax = 0;
};

// Every side with a neighbour: the neighbour has the side whole (its corners j, j + 1 are ours i + 1, i), and the
// two patches along it.  Corners: patch(corner of the square) = the listed corner.
inline SeamCheck checkSharedSides(const Json& doc, const std::string& surface) {
  const auto& mes = doc.find("macro_elements")->asArray();
  std::vector<BSplineSurface> patch;
  std::vector<std::array<Eigen::Vector3d, 4>> corners;
  for (const Json& m : mes) {
    patch.push_back(macroSplineOf(*m.find("patch")->find(surface)));
    std::array<Eigen::Vector3d, 4> c;
    for (int i = 0; i < 4; ++i) c[i] = macroVec((*m.find("corners")->find(surface))[i]);
    corners.push_back(c);
  }
  auto normal = [](const BSplineSurface& s, const Eigen::Vector2d& p) {
    const Eigen::Vector3d su = evaluateSurface(s, p.x(), p.y(), 1, 0), sv = evaluateSurface(s, p.x(), p.y(), 0, 1);
    return Eigen::Vector3d(su.cross(sv).normalized());
  };
  SeamCheck out;
  std::vector<double> angles;
  for (size_t a = 0; a < mes.size(); ++a) {
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector2d uv = macroOnSide(i, 0);
      EXPECT_LT((evaluateSurface(patch[a], uv.x(), uv.y()) - corners[a][i]).norm(), 1e-9)
          << surface << ": element " << a + 1 << " corner " << i;
    }
    const Json& nb = *mes[a].find("neighbours");
    for (int i = 0; i < 4; ++i) {
      if (nb[i].isNull()) continue;
      const size_t b = static_cast<size_t>(nb[i].asNumber()) - 1;
      if (b >= mes.size()) {
        ADD_FAILURE() << "element " << a + 1 << ": neighbour " << b + 1 << " does not exist";
        continue;
      }
      int j = -1;
      for (int k = 0; k < 4; ++k)
        if ((corners[b][k] - corners[a][(i + 1) % 4]).norm() < 1e-9 &&
            (corners[b][(k + 1) % 4] - corners[a][i]).norm() < 1e-9)
          j = k;
      if (j < 0) {
        ADD_FAILURE() << surface << ": element " << a + 1 << " side " << i << " is not a whole side of " << b + 1;
        continue;
      }
      ++out.sharedSides;
      for (int s = 0; s <= 20; ++s) {
        const double t = s / 20.0;
        const Eigen::Vector2d pa = macroOnSide(i, t), pb = macroOnSide(j, 1 - t);
        out.gapMax = std::max(out.gapMax, (evaluateSurface(patch[a], pa.x(), pa.y()) -
                                           evaluateSurface(patch[b], pb.x(), pb.y())).norm());
        const double c = std::clamp(normal(patch[a], pa).dot(normal(patch[b], pb)), -1.0, 1.0);
        angles.push_back(std::acos(c) * 180 / M_PI);
      }
    }
  }
  out.angleP95 = macroP95(angles);
  out.angleMax = angles.empty() ? 0 : *std::max_element(angles.begin(), angles.end());
  return out;
}

struct VertexFitCheck {
  int labelled = 0, unlabelledFinite = 0, outOfRange = 0, flippedTriangles = 0, triangles = 0;
  double p95 = 0, max = 0;
  std::vector<int> keys;  // the label file's
};

// The surface `DIR/<surface>.surf.gii`, its labels and uv: distance of each labelled vertex to its ME's patch
// at its (u, v); NaN exactly where the key is 0; triangles whose three vertices have one key: (u, v) counter-
// clockwise (the map one-to-one and orientation-preserving).
inline VertexFitCheck checkVertexFits(const std::filesystem::path& dir, const Json& doc, const std::string& surface) {
  VertexFitCheck out;
  const auto& mes = doc.find("macro_elements")->asArray();
  std::vector<BSplineSurface> patch;
  for (const Json& m : mes) patch.push_back(macroSplineOf(*m.find("patch")->find(surface)));
  auto mesh = io::readMesh((dir / (surface + ".surf.gii")).string());
  auto labels = io::readGiftiLabels((dir / (surface + ".macro_elements.label.gii")).string());
  auto uv = io::readGiftiMetrics((dir / (surface + ".uv.func.gii")).string());
  if (!mesh || !labels || !uv) {
    ADD_FAILURE() << surface << ": unreadable output";
    return out;
  }
  EXPECT_EQ(labels->keys.size(), mesh->vertices.size());
  EXPECT_EQ(uv->size(), 2u);
  const auto& u = (*uv)[0].values;
  const auto& v = (*uv)[1].values;
  std::vector<double> d;
  for (size_t i = 0; i < mesh->vertices.size(); ++i) {
    const int k = labels->keys[i];
    if (k == 0) {
      if (std::isfinite(u[i]) || std::isfinite(v[i])) ++out.unlabelledFinite;
      continue;
    }
    ++out.labelled;
    if (!(u[i] >= 0 && u[i] <= 1 && v[i] >= 0 && v[i] <= 1)) {
      ++out.outOfRange;
      continue;
    }
    d.push_back((evaluateSurface(patch[k - 1], u[i], v[i]) - mesh->vertices[i]).norm());
  }
  for (const auto& t : mesh->triangles) {
    const int k = labels->keys[t[0]];
    if (k == 0 || labels->keys[t[1]] != k || labels->keys[t[2]] != k) continue;
    ++out.triangles;
    const double area = (u[t[1]] - u[t[0]]) * (v[t[2]] - v[t[0]]) - (v[t[1]] - v[t[0]]) * (u[t[2]] - u[t[0]]);
    if (!(area > 0)) ++out.flippedTriangles;
  }
  out.p95 = macroP95(d);
  out.max = d.empty() ? 0 : *std::max_element(d.begin(), d.end());
  out.keys = labels->keys;
  return out;
}

inline Json readMacroElementsJson(const std::filesystem::path& dir) {
  auto text = io::readTextFile((dir / "macro_elements.json").string());
  if (!text) return Json();
  auto j = parseJson(*text);
  return j ? *j : Json();
}

}  // namespace bf::test
