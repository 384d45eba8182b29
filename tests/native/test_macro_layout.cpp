// The macro-element layout (shared/macro: label_border_refinement,
// gyral_faces, polygon_parameterization, quad_layout) on the analytic
// anatomy phantom (tests/support/anatomy_phantom.h): gyri labelled by their
// analytic fundi, the bands' crest circles outside the medial wedge as
// lines of symmetry.  Truth: every band is split along its crest, every
// element lies in one analytic gyrus and slope, every side is shared whole.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include <Eigen/Geometry>

#include "macro/gyral_faces.h"
#include "macro/label_border_refinement.h"
#include "macro/quad_layout.h"
#include "../support/analytic_anatomy.h"

namespace bf {
namespace {

TEST(MacroLayout, PhantomIsConformingAndPure) {
  test::PhantomOptions o;
  o.targetEdge = 1.0;
  const test::AnatomyPhantom ph = test::makeAnatomyPhantom(o);
  ASSERT_TRUE(ph.status) << ph.status.message();
  const GyralAnatomy anatomy = test::analyticAnatomy(ph);
  LayoutMesh lm = refineAlongLabelBorders(ph.white, anatomy.whiteLabels);
  const GyralFaces faces = cutGyraIntoFaces(lm, anatomy);
  EXPECT_EQ(faces.linesKept, ph.N() - 1);
  EXPECT_EQ(faces.linesDropped, 0);
  // Two slopes per band, one face per cap.
  EXPECT_EQ(static_cast<int>(faces.gyrusOfFace.size()), 2 * (ph.N() - 1) + 2);
  auto layout = buildQuadLayout(lm, faces);
  ASSERT_TRUE(layout) << layout.message();
  EXPECT_EQ(layout->tJunctions, 0);
  const TriangleMesh& mesh = lm.mesh();
  const std::vector<int> slopes = ph.vertexSlopes();
  const std::vector<int> gyri = ph.vertexGyri();
  const int n = static_cast<int>(ph.white.vertices.size());
  std::map<int, int> perGyrus;
  double maxCornerDeg = 0, minCornerDeg = 360;
  for (const LayoutElement& e : layout->elements) {
    ++perGyrus[e.gyrus];
    // Purity: the input vertices of the element more than 1.5 mm from its sides.
    std::set<int> verts;
    for (int t : e.triangles)
      for (int v : mesh.triangles[t])
        if (v < n) verts.insert(v);
    std::map<std::pair<int, int>, int> votes;
    int counted = 0;
    for (int v : verts) {
      const Eigen::Vector3d p = mesh.vertices[v];
      if (ph.distanceToFundus(p, test::PhantomSurface::White) < 1.5 ||
          (gyri[v] > 1 && gyri[v] <= ph.N() && ph.distanceToCrest(p, gyri[v], test::PhantomSurface::White) < 1.5))
        continue;
      ++votes[{gyri[v], gyri[v] == 1 || gyri[v] == ph.N() + 1 ? 0 : slopes[v]}];
      ++counted;
    }
    int best = 0;
    for (const auto& [key, c] : votes) best = std::max(best, c);
    if (counted > 20) EXPECT_GE(best, 0.99 * counted) << "element of gyrus " << e.gyrus;
    // Sides: 4, each shared whole (the layout checked it) and at least one edge long.
    for (int s = 0; s < 4; ++s) EXPECT_GE(e.sides[s].size(), 2u);
    // Corners: the element's interior angle at each, between its two sides 4 mm out (the scale of the
    // patches' knot spans, not of the zig-zag of a label border's mesh edges), signed about the element's normal there.
    // No corner may be near flat or reflex: the caps' poles (300 degrees between the medial wall's two
    // edges) and the middles of their fundi (180) were corners, and their hexahedra folded.  Measured:
    // 62.7 to 148.2 degrees (the poles' halves 136 to 148).
    auto along = [&](const std::vector<int>& side, bool fromEnd) {
      const int n = static_cast<int>(side.size());
      const Eigen::Vector3d c = mesh.vertices[side[fromEnd ? n - 1 : 0]];
      double s = 0;
      for (int i = 1; i < n; ++i) {
        const Eigen::Vector3d p = mesh.vertices[side[fromEnd ? n - 1 - i : i]];
        s += (p - mesh.vertices[side[fromEnd ? n - i : i - 1]]).norm();
        if (s >= 4.0 || i == n - 1) return Eigen::Vector3d(p - c);
      }
      return Eigen::Vector3d(Eigen::Vector3d::Zero());
    };
    for (int k = 0; k < 4; ++k) {
      const int c = e.corners[k];
      Eigen::Vector3d normal = Eigen::Vector3d::Zero();
      for (int t : e.triangles) {
        const auto& tr = mesh.triangles[t];
        if (tr[0] == c || tr[1] == c || tr[2] == c)
          normal += (mesh.vertices[tr[1]] - mesh.vertices[tr[0]]).cross(mesh.vertices[tr[2]] - mesh.vertices[tr[0]]);
      }
      const Eigen::Vector3d a = along(e.sides[k], false), b = along(e.sides[(k + 3) % 4], true);
      double angle = std::atan2(normal.normalized().dot(a.cross(b)), a.dot(b)) * 180 / M_PI;
      if (angle < 0) angle += 360;
      maxCornerDeg = std::max(maxCornerDeg, angle);
      minCornerDeg = std::min(minCornerDeg, angle);
    }
  }
  EXPECT_LT(maxCornerDeg, 160.0);
  EXPECT_GT(minCornerDeg, 30.0);
  for (int g = 2; g <= ph.N(); ++g) EXPECT_GE(perGyrus[g], 2) << "band " << g;
  // Every neocortical triangle is in an element.
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
    if (lm.labels()[t] >= 0) EXPECT_GE(layout->elementOfTriangle[t], 0);
  std::printf("phantom layout: %zu elements, %d faces (%d split), %d cuts, corner angles %.1f to %.1f deg\n",
              layout->elements.size(), layout->faces, layout->splitFaces, layout->cuts, minCornerDeg, maxCornerDeg);
  for (const auto& [g, c] : perGyrus) std::printf("  gyrus %d: %d elements\n", g, c);
}

}  // namespace
}  // namespace bf
