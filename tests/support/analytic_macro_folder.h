// A macro-elements folder (docs/formats.md "Macro elements") of known answer
// for the element stage's CLI tests: the spherical shell sector of
// analytic_hex_model.h divided into meU x meV macro elements, each a pair of
// bicubic patches whose control points lie on the spheres at the Greville
// abscissae of open uniform knots of `spans` spans (Schoenberg's variation-
// diminishing approximation: within ~h^2 / (8 r) of the sphere, 5e-3 mm at the
// defaults), the same global (theta, phi) grid on both sides of every shared
// side, so neighbours share their side curves exactly.  Gyrus = ME column + 1
// (named Gyrus_<g>), lobe 1 (Lobe_A) for the first half of the gyri and 2
// (Lobe_B) for the rest, as makeShellSectorModel; the two surfaces are (theta, phi) grid meshes of
// the sector with the ME of each vertex and its (u, v) in it.
#pragma once

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "core/json.h"
#include "io/file_io.h"
#include "io/gifti_io.h"
#include "io/mesh_writers.h"
#include "surfaces/triangle_mesh.h"
#include "analytic_hex_model.h"

namespace bf::test {

struct SectorMacroFolder {
  ShellSector sector;  // meU, meV used; eu, ev, ew ignored (the stage cuts)
  int spans = 8;       // knot spans per direction of each patch
  int gridPerMe = 12;  // surface mesh cells per ME per direction

  int meOf(double U, double V) const {  // U, V in [0, 1] over the whole sector
    const int mu = std::min(static_cast<int>(U * sector.meU), sector.meU - 1);
    const int mv = std::min(static_cast<int>(V * sector.meV), sector.meV - 1);
    return mu * sector.meV + mv + 1;
  }
  int gyrusOf(double U) const { return std::min(static_cast<int>(U * sector.meU), sector.meU - 1) + 1; }

  Json patch(int mu, int mv, double w) const {
    std::vector<double> knots(4, 0.0);
    for (int i = 1; i < spans; ++i) knots.push_back(static_cast<double>(i) / spans);
    for (int i = 0; i < 4; ++i) knots.push_back(1.0);
    const int n = spans + 3;
    auto greville = [&](int i) { return (knots[i + 1] + knots[i + 2] + knots[i + 3]) / 3.0; };
    Json c = Json::array();
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const Eigen::Vector3d p = sector.map((mu + greville(i)) / sector.meU, (mv + greville(j)) / sector.meV, w);
        for (int k = 0; k < 3; ++k) c.push(p[k]);
      }
    const std::vector<int> degree = {3, 3};
    return Json::object()
        .set("degree", Json::numbers(degree.begin(), degree.end()))
        .set("knots_u", Json::numbers(knots.begin(), knots.end()))
        .set("knots_v", Json::numbers(knots.begin(), knots.end()))
        .set("periodic_u", false)
        .set("periodic_v", false)
        .set("dim", 3)
        .set("coefficients", c);
  }

  Json json() const {
    Json mes = Json::array();
    for (int mu = 0; mu < sector.meU; ++mu)
      for (int mv = 0; mv < sector.meV; ++mv) {
        auto id = [&](int a, int b) {
          return a < 0 || b < 0 || a >= sector.meU || b >= sector.meV ? Json() : Json(a * sector.meV + b + 1);
        };
        Json nb = Json::array();
        for (const Json& x : {id(mu, mv - 1), id(mu + 1, mv), id(mu, mv + 1), id(mu - 1, mv)}) nb.push(x);
        mes.push(Json::object()
                     .set("id", mu * sector.meV + mv + 1)
                     .set("gyrus", mu + 1)
                     .set("lobe", mu + 1 <= (sector.meU + 1) / 2 ? 1 : 2)
                     .set("name", "Gyrus_" + std::to_string(mu + 1) + "." + std::to_string(mv + 1))
                     .set("neighbours", nb)
                     .set("patch", Json::object().set("white", patch(mu, mv, 0)).set("pial", patch(mu, mv, 1))));
      }
    Json lobes = Json::array();
    lobes.push(Json::object().set("id", 1).set("name", "Lobe_A"));
    lobes.push(Json::object().set("id", 2).set("name", "Lobe_B"));
    return Json::object()
        .set("format", "brainforest-macro-elements")
        .set("version", 1)
        .set("hemisphere", "right")
        .set("relative_smoothing", 0.01)
        .set("lobes", lobes)
        .set("macro_elements", mes);
  }

  // Writes macro_elements.json and the surface files into `dir`; false on a write error.
  bool write(const std::filesystem::path& dir) const {
    std::filesystem::create_directories(dir);
    const std::string d = dir.string() + "/";
    if (!io::writeFileAtomic(d + "macro_elements.json", json().dump())) return false;
    const int nu = gridPerMe * sector.meU, nv = gridPerMe * sector.meV;
    std::vector<io::GiftiLabel> table = {io::labelWithColour(0, "non-neocortex")};
    for (int k = 1; k <= sector.meU * sector.meV; ++k) table.push_back(io::labelWithColour(k, "me" + std::to_string(k)));
    for (int s = 0; s < 2; ++s) {
      TriangleMesh mesh;
      std::vector<int> labels;
      std::vector<io::NamedVertexArray> uv(2);
      uv[0].name = "u";
      uv[1].name = "v";
      for (int i = 0; i <= nu; ++i)
        for (int j = 0; j <= nv; ++j) {
          const double U = static_cast<double>(i) / nu, V = static_cast<double>(j) / nv;
          mesh.vertices.push_back(sector.map(U, V, s));
          const int me = meOf(U, V);
          labels.push_back(me);
          const int mu = (me - 1) / sector.meV, mv = (me - 1) % sector.meV;
          uv[0].values.push_back(U * sector.meU - mu);
          uv[1].values.push_back(V * sector.meV - mv);
        }
      for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
          const int a = i * (nv + 1) + j, b = a + nv + 1;
          mesh.triangles.push_back({a, b, b + 1});
          mesh.triangles.push_back({a, b + 1, a + 1});
        }
      const std::string name = s == 0 ? "white" : "pial";
      if (!io::writeGiftiSurface(d + name + ".surf.gii", mesh, "CortexRight")) return false;
      if (!io::writeGiftiLabels(d + name + ".macro_elements.label.gii", labels, table, "CortexRight")) return false;
      if (!io::writeGiftiMetrics(d + name + ".uv.func.gii", uv)) return false;
    }
    return true;
  }
};

}  // namespace bf::test
