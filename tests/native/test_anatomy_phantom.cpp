// The folded anatomy phantom (tests/support/anatomy_phantom.h) is what it
// claims, checked by independent means: the surface guarantees by counting
// (surfaces/surface_guarantees.h), self-intersection, closest-point distances,
// inside tests and convex hulls by CGAL, the fundus and crest circles against
// the closed-form profile and as the extrema of the depth below CGAL's convex
// hull, the atlas against the meshes (nearest voxel of the vertices, CGAL
// inside tests of voxel centres), and the files through the native readers.
#include <gtest/gtest.h>

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <random>
#include <set>

#include "../support/anatomy_phantom.h"
#include "cli_runner.h"
#include "core/json.h"
#include "io/file_io.h"
#include "io/mesh_reader.h"
#include "io/nifti_io.h"
#include "reconstruct/self_intersection.h"
#include "surfaces/surface_guarantees.h"

namespace bf::test {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<K::Point_3>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, CGAL::AABB_face_graph_triangle_primitive<Mesh>>>;

const AnatomyPhantom& phantom() {
  static const AnatomyPhantom ph = [] {
    const auto start = std::chrono::steady_clock::now();
    AnatomyPhantom p = makeAnatomyPhantom();
    std::printf("[phantom] built in %.2f s: %zu vertices, %zu triangles per surface, atlas %dx%dx%d\n",
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
                p.white.vertices.size(), p.white.triangles.size(), p.atlas.dims[0], p.atlas.dims[1],
                p.atlas.dims[2]);
    return p;
  }();
  return ph;
}

Mesh toCgal(const TriangleMesh& m) {
  Mesh sm;
  std::vector<Mesh::Vertex_index> v;
  for (const auto& p : m.vertices) v.push_back(sm.add_vertex(K::Point_3(p.x(), p.y(), p.z())));
  for (const auto& t : m.triangles) sm.add_face(v[t[0]], v[t[1]], v[t[2]]);
  return sm;
}

K::Point_3 pt(const Eigen::Vector3d& p) { return K::Point_3(p.x(), p.y(), p.z()); }

// Polar angle of p about the phantom's centre, from +z.
double polarAngle(const AnatomyPhantom& ph, const Eigen::Vector3d& p) {
  const Eigen::Vector3d q = p - ph.options.centre;
  return std::atan2(std::hypot(q.x(), q.y()), q.z());
}
double azimuth(const AnatomyPhantom& ph, const Eigen::Vector3d& p) {
  const Eigen::Vector3d q = p - ph.options.centre;
  return std::atan2(q.y(), q.x());
}
// Arc (mm, along the parallel) from p into the medial wedge: > 0 inside it.
double intoWedge(const AnatomyPhantom& ph, const Eigen::Vector3d& p) {
  const Eigen::Vector3d q = p - ph.options.centre;
  const double half = ph.options.wedgeHalfAngleDeg * M_PI / 180;
  return (half - (M_PI - std::abs(azimuth(ph, p)))) * std::hypot(q.x(), q.y());
}

TEST(AnatomyPhantom, MeshesAreClosedOrientedOutwardSpheres) {
  const AnatomyPhantom& ph = phantom();
  ASSERT_TRUE(ph.status) << ph.status.message();
  EXPECT_EQ(ph.white.triangles, ph.pial.triangles);
  for (const TriangleMesh* m : {&ph.white, &ph.pial}) {
    ASSERT_TRUE(validateTriangleMesh(*m));
    const SurfaceGuarantees g = checkSurfaceGuarantees(*m, {}, {}, {});
    EXPECT_TRUE(g.closed && g.manifold && g.oriented && g.outward) << g.toJson().dump();
    EXPECT_EQ(g.components, 1);
    EXPECT_EQ(g.genus, 0);
    double lo = 1e300, hi = 0, sum = 0;
    int count = 0;
    for (const auto& t : m->triangles)
      for (int c = 0; c < 3; ++c) {
        const double e = (m->vertices[t[c]] - m->vertices[t[(c + 1) % 3]]).norm();
        lo = std::min(lo, e);
        hi = std::max(hi, e);
        sum += e;
        ++count;
      }
    std::printf("[phantom] %s: %zu vertices, edges %.3f..%.3f mean %.3f mm, area %.0f mm2, volume %.0f mm3\n",
                m == &ph.white ? "white" : "pial", m->vertices.size(), lo, hi, sum / count, g.area,
                g.enclosedVolume);
    EXPECT_NEAR(sum / count, ph.options.targetEdge, 0.1 * ph.options.targetEdge);
    EXPECT_GT(lo, 0.3 * ph.options.targetEdge);
    EXPECT_LT(hi, 2.0 * ph.options.targetEdge);
  }
}

TEST(AnatomyPhantom, SurfacesDoNotIntersectThemselvesOrEachOther) {
  const AnatomyPhantom& ph = phantom();
  TriangleMesh both = ph.white;
  const int nv = static_cast<int>(both.vertices.size());
  both.vertices.insert(both.vertices.end(), ph.pial.vertices.begin(), ph.pial.vertices.end());
  for (const auto& t : ph.pial.triangles) both.triangles.push_back({t[0] + nv, t[1] + nv, t[2] + nv});
  const Result<SelfIntersection> hit = meshSelfIntersects(both);
  ASSERT_TRUE(hit) << hit.message();
  EXPECT_EQ(*hit, SelfIntersection::none);
}

// Each surface is the offset of the other by t: every pial vertex is outside
// the white at closest-point distance t, every white vertex inside the pial
// at t, and the column of white vertex v (to pial vertex v) is along the
// white mesh's normal there.
TEST(AnatomyPhantom, PialIsTheOffsetOfTheWhite) {
  const AnatomyPhantom& ph = phantom();
  const double t = ph.options.thickness;
  const Mesh white = toCgal(ph.white), pial = toCgal(ph.pial);
  Tree whiteTree(faces(white).first, faces(white).second, white),
      pialTree(faces(pial).first, faces(pial).second, pial);
  whiteTree.accelerate_distance_queries();
  pialTree.accelerate_distance_queries();
  const CGAL::Side_of_triangle_mesh<Mesh, K> insideWhite(white), insidePial(pial);
  double worstOut = 0, worstIn = 0;
  int wrongSide = 0;
  for (size_t v = 0; v < ph.pial.vertices.size(); ++v) {
    worstOut =
        std::max(worstOut, std::abs(std::sqrt(whiteTree.squared_distance(pt(ph.pial.vertices[v]))) - t));
    worstIn = std::max(worstIn, std::abs(std::sqrt(pialTree.squared_distance(pt(ph.white.vertices[v]))) - t));
    if (v % 7 == 0) {  // the inside tests cast rays: a sample suffices
      wrongSide += insideWhite(pt(ph.pial.vertices[v])) != CGAL::ON_UNBOUNDED_SIDE;
      wrongSide += insidePial(pt(ph.white.vertices[v])) != CGAL::ON_BOUNDED_SIDE;
    }
  }
  std::printf("[phantom] |closest distance - t|: pial to white %.4f, white to pial %.4f mm\n", worstOut,
              worstIn);
  EXPECT_LT(worstOut, 0.03);
  EXPECT_LT(worstIn, 0.03);
  EXPECT_EQ(wrongSide, 0);

  // Area-weighted vertex normals of the white mesh against the columns.
  std::vector<Eigen::Vector3d> normal(ph.white.vertices.size(), Eigen::Vector3d::Zero());
  for (const auto& tri : ph.white.triangles) {
    const Eigen::Vector3d n = (ph.white.vertices[tri[1]] - ph.white.vertices[tri[0]])
                                  .cross(ph.white.vertices[tri[2]] - ph.white.vertices[tri[0]]);
    for (int c = 0; c < 3; ++c) normal[tri[c]] += n;
  }
  double worstDeg = 0, worstEnd = 0;
  for (size_t v = 0; v < normal.size(); ++v) {
    const Eigen::Vector3d column = ph.pial.vertices[v] - ph.white.vertices[v];
    worstDeg = std::max(
        worstDeg, std::acos(std::min(1.0, column.normalized().dot(normal[v].normalized()))) * 180 / M_PI);
    if (v % 11 == 0)
      worstEnd = std::max(worstEnd, (ph.columnEnd(ph.white.vertices[v]) - ph.pial.vertices[v]).norm());
  }
  std::printf("[phantom] column vs white mesh normal: worst %.2f deg\n", worstDeg);
  EXPECT_LT(worstDeg, 2.0);
  EXPECT_LT(worstEnd, 1e-9);
}

// The circles against the closed-form profile, independently of the header's
// numerics: white fundi at r = R - A, theta_j = (2j + 1) pi / 2N, crests at
// r = R + A, theta = j pi / N; the pial circles t away from the white ones.
TEST(AnatomyPhantom, CirclesAreTheProfilesExtrema) {
  const AnatomyPhantom& ph = phantom();
  const PhantomOptions& o = ph.options;
  const int N = o.fundi;
  ASSERT_EQ(ph.fundi[0].size(), size_t(N));
  ASSERT_EQ(ph.crests[0].size(), size_t(N + 1));
  ASSERT_EQ(ph.gyri.size(), size_t(N + 1));
  for (int j = 0; j < N; ++j) {
    const double th = (2 * j + 1) * M_PI / (2 * N), r = o.radius - o.amplitude;
    EXPECT_NEAR(ph.fundi[0][j].rho, r * std::sin(th), 1e-9);
    EXPECT_NEAR(ph.fundi[0][j].z, o.centre.z() + r * std::cos(th), 1e-9);
    const PhantomCircle &w = ph.fundi[0][j], &p = ph.fundi[1][j];
    EXPECT_NEAR(std::hypot(w.rho - p.rho, w.z - p.z), o.thickness, 1e-9);
    // The fundus is concave: the pial circle is nearer the axis-centre than the white offset radially.
    EXPECT_NEAR(std::hypot(p.rho, p.z - o.centre.z()), r + o.thickness, 1e-9);  // normal is radial at r' = 0
  }
  for (int j = 0; j <= N; ++j) {
    const double th = j * M_PI / N, r = o.radius + o.amplitude;
    EXPECT_NEAR(ph.crests[0][j].rho, r * std::sin(th), 1e-9);
    EXPECT_NEAR(ph.crests[0][j].z, o.centre.z() + r * std::cos(th), 1e-9);
    EXPECT_NEAR(std::hypot(ph.crests[1][j].rho, ph.crests[1][j].z - o.centre.z()), r + o.thickness, 1e-9);
  }
  // The profile is extremal there: r' = 0 by central differences.
  for (int j = 0; j < N; ++j) {
    const double th = ph.fundusTheta(j), h = 1e-5;
    EXPECT_GT(ph.r(th + h), ph.r(th));
    EXPECT_GT(ph.r(th - h), ph.r(th));
  }
  EXPECT_GT(ph.minConcaveRadius, o.thickness + o.atlasOutside);
}

// The depth of a section point below the convex hull of the meridian
// section, from the closed-form profile alone: min over directions u of
// (max over the section of X . u) - p . u.
double sectionDepth(const AnatomyPhantom& ph, double h, const Eigen::Vector2d& p) {
  std::vector<Eigen::Vector2d> section;
  for (int i = 0; i <= 4000; ++i) section.push_back(ph.offsetProfile(M_PI * i / 4000, h));
  double best = 1e300;
  const double a0 = std::atan2(p.x(), p.y());
  for (int k = -300; k <= 300; ++k) {
    const double a = a0 + 0.3 * k / 300;
    const Eigen::Vector2d u(std::sin(a), std::cos(a));
    double support = -1e300;
    for (const auto& x : section) support = std::max(support, x.dot(u));
    best = std::min(best, support - p.dot(u));
  }
  return best;
}

// Depth = distance below the convex hull (CGAL convex_hull_3 of the mesh's
// vertices).  Along meridian strips, the deepest vertex near each fundus lies
// on the fundus circle; near each crest the depth falls to 0 on a band (where
// the surface touches its hull) centred on the crest circle.
TEST(AnatomyPhantom, FundiAndCrestsAreDepthExtrema) {
  const AnatomyPhantom& ph = phantom();
  const int N = ph.options.fundi;
  for (const PhantomSurface surface : {PhantomSurface::White, PhantomSurface::Pial}) {
    const int s = AnatomyPhantom::index(surface);
    const TriangleMesh& m = s == 0 ? ph.white : ph.pial;
    std::vector<K::Point_3> points;
    for (const auto& p : m.vertices) points.push_back(pt(p));
    Mesh hull;
    CGAL::convex_hull_3(points.begin(), points.end(), hull);
    std::vector<std::pair<Eigen::Vector3d, double>>
        planes;  // outward unit normal n, offset: n . x <= d inside
    for (auto f : faces(hull)) {
      std::vector<Eigen::Vector3d> c;
      for (auto v : vertices_around_face(halfedge(f, hull), hull)) {
        const auto& q = hull.point(v);
        c.emplace_back(q.x(), q.y(), q.z());
      }
      const Eigen::Vector3d n = (c[1] - c[0]).cross(c[2] - c[0]).normalized();
      planes.push_back({n, n.dot(c[0])});
    }
    auto depth = [&](const Eigen::Vector3d& p) {
      double d = 1e300;
      for (const auto& [n, off] : planes) d = std::min(d, off - n.dot(p));
      return d;
    };
    const double halfWindow = M_PI / (4 * N), touching = 0.01;
    double worstFundus = 0, worstCrest = 0, depthLo = 1e300, depthHi = 0, bandLo = 1e300, bandHi = 0;
    for (int a = 0; a < 16; ++a) {
      // A meridian strip: vertices within 0.6 mm of the half-plane at azimuth phi.
      const double phi = -M_PI + (a + 0.5) * 2 * M_PI / 16;
      const Eigen::Vector2d dir(std::cos(phi), std::sin(phi));
      std::vector<int> ids;
      std::vector<double> angle, dep;
      for (size_t v = 0; v < m.vertices.size(); ++v) {
        const Eigen::Vector3d q = m.vertices[v] - ph.options.centre;
        if (q.head<2>().dot(dir) < 0 || std::abs(q.x() * dir.y() - q.y() * dir.x()) > 0.6) continue;
        ids.push_back(static_cast<int>(v));
        angle.push_back(polarAngle(ph, m.vertices[v]));
        dep.push_back(depth(m.vertices[v]));
      }
      auto circleAngle = [&](const PhantomCircle& c) {
        return std::atan2(c.rho, c.z - ph.options.centre.z());
      };
      for (int j = 0; j < N; ++j) {
        const PhantomCircle& c = ph.fundi[s][j];
        const double centre = circleAngle(c);
        int best = -1;
        double edge = 0;
        for (size_t i = 0; i < ids.size(); ++i) {
          const double off = std::abs(angle[i] - centre);
          if (off > halfWindow) continue;
          if (best < 0 || dep[i] > dep[best]) best = static_cast<int>(i);
          if (off > 0.8 * halfWindow) edge = std::max(edge, dep[i]);
        }
        ASSERT_GE(best, 0);
        worstFundus = std::max(worstFundus, ph.distanceToCircle(m.vertices[ids[best]], c));
        depthLo = std::min(depthLo, dep[best]);
        depthHi = std::max(depthHi, dep[best]);
        EXPECT_LT(edge, dep[best] - 1.0) << "fundus " << j << " at azimuth " << phi;
      }
      for (int j = 0; j <= N; ++j) {
        const PhantomCircle& c = ph.crests[s][j];
        const double centre = circleAngle(c), radius = std::hypot(c.rho, c.z - ph.options.centre.z());
        double lo = 1e300, hi = -1e300, edge = 1e300, nearest = 1e300, nearestDepth = 0;
        for (size_t i = 0; i < ids.size(); ++i) {
          const double off = angle[i] - centre;
          if (std::abs(off) > halfWindow) continue;
          if (dep[i] < touching) {
            lo = std::min(lo, off);
            hi = std::max(hi, off);
          }
          if (std::abs(off) > 0.8 * halfWindow) edge = std::min(edge, dep[i]);
          const double d = ph.distanceToCircle(m.vertices[ids[i]], c);
          if (d < nearest) {
            nearest = d;
            nearestDepth = dep[i];
          }
        }
        EXPECT_LT(nearestDepth, touching) << "crest " << j << " at azimuth " << phi;
        EXPECT_GT(edge, 0.3) << "crest " << j << " at azimuth " << phi;
        if (j == 0 || j == N) continue;  // a pole: the band is a disc about it
        worstCrest = std::max(worstCrest, std::abs(0.5 * (lo + hi)) * radius);
        bandLo = std::min(bandLo, (hi - lo) * radius);
        bandHi = std::max(bandHi, (hi - lo) * radius);
      }
    }
    const PhantomCircle& f = ph.fundi[s][1];
    const double analytic = sectionDepth(ph, s == 0 ? 0 : ph.options.thickness,
                                         Eigen::Vector2d(f.rho, f.z - ph.options.centre.z()));
    std::printf(
        "[phantom] %s: hull %zu facets; fundus depth %.3f..%.3f mm (section hull %.3f, header %.3f); "
        "deepest vertex <= %.3f mm from its fundus; crest bands on the hull %.2f..%.2f mm wide, centred "
        "<= %.3f mm from the crest\n",
        s == 0 ? "white" : "pial", planes.size(), depthLo, depthHi, analytic, ph.foldDepth[s], worstFundus,
        bandLo, bandHi, worstCrest);
    EXPECT_LT(worstFundus, 0.8);
    EXPECT_LT(worstCrest, 0.5);
    EXPECT_NEAR(depthHi, analytic, 0.05);
    EXPECT_NEAR(depthLo, analytic, 0.1);
    EXPECT_NEAR(analytic, ph.foldDepth[s], 1e-3);
  }
}

// Nearest-voxel atlas labels at the white vertices near each fundus: superior
// to it the gyrus above; inferior the gyrus above until the border `atlasShift`
// along the surface, the gyrus below beyond.  Measured: the width of the
// displaced strip, the integral over distance of the fraction relabelled.
TEST(AnatomyPhantom, AtlasBordersLieTheShiftPastTheFundi) {
  const AnatomyPhantom& ph = phantom();
  const PhantomOptions& o = ph.options;
  const int N = o.fundi;
  const double R = o.radius - o.amplitude, shift = o.atlasShift;
  const double tolerance = 0.5 * std::sqrt(3.0) * o.voxelSize + 0.05;
  auto labelAt = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d x = ph.atlas.voxelOf(p);
    const int i = static_cast<int>(std::lround(x.x())), j = static_cast<int>(std::lround(x.y())),
              k = static_cast<int>(std::lround(x.z()));
    return ph.atlas.inside(i, j, k) ? ph.atlas.at(i, j, k) : -1;
  };
  const double bin = 0.25;
  double meanWidth = 0;
  for (int j = 0; j < N; ++j) {
    const double th = (2 * j + 1) * M_PI / (2 * N);
    const PhantomCircle fundus{th, R * std::sin(th), o.centre.z() + R * std::cos(th)};
    std::vector<double> relabelled(16, 0), all(16, 0);
    int wrong = 0, seen = 0;
    for (const auto& p : ph.white.vertices) {
      const double off = polarAngle(ph, p) - th;
      if (std::abs(off) > M_PI / (4 * N) || intoWedge(ph, p) > -2) continue;
      const double d = ph.distanceToCircle(p, fundus);
      const int label = labelAt(p), above = 2 * (j + 1), below = 2 * (j + 2);
      ++seen;
      if (off < 0) {
        wrong += label != above;
        continue;
      }
      if (d < 4) {
        const int b = static_cast<int>(d / bin);
        all[b] += 1;
        relabelled[b] += label == above;
      }
      if (std::abs(d - shift) > tolerance) wrong += label != (d < shift ? above : below);
    }
    double width = 0;
    for (int b = 0; b < 16; ++b)
      if (all[b] > 0) width += bin * relabelled[b] / all[b];
    std::printf(
        "[phantom] fundus %d: atlas border %.3f mm past it (nominal %.2f of arc), %d of %d vertices off\n", j,
        width, shift, wrong, seen);
    EXPECT_GT(seen, 1000);
    EXPECT_EQ(wrong, 0);
    // Each circle is horizontal: the rounding of its height to the grid
    // does not average out along it, but does over the circles.
    EXPECT_NEAR(width, shift, 0.25);
    meanWidth += width / N;
  }
  EXPECT_NEAR(meanWidth, shift, 0.1);
}

TEST(AnatomyPhantom, MedialWallIsUnlabelled) {
  const AnatomyPhantom& ph = phantom();
  const double half = ph.options.wedgeHalfAngleDeg * M_PI / 180;
  const LabelVolume& a = ph.atlas;
  int inside = 0, nearEdge = 0, labelled = 0;
  for (int k = 0; k < a.dims[2]; ++k)
    for (int j = 0; j < a.dims[1]; ++j)
      for (int i = 0; i < a.dims[0]; ++i) {
        const int label = a.at(i, j, k);
        if (!label) continue;
        ++labelled;
        const double phi = azimuth(ph, a.worldOf(i, j, k));
        inside += M_PI - std::abs(phi) <= half;
        nearEdge += M_PI - std::abs(phi) <= half + 5 * M_PI / 180;
      }
  std::printf("[phantom] atlas: %d labelled voxels, %d within 5 deg of the medial wall\n", labelled,
              nearEdge);
  EXPECT_EQ(inside, 0);
  EXPECT_GT(nearEdge, 500);
  // Vertices of both surfaces: unlabelled 1.5 mm inside the wedge, labelled 1.5 mm outside.
  for (const TriangleMesh* m : {&ph.white, &ph.pial}) {
    int bad = 0, count = 0;
    for (const auto& p : m->vertices) {
      const Eigen::Vector3d x = a.voxelOf(p);
      const int label = a.at(static_cast<int>(std::lround(x.x())), static_cast<int>(std::lround(x.y())),
                             static_cast<int>(std::lround(x.z())));
      const double into = intoWedge(ph, p);
      if (std::abs(into) < 1.5) continue;
      ++count;
      bad += into > 0 ? label != 0 : label == 0;
      EXPECT_EQ(ph.gyrusAt(p) == 0, into > 0);
    }
    EXPECT_EQ(bad, 0) << "of " << count;
  }
}

// The shell by CGAL's inside tests and distances on a random sample of voxel
// centres near the cortex: between the surfaces (outside the wedge) always
// labelled; farther than the margins from both, never.
TEST(AnatomyPhantom, AtlasCoversTheShell) {
  const AnatomyPhantom& ph = phantom();
  const PhantomOptions& o = ph.options;
  const Mesh white = toCgal(ph.white), pial = toCgal(ph.pial);
  Tree whiteTree(faces(white).first, faces(white).second, white),
      pialTree(faces(pial).first, faces(pial).second, pial);
  whiteTree.accelerate_distance_queries();
  pialTree.accelerate_distance_queries();
  const CGAL::Side_of_triangle_mesh<Mesh, K> insideWhite(whiteTree), insidePial(pialTree);
  std::mt19937 rng(7);
  const LabelVolume& a = ph.atlas;
  std::uniform_int_distribution<int> di(0, a.dims[0] - 1), dj(0, a.dims[1] - 1), dk(0, a.dims[2] - 1);
  int between = 0, beyond = 0, bad = 0;
  for (int n = 0; n < 400000 && between + beyond < 30000; ++n) {
    const int i = di(rng), j = dj(rng), k = dk(rng);
    const Eigen::Vector3d p = a.worldOf(i, j, k);
    const double r = (p - o.centre).norm();
    if (r < o.radius - o.amplitude - 3 || r > o.radius + o.amplitude + o.thickness + 3) continue;
    if (std::abs(intoWedge(ph, p)) < 0.5) continue;
    const bool inW = insideWhite(pt(p)) == CGAL::ON_BOUNDED_SIDE,
               inP = insidePial(pt(p)) == CGAL::ON_BOUNDED_SIDE;
    const double dW = std::sqrt(whiteTree.squared_distance(pt(p))),
                 dP = std::sqrt(pialTree.squared_distance(pt(p)));
    const int label = a.at(i, j, k);
    if (!inW && inP && intoWedge(ph, p) < 0) {
      ++between;
      bad += label == 0;
    } else if ((inW && dW > o.atlasInside + 0.05) || (!inP && dP > o.atlasOutside + 0.05) ||
               intoWedge(ph, p) > 0) {
      ++beyond;
      bad += label != 0;
    } else if (!inW || !inP) {
      // Within a margin: labelled (unless in the wedge, handled above).
      if (dW < o.atlasInside - 0.05 || dP < o.atlasOutside - 0.05) bad += label == 0;
    }
  }
  std::printf("[phantom] shell sample: %d voxels between the surfaces, %d beyond the margins, %d wrong\n",
              between, beyond, bad);
  EXPECT_GT(between, 3000);
  EXPECT_GT(beyond, 3000);
  EXPECT_EQ(bad, 0);
}

TEST(AnatomyPhantom, TableParsesWithLobesTopToBottom) {
  const AnatomyPhantom& ph = phantom();
  const Result<LabelTable> table = parseLabelTable(ph.tableText);
  ASSERT_TRUE(table) << table.message();
  ASSERT_EQ(table->labels.size(), ph.gyri.size());
  std::set<int> atlasValues(ph.atlas.data.begin(), ph.atlas.data.end());
  std::set<int> expected{0};
  const int G = static_cast<int>(ph.gyri.size());
  for (int g = 1; g <= G; ++g) {
    const AtlasLabel* l = table->find(2 * g);
    ASSERT_NE(l, nullptr);
    EXPECT_EQ(l->name, "Phantom_G" + std::to_string(g) + "_R");
    EXPECT_EQ(l->code % 10, 2);  // right
    const std::string lobe = lobeGroupName(l->code / 1000);
    EXPECT_EQ(lobe, g <= G / 3 ? "frontal" : g <= 2 * G / 3 ? "parietal" : "temporal") << g;
    EXPECT_EQ(ph.table.find(2 * g)->code, l->code);
    expected.insert(2 * g);
  }
  EXPECT_EQ(atlasValues, expected);
}

// gyrusAt and slopeAt of the vertices against the vertex's own polar angle
// (a white vertex's polar angle is its profile parameter); a pial vertex has
// the gyrus and slope of its column's white vertex.
TEST(AnatomyPhantom, TruthQueriesAgreeWithTheVertices) {
  const AnatomyPhantom& ph = phantom();
  const int N = ph.options.fundi;
  int bad = 0;
  for (size_t v = 0; v < ph.white.vertices.size(); v += 3) {
    const Eigen::Vector3d& w = ph.white.vertices[v];
    const double th = polarAngle(ph, w);
    int g = 1 + static_cast<int>(std::floor(th / (M_PI / N) + 0.5));
    g = std::min(g, N + 1);
    const int expected = intoWedge(ph, w) > 1e-9 ? 0 : g;
    if (std::abs(intoWedge(ph, w)) < 1e-6) continue;
    // On a fundus or crest (none by construction, but ties are not errors).
    if (std::abs(std::remainder(th, M_PI / (2 * N))) < 1e-9) continue;
    bad += ph.gyrusAt(w) != expected;
    bad += ph.gyrusAt(ph.pial.vertices[v]) != expected;
    const double crest = (g - 1) * M_PI / N;
    const int slope = th > crest ? 1 : -1;
    bad += ph.slopeAt(w) != slope;
    bad += ph.slopeAt(ph.pial.vertices[v]) != slope;
    const double toFundus = std::min(ph.distanceToFundus(w, PhantomSurface::White), 1e9);
    double expectedFundus = 1e300;
    for (int j = 0; j < N; ++j) {
      const double f = (2 * j + 1) * M_PI / (2 * N), r = ph.options.radius - ph.options.amplitude;
      const Eigen::Vector3d q = w - ph.options.centre;
      expectedFundus = std::min(
          expectedFundus, std::hypot(std::hypot(q.x(), q.y()) - r * std::sin(f), q.z() - r * std::cos(f)));
    }
    bad += std::abs(toFundus - expectedFundus) > 1e-9;
    // Within its gyrus a white point is nearer its crest than the gyrus's fundi are.
    const double rc = ph.options.radius + ph.options.amplitude, rf = ph.options.radius - ph.options.amplitude;
    bad += ph.distanceToCrest(w, g, PhantomSurface::White) >
           std::sqrt(rc * rc + rf * rf - 2 * rc * rf * std::cos(M_PI / (2 * N))) + 1e-6;
  }
  EXPECT_EQ(bad, 0);
  // The per-vertex arrays; the geodesic distance on the white against the
  // mesh's own meridian: near a fundus it exceeds the straight distance by
  // the curvature's sag only.
  const std::vector<int> gyri = ph.vertexGyri(), slopes = ph.vertexSlopes();
  ASSERT_EQ(gyri.size(), ph.white.vertices.size());
  int mismatches = 0;
  double worstSag = 0;
  for (size_t v = 0; v < gyri.size(); v += 5) {
    mismatches += gyri[v] != ph.gyrusAt(ph.white.vertices[v]) || slopes[v] != ph.slopeAt(ph.pial.vertices[v]);
    const double geo = ph.geodesicDistanceToFundus(ph.white.vertices[v], PhantomSurface::White);
    const double straight = ph.distanceToFundus(ph.white.vertices[v], PhantomSurface::White);
    if (straight < 2) worstSag = std::max(worstSag, geo - straight);
    mismatches += geo < straight - 1e-9;
  }
  EXPECT_EQ(mismatches, 0);
  EXPECT_LT(worstSag, 0.05);
  EXPECT_TRUE(ph.inMedialWall(ph.options.centre + Eigen::Vector3d(-10, 0, 0)));
  EXPECT_FALSE(ph.inMedialWall(ph.options.centre + Eigen::Vector3d(10, 0, 0)));
  EXPECT_FALSE(ph.footOf(ph.options.centre).found);
  // Folds too tight for the thickness: refused, with the reason.
  PhantomOptions tight;
  tight.fundi = 8;
  const AnatomyPhantom refused = makeAnatomyPhantom(tight);
  EXPECT_FALSE(refused.status.isOk());
  EXPECT_NE(refused.status.message().find("concave radius"), std::string::npos) << refused.status.message();
  EXPECT_TRUE(refused.white.vertices.empty());
}

// The program's files through the native readers.
TEST(AnatomyPhantom, FilesRoundTrip) {
  const AnatomyPhantom& ph = phantom();
  const auto dir = scratchDir("anatomy_phantom_files");
  const std::string cmd = std::string("'") + BF_ANATOMY_PHANTOM + "' '" + dir.string() + "'";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  for (const char* name : {"white", "pial"}) {
    const Result<TriangleMesh> m = io::readMesh((dir / (std::string(name) + ".ply")).string());
    ASSERT_TRUE(m) << m.message();
    const TriangleMesh& ref = name[0] == 'w' ? ph.white : ph.pial;
    ASSERT_EQ(m->vertices.size(), ref.vertices.size());
    EXPECT_EQ(m->triangles, ref.triangles);
    double worst = 0;
    for (size_t v = 0; v < ref.vertices.size(); ++v)
      worst = std::max(worst, (m->vertices[v] - ref.vertices[v]).norm());
    EXPECT_LT(worst, 1e-4) << name;  // float32
  }
  const Result<LabelVolume> atlas = io::readLabelVolume((dir / "atlas.nii.gz").string());
  ASSERT_TRUE(atlas) << atlas.message();
  EXPECT_EQ(atlas->dims, ph.atlas.dims);
  EXPECT_LT((atlas->voxelToWorld - ph.atlas.voxelToWorld).norm(), 1e-5);
  EXPECT_TRUE(atlas->data == ph.atlas.data);
  const Result<std::string> table = io::readTextFile((dir / "atlas.txt").string());
  ASSERT_TRUE(table);
  EXPECT_EQ(*table, ph.tableText);
  const Result<std::string> text = io::readTextFile((dir / "truth.json").string());
  ASSERT_TRUE(text);
  const Result<Json> truth = parseJson(*text);
  ASSERT_TRUE(truth) << truth.message();
  const Json* pial = truth->find("pial");
  ASSERT_NE(pial, nullptr);
  const Json* fundi = pial->find("fundi");
  ASSERT_NE(fundi, nullptr);
  ASSERT_EQ(fundi->size(), ph.fundi[1].size());
  for (size_t j = 0; j < fundi->size(); ++j) {
    EXPECT_NEAR((*fundi)[j].find("rho")->asNumber(), ph.fundi[1][j].rho, 1e-9);
    EXPECT_NEAR((*fundi)[j].find("z")->asNumber(), ph.fundi[1][j].z, 1e-9);
  }
  EXPECT_EQ(truth->find("medial_wall")->find("half_angle_deg")->asNumber(), ph.options.wedgeHalfAngleDeg);
  EXPECT_EQ(truth->find("gyri")->size(), ph.gyri.size());

  // Peers: nibabel reads the atlas (shape, affine, label counts, and an
  // index-weighted sum that catches a transposed or flipped grid), VTK the
  // surfaces (counts, bounds).
  const std::string script = R"(import json, sys
import nibabel as nib, numpy as np, vtk
im = nib.load(sys.argv[1] + '/atlas.nii.gz')
d = np.asarray(im.dataobj).astype(np.int64)
i, j, k = np.indices(d.shape)
v, c = np.unique(d, return_counts=True)
out = {'shape': list(d.shape), 'affine': im.affine.tolist(), 'labels': v.tolist(), 'counts': c.tolist(),
       'weighted': int(np.sum(d * (i + 7 * j + 13 * k)))}
for name in ('white', 'pial'):
    r = vtk.vtkPLYReader()
    r.SetFileName(sys.argv[1] + '/' + name + '.ply')
    r.Update()
    m = r.GetOutput()
    out[name] = {'points': m.GetNumberOfPoints(), 'cells': m.GetNumberOfCells(), 'bounds': list(m.GetBounds())}
json.dump(out, open(sys.argv[1] + '/peer.json', 'w'))
)";
  ASSERT_TRUE(io::writeFileAtomic((dir / "peer.py").string(), script));
  const std::string peer = "/usr/bin/python3 '" + (dir / "peer.py").string() + "' '" + dir.string() + "'";
  ASSERT_EQ(std::system(peer.c_str()), 0) << peer;
  const Result<std::string> peerText = io::readTextFile((dir / "peer.json").string());
  ASSERT_TRUE(peerText);
  const Result<Json> answer = parseJson(*peerText);
  ASSERT_TRUE(answer) << answer.message();
  const Json& shape = *answer->find("shape");
  for (int a = 0; a < 3; ++a) EXPECT_EQ(shape[a].asNumber(), ph.atlas.dims[a]);
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      EXPECT_NEAR((*answer->find("affine"))[r][c].asNumber(), ph.atlas.voxelToWorld(r, c), 1e-5);
  std::map<int, double> counts;
  long long weighted = 0;
  for (int k = 0; k < ph.atlas.dims[2]; ++k)
    for (int j = 0; j < ph.atlas.dims[1]; ++j)
      for (int i = 0; i < ph.atlas.dims[0]; ++i) {
        const int label = ph.atlas.at(i, j, k);
        counts[label] += 1;
        weighted += static_cast<long long>(label) * (i + 7 * j + 13 * k);
      }
  const Json &labels = *answer->find("labels"), &labelCounts = *answer->find("counts");
  ASSERT_EQ(labels.size(), counts.size());
  for (size_t n = 0; n < labels.size(); ++n)
    EXPECT_EQ(labelCounts[n].asNumber(), counts[static_cast<int>(labels[n].asNumber())]);
  EXPECT_EQ(answer->find("weighted")->asNumber(), static_cast<double>(weighted));
  for (const char* name : {"white", "pial"}) {
    const TriangleMesh& ref = name[0] == 'w' ? ph.white : ph.pial;
    const Json& m = *answer->find(name);
    EXPECT_EQ(m.find("points")->asNumber(), static_cast<double>(ref.vertices.size()));
    EXPECT_EQ(m.find("cells")->asNumber(), static_cast<double>(ref.triangles.size()));
    Eigen::Vector3d lo = ref.vertices[0], hi = ref.vertices[0];
    for (const auto& p : ref.vertices) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR((*m.find("bounds"))[2 * a].asNumber(), lo[a], 1e-4);
      EXPECT_NEAR((*m.find("bounds"))[2 * a + 1].asNumber(), hi[a], 1e-4);
    }
  }
}

}  // namespace
}  // namespace bf::test
