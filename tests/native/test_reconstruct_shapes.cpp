// reconstructFromContours on stacks cut from analytic solids: every guarantee
// (closed, manifold, oriented outward, contour containment, volume, topology,
// no self-intersection), the analytic genus and component count, and the
// Hausdorff distance to the analytic surface below the bound of the method.
//
// The bound: the contours are exact sections (marching squares error
// ~ kappa * step^2, negligible), the first and last caps lie at most one
// spacing h inside the extreme of the solid (sections at (k + 1/2) h), and
// between two sections every surface triangle joins points of the two
// contours, or mid-height points over them, so it stays within the slab and
// within reach of both contours' sections of the true surface.  Its
// distance to the true surface is then at most the larger of h (vertical:
// caps, saddles of branching at mid-height) and the in-plane shift of the
// contour between adjacent sections, which for a surface of slope angle
// theta to the planes is h / tan(theta); where the tangent plane is nearly
// horizontal the surface is instead within h vertically.  Hence the stated
// bound  H <= h + step  (step: the in-plane sampling, covering the nearest-
// sample over-estimate of the distance measurement).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "analytic_stacks.h"
#include "contours/contour_nesting.h"
#include "reconstruct/checked_reconstruction.h"

namespace bf {
namespace {

using test::AnalyticSolid;
using V = Eigen::Vector3d;

constexpr double kSpacing = 0.7;  // section spacing h, mm (the thesis's 0.7 mm)
constexpr double kStep = 0.2;     // in-plane sampling of the contours, mm

// Every guarantee met, and the topology of a ball: one piece, genus 0, no cavity.
void expectOneBall(const SurfaceGuarantees& g) {
  EXPECT_EQ(g.firstFailure(), "");
  EXPECT_EQ(g.components, 1);
  EXPECT_EQ(g.genus, 0);
  EXPECT_EQ(g.cavities, 0);
}

void expectReconstruction(const AnalyticSolid& solid, const char* name, bool prismsOnly = false,
                          bool openCavities = false, double channelReach = 0, bool cutTunnels = false) {
  const ContourStack stack = test::stackFromSolid(solid, kSpacing, kStep);
  ReconstructionOptions options;
  options.prismsOnly = prismsOnly;
  options.openCavities = openCavities;
  options.cutTunnels = cutTunnels;
  if (channelReach > 0) options.channelReach = channelReach;
  auto r = reconstructAndCheck(stack, options);
  ASSERT_TRUE(r.isOk()) << r.message();
  const SurfaceGuarantees& g = r->guarantees;
  const auto& rec = r->reconstruction;
  std::printf("[%s] sections %zu, V %zu, T %zu, tets %zu, steiner %d, internal %d (skeleton %d), conflicts %d, "
              "prism slabs %d, channels %d, bridges %d, cuts %d, components %d, genus %d, volume %.3f / %.3f, first failure '%s' %s\n",
              name, stack.sections.size(), rec.surface.vertices.size(), rec.surface.triangles.size(),
              rec.solid.tetrahedra.size(), rec.steinerPoints, rec.internalPoints, rec.skeletonPoints,
              rec.unresolvedConflicts, rec.prismSlabs, rec.sulcalChannels, rec.bridges, rec.tunnelCuts, g.components, g.genus, g.enclosedVolume, g.solidVolume,
              g.firstFailure().c_str(), g.containmentProblem.c_str());
  EXPECT_TRUE(g.closed) << g.boundaryEdges << " boundary edges";
  EXPECT_TRUE(g.manifold) << g.nonManifoldEdges << " non-manifold edges, " << g.nonManifoldVertices
                          << " non-manifold vertices";
  EXPECT_TRUE(g.oriented) << g.misorientedEdges << " misoriented edges";
  EXPECT_TRUE(g.outward);
  EXPECT_TRUE(g.containment) << g.containmentProblem;
  EXPECT_TRUE(g.volumeMatches) << g.enclosedVolume << " vs " << g.solidVolume;
  EXPECT_TRUE(g.topologyConsistent) << g.eulerCharacteristic << " vs 2 x " << g.solidEulerCharacteristic;
  EXPECT_TRUE(g.selfIntersectionChecked && g.selfIntersectionFree);
  EXPECT_EQ(g.components, solid.components);
  EXPECT_EQ(g.genus, solid.genus);
  EXPECT_EQ(g.cavities, solid.cavities);
  if (prismsOnly) {
    // Every slab by prisms: the guarantees and the topology above are the
    // test; the staircase is not held to the Delaunay bound.
    EXPECT_EQ(rec.prismSlabs, static_cast<int>(stack.sections.size()) - 1);
    return;
  }
  const double h = test::hausdorff(rec.surface, test::sampleSurface(solid, 0.1), 1.0);
  const double bound = kSpacing + kStep;
  std::printf("[%s] Hausdorff %.3f mm (bound %.3f)\n", name, h, bound);
  EXPECT_LT(h, bound);
}

TEST(ReconstructShapes, Sphere) {
  AnalyticSolid s{[](const V& p) { return test::sphereSdf(p, V(0.1, -0.2, 0.05), 6.0); }, V(-6.5, -6.5, -6.5),
                  V(6.5, 6.5, 6.5), 1, 0};
  expectReconstruction(s, "sphere");
}

TEST(ReconstructShapes, TorusLyingAcrossSections) {
  // Axis in the section planes: sections go 1 -> 2 -> 1 contours (branching).
  AnalyticSolid s{[](const V& p) { return test::torusSdf(p, V(0, 0, 0), V(1, 0, 0), 5.0, 2.0); },
                  V(-2.5, -7.5, -7.5), V(2.5, 7.5, 7.5), 1, 1};
  expectReconstruction(s, "torus-across");
}

TEST(ReconstructShapes, TorusAlongSections) {
  // Axis along the section normal: annular sections (a hole in every section).
  AnalyticSolid s{[](const V& p) { return test::torusSdf(p, V(0, 0, 0), V(0, 0, 1), 5.0, 2.2); },
                  V(-7.5, -7.5, -2.5), V(7.5, 7.5, 2.5), 1, 1};
  expectReconstruction(s, "torus-along");
}

TEST(ReconstructShapes, DoubleTorus) {
  AnalyticSolid s{[](const V& p) {
                    return std::min(test::torusSdf(p, V(-4.2, 0, 0), V(0, 1, 0), 4.0, 1.6),
                                    test::torusSdf(p, V(4.2, 0, 0), V(0, 1, 0), 4.0, 1.6));
                  },
                  V(-10, -2, -6), V(10, 2, 6), 1, 2};
  expectReconstruction(s, "double-torus");
}

TEST(ReconstructShapes, HollowShell) {
  // Two nested surfaces: the inner one bounds a cavity (holes appear mid-stack).
  AnalyticSolid s{[](const V& p) { return std::max(p.norm() - 7.0, 4.0 - p.norm()); }, V(-7.5, -7.5, -7.5),
                  V(7.5, 7.5, 7.5), 2, 0, 1};
  expectReconstruction(s, "hollow-shell");
}

TEST(ReconstructShapes, YBranchingTube) {
  AnalyticSolid s{[](const V& p) {
                    return std::min({test::capsuleSdf(p, V(0, 0, -8), V(0, 0, 0), 2.0),
                                     test::capsuleSdf(p, V(0, 0, 0), V(-5, 0, 7), 2.0),
                                     test::capsuleSdf(p, V(0, 0, 0), V(5, 0, 7), 2.0)});
                  },
                  V(-7.5, -2.5, -10.5), V(7.5, 2.5, 9.5), 1, 0};
  expectReconstruction(s, "y-branch");
}

TEST(ReconstructShapes, ULegsMerge) {
  // Two legs rising from a bridge: 1 contour below, 2 above (n -> m with n < m).
  AnalyticSolid s{[](const V& p) {
                    return std::min({test::capsuleSdf(p, V(-5, 0, -4), V(5, 0, -4), 2.0),
                                     test::capsuleSdf(p, V(-5, 0, -4), V(-5, 0, 7), 2.0),
                                     test::capsuleSdf(p, V(5, 0, -4), V(5, 0, 7), 2.0)});
                  },
                  V(-7.5, -2.5, -6.5), V(7.5, 2.5, 9.5), 1, 0};
  expectReconstruction(s, "u-legs");
}

TEST(ReconstructShapes, TwoSeparateBlobs) {
  AnalyticSolid s{[](const V& p) {
                    return std::min(test::sphereSdf(p, V(-5, 0, 0), 3.5), test::sphereSdf(p, V(5, 1, 1.5), 3.0));
                  },
                  V(-9, -4, -4), V(9, 5, 5), 2, 0};
  expectReconstruction(s, "two-blobs");
}

// A ball cut by a thin slot (a sulcus) at 25 degrees to the sections,
// closed at one end and open to the outside at the other: 0.3 mm thick, so
// its cross-sections (0.71 mm wide holes) move 1.5 mm from section to
// section and never overlap.  The slabs alone close each hole off as a
// cavity; with openCavities the channels join them into the open slot: one
// component, genus 0, every guarantee, within the bound.
AnalyticSolid obliqueSlot() {
  return {[](const V& p) {
            const double theta = 25.0 * M_PI / 180.0;
            const V n(std::sin(theta), 0.0, std::cos(theta));
            const V along(std::cos(theta), 0.0, -std::sin(theta));  // in the slot, across y
            const double slot = std::max({std::abs(p.dot(n)) - 0.15, std::abs(p.y()) - 3.0, -4.0 - p.dot(along)});
            return std::max(p.norm() - 8.0, -slot);
          },
          V(-8.5, -8.5, -8.5), V(8.5, 8.5, 8.5), 1, 0};
}

TEST(ReconstructShapes, ObliqueSlotClosesIntoCavitiesWithoutChannels) {
  const ContourStack stack = test::stackFromSolid(obliqueSlot(), kSpacing, kStep);
  auto r = reconstructAndCheck(stack, ReconstructionOptions{});
  ASSERT_TRUE(r.isOk()) << r.message();
  std::printf("[oblique slot, no channels] components %d, genus %d\n", r->guarantees.components, r->guarantees.genus);
  // The overlap rule cannot see the slot: the test below is not vacuous.
  EXPECT_GT(r->guarantees.components, 3);
  EXPECT_EQ(r->guarantees.cavities, r->guarantees.components - 1);  // each hole closed off
  EXPECT_EQ(r->reconstruction.sulcalChannels, 0);
}

TEST(ReconstructShapes, ObliqueSlotReopenedBySulcalChannels) {
  expectReconstruction(obliqueSlot(), "oblique-slot", false, true);
}

// The dual: a ball with a thin blade (0.3 mm, 25 degrees to the sections)
// reaching out of it, whose cross-sections outside the ball never overlap.
// The Delaunay slabs join them (tetrahedra between near contours); the
// prisms, which join by overlap only, leave each an island, and with
// openCavities the bridges join them back: one component, genus 0, every
// guarantee.
AnalyticSolid obliqueBlade() {
  return {[](const V& p) {
            const double theta = 25.0 * M_PI / 180.0;
            const V n(std::sin(theta), 0.0, std::cos(theta));
            const V along(std::cos(theta), 0.0, -std::sin(theta));
            const double blade = std::max({std::abs(p.dot(n)) - 0.15, std::abs(p.y()) - 3.0, -p.dot(along),
                                           p.norm() - 9.0});
            return std::min(p.norm() - 5.0, blade);
          },
          V(-9.5, -9.5, -9.5), V(9.5, 9.5, 9.5), 1, 0};
}

TEST(ReconstructShapes, ObliqueBladeFallsApartInPrismsWithoutBridges) {
  const ContourStack stack = test::stackFromSolid(obliqueBlade(), kSpacing, kStep);
  ReconstructionOptions prisms;
  prisms.prismsOnly = true;
  auto r = reconstructAndCheck(stack, prisms);
  ASSERT_TRUE(r.isOk()) << r.message();
  std::printf("[oblique blade, no bridges] components %d, genus %d\n", r->guarantees.components, r->guarantees.genus);
  EXPECT_GT(r->guarantees.components, 1);
  EXPECT_EQ(r->guarantees.cavities, 0);
}

TEST(ReconstructShapes, ObliqueBladeJoinedByBridges) {
  expectReconstruction(obliqueBlade(), "oblique-blade", false, true);
  const ContourStack stack = test::stackFromSolid(obliqueBlade(), kSpacing, kStep);
  ReconstructionOptions prisms;
  prisms.prismsOnly = true;
  prisms.openCavities = true;
  auto r = reconstructAndCheck(stack, prisms);
  ASSERT_TRUE(r.isOk()) << r.message();
  const SurfaceGuarantees& g = r->guarantees;
  std::printf("[oblique blade, prisms + bridges] bridges %d, components %d, genus %d, first failure '%s'\n",
              r->reconstruction.bridges, g.components, g.genus, g.firstFailure().c_str());
  EXPECT_GT(r->reconstruction.bridges, 0);
  expectOneBall(g);
}

// The oblique blade's ball, its blade 11 mm long, with a pocket (issue 19,
// Colin27's pial across x): a bubble of radius 0.35 mm centred on section
// 13's plane, so that only that section cuts it (a closed hole, which the
// slabs alone cap into a cavity), open to the outside through a slit 0.2 mm
// thick lying between sections 13 and 14 that no section cuts.  One piece,
// genus 0.  A regression test of the pocket seen as a closed hole: here
// step 3's channels (sulcal_channels.cpp) already open it, as they do most
// of the pial's; the pial's remaining case (both slabs at the hole Delaunay
// slabs whose plain prisms differ, opened by step 4) is not reproduced by
// this shape.
AnalyticSolid bladeWithPocket() {
  return {[](const V& p) {
            const double theta = 25.0 * M_PI / 180.0;
            const V n(std::sin(theta), 0.0, std::cos(theta));
            const V along(std::cos(theta), 0.0, -std::sin(theta));
            const double blade = std::max({std::abs(p.dot(n)) - 0.15, std::abs(p.y()) - 3.0, -p.dot(along),
                                           p.norm() - 11.0});
            const double plane = -11.5 + 13.5 * kSpacing;  // section 13 (sections at lo + (k + 1/2) h)
            const V centre(-2.5, 0.0, plane);
            const double pocket = (p - centre).norm() - 0.35;
            const double slit = std::max({std::abs(p.z() - (plane + 0.35)) - 0.1, std::abs(p.y()) - 0.3,
                                          p.x() + 2.3});
            return std::max(std::min(p.norm() - 5.0, blade), -std::min(pocket, slit));
          },
          V(-11.5, -11.5, -11.5), V(11.5, 11.5, 11.5), 1, 0};
}

TEST(ReconstructShapes, PocketBetweenSectionsOpenedAtBladeSlabs) {
  const ContourStack stack = test::stackFromSolid(bladeWithPocket(), kSpacing, kStep);
  auto closed = reconstructAndCheck(stack, ReconstructionOptions{});
  ASSERT_TRUE(closed.isOk()) << closed.message();
  EXPECT_EQ(closed->guarantees.cavities, 1);  // the slabs cap the pocket: the test below is not vacuous
  ReconstructionOptions options;
  options.openCavities = true;
  options.cutTunnels = true;
  auto r = reconstructAndCheck(stack, options);
  ASSERT_TRUE(r.isOk()) << r.message();
  const SurfaceGuarantees& g = r->guarantees;
  std::printf("[blade with pocket] prism slabs %d, channels %d, bridges %d, components %d, genus %d, cavities %d, "
              "first failure '%s'\n",
              r->reconstruction.prismSlabs, r->reconstruction.sulcalChannels, r->reconstruction.bridges,
              g.components, g.genus, g.cavities, g.firstFailure().c_str());
  EXPECT_TRUE(g.selfIntersectionChecked && g.selfIntersectionFree);
  expectOneBall(g);
}

// A ball (radius 6 mm) with a pocket at its centre: a bubble of radius
// 0.35 mm on section 9's plane, so that only that section cuts it, open to
// the outside through a slit 0.2 mm thick between sections 9 and 10 that
// no section cuts (Colin27's pial across x at 0.5 mm: a tube of CSF one
// voxel wide whose other sections' contours are below the contour stage's
// minimum area).  One piece, genus 0.  With a reach of half a spacing
// (0.35 mm) the outside, 5.6 mm away across the overlap, is out of reach of
// steps 2-4 of the sulcal channels and of step 5's first two rounds (0.35,
// 1.4 mm): the pocket stays a cavity unless the unbounded round opens it.
AnalyticSolid ballWithDeepPocket() {
  return {[](const V& p) {
            const double plane = -6.5 + 9.5 * kSpacing;  // section 9 (sections at lo + (k + 1/2) h)
            const double pocket = (p - V(0.0, 0.0, plane)).norm() - 0.35;
            const double slit = std::max({std::abs(p.z() - (plane + 0.35)) - 0.1, std::abs(p.y()) - 0.3, -p.x()});
            return std::max(p.norm() - 6.0, -std::min(pocket, slit));
          },
          V(-6.5, -6.5, -6.5), V(6.5, 6.5, 6.5), 1, 0};
}

TEST(ReconstructShapes, DeepPocketOpenedBeyondTheChannelReach) {
  const ContourStack stack = test::stackFromSolid(ballWithDeepPocket(), kSpacing, kStep);
  ReconstructionOptions options;
  options.openCavities = true;
  options.cutTunnels = true;
  options.channelReach = 0.5;
  auto r = reconstructAndCheck(stack, options);
  ASSERT_TRUE(r.isOk()) << r.message();
  const SurfaceGuarantees& g = r->guarantees;
  std::printf("[ball with deep pocket] prism slabs %d, channels %d, components %d, genus %d, cavities %d, "
              "first failure '%s'\n",
              r->reconstruction.prismSlabs, r->reconstruction.sulcalChannels, g.components, g.genus, g.cavities,
              g.firstFailure().c_str());
  EXPECT_GE(r->reconstruction.sulcalChannels, 1);
  EXPECT_TRUE(g.selfIntersectionChecked && g.selfIntersectionFree);
  expectOneBall(g);
  // Without cavity opening the slabs cap the pocket: the test is not vacuous.
  auto closed = reconstructAndCheck(stack, ReconstructionOptions{});
  ASSERT_TRUE(closed.isOk()) << closed.message();
  EXPECT_EQ(closed->guarantees.cavities, 1);
}

// A ball split by a thin slot (0.3 mm, 25 degrees to the sections) from one
// side to the other and from its top down to 4 mm below the centre: one
// piece, genus 0.  Where the slot crosses a section, the section has two
// regions, and as the slot moves 1.5 mm from section to section the region
// on one side overlaps the other side's region in the next section: the
// overlap joins the two sides in every slab, which with their join below
// the slot closes cycles, i.e. tunnels.  Cutting the weakest link of each
// cycle leaves the slot open: genus 0.
AnalyticSolid obliqueCleft() {
  return {[](const V& p) {
            const double theta = 25.0 * M_PI / 180.0;
            const V n(std::sin(theta), 0.0, std::cos(theta));
            const V along(std::cos(theta), 0.0, -std::sin(theta));
            const double slot = std::max(std::abs(p.dot(n)) - 0.15, -4.0 - p.dot(along));
            return std::max(p.norm() - 8.0, -slot);
          },
          V(-8.5, -8.5, -8.5), V(8.5, 8.5, 8.5), 1, 0};
}

TEST(ReconstructShapes, ObliqueCleftHasTunnelsWithoutCuts) {
  const ContourStack stack = test::stackFromSolid(obliqueCleft(), kSpacing, kStep);
  ReconstructionOptions options;
  options.openCavities = true;
  auto r = reconstructAndCheck(stack, options);
  ASSERT_TRUE(r.isOk()) << r.message();
  std::printf("[oblique cleft, no cuts] components %d, genus %d, cavities %d\n", r->guarantees.components,
              r->guarantees.genus, r->guarantees.cavities);
  EXPECT_GT(r->guarantees.genus, 0);  // the test below is not vacuous
  EXPECT_EQ(r->reconstruction.tunnelCuts, 0);
}

TEST(ReconstructShapes, ObliqueCleftOpenedByTunnelCuts) {
  expectReconstruction(obliqueCleft(), "oblique-cleft", false, true, 0, true);
}

// A cylinder (radius 12 mm) with a blind bore from its bottom cap that
// forks in its last sections: genus 0, one piece, no cavity.  The bore's
// cross-sections are Colin27's pial contours 182/7 (the whole bore, up to
// section 1), 183/9, 183/10 and 183/11 (section 2: one leg ends here, one
// small branch) and 184/7 (section 3: the last of the main branch), moved
// to the origin.  The Delaunay slab between sections 2 and 3 opens the
// ending leg sideways into the main branch across the thin bar between
// them, which with their join in the slab below is a loop of the
// complement: a tunnel.  With cutTunnels that slab becomes prisms, which
// close the leg as a pit (step 5a, complement loops).
const std::vector<Eigen::Vector2d> kWhole = {{1.346, -3.369}, {1.646, -2.975}, {1.793, -2.504}, {2.034, -2.119},
    {2.535, -2.14}, {3.036, -2.17}, {3.499, -1.994}, {3.517, -1.627}, {3.015, -1.638}, {2.513, -1.673},
    {2.013, -1.626}, {1.541, -1.458}, {1.107, -1.204}, {0.677, -0.943}, {0.221, -0.731}, {-0.247, -0.548},
    {-0.698, -0.327}, {-1.064, 0.012}, {-1.2, 0.49}, {-1.193, 0.993}, {-1.219, 1.494}, {-1.542, 1.851},
    {-2.035, 1.934}, {-2.538, 1.918}, {-3.039, 1.888}, {-3.522, 1.998}, {-3.761, 2.428}, {-3.958, 2.884},
    {-4.438, 2.966}, {-4.935, 2.883}, {-5.433, 2.89}, {-5.74, 3.265}, {-5.78, 3.763}, {-5.645, 4.245},
    {-5.297, 4.591}, {-4.822, 4.503}, {-4.613, 4.075}, {-4.762, 3.595}, {-4.363, 3.454}, {-3.865, 3.519},
    {-3.384, 3.424}, {-3.135, 2.991}, {-2.726, 2.747}, {-2.224, 2.709}, {-1.73, 2.616}, {-1.24, 2.505},
    {-0.794, 2.29}, {-0.683, 1.812}, {-0.724, 1.31}, {-0.724, 0.809}, {-0.43, 0.429}, {0.052, 0.29},
    {0.535, 0.152}, {0.968, -0.101}, {1.36, -0.417}, {1.757, -0.725}, {2.207, -0.945}, {2.703, -1.014},
    {3.198, -0.932}, {3.676, -0.778}, {4.168, -0.727}, {4.431, -1.131}, {4.484, -1.63}, {4.493, -2.133},
    {4.456, -2.634}, {4.224, -3.062}, {3.775, -2.938}, {3.411, -2.596}, {2.928, -2.472}, {2.471, -2.64},
    {2.301, -3.107}, {2.17, -3.59}, {1.712, -3.675}};
const std::vector<Eigen::Vector2d> kLeg = {{1.353, -3.365}, {1.629, -2.967}, {1.83, -2.522}, {2.017, -2.082},
    {2.507, -2.041}, {2.988, -2.162}, {3.088, -2.429}, {2.616, -2.585}, {2.353, -2.981}, {2.165, -3.433},
    {1.723, -3.635}};
const std::vector<Eigen::Vector2d> kMain = {{1.29, -1.369}, {0.865, -1.102}, {0.397, -0.916}, {-0.052, -0.688},
    {-0.502, -0.462}, {-0.916, -0.178}, {-1.201, 0.231}, {-1.285, 0.725}, {-1.238, 1.226}, {-1.094, 1.707},
    {-0.795, 1.588}, {-0.686, 1.097}, {-0.619, 0.599}, {-0.329, 0.202}, {0.115, -0.034}, {0.577, -0.235},
    {1.021, -0.471}, {1.489, -0.655}, {1.885, -0.965}, {2.365, -1.089}, {2.869, -1.1}, {3.167, -1.407},
    {2.748, -1.637}, {2.245, -1.642}, {1.747, -1.573}};
const std::vector<Eigen::Vector2d> kSide = {{-3.676, 2.627}, {-3.478, 2.803}, {-3.219, 2.887}, {-2.949, 2.876},
    {-2.765, 2.689}, {-2.923, 2.502}, {-3.192, 2.463}, {-3.464, 2.487}};
const std::vector<Eigen::Vector2d> kTop = {{0.473, -0.824}, {0.001, -0.633}, {-0.434, -0.369}, {-0.854, -0.081},
    {-1.073, 0.363}, {-0.834, 0.62}, {-0.496, 0.239}, {-0.085, -0.057}, {0.382, -0.259}, {0.813, -0.53},
    {0.976, -0.882}};

ContourStack forkedBore() {
  ContourStack stack;
  stack.name = "forked-bore";
  for (int j = 0; j <= 6; ++j) {
    Section s;
    s.offset = j * kSpacing;
    Contour outer;
    for (int i = 0; i < 160; ++i) outer.emplace_back(12.0 * std::cos(i * M_PI / 80), 12.0 * std::sin(i * M_PI / 80));
    s.contours.push_back(outer);
    if (j < 2) s.contours.push_back(kWhole);
    if (j == 2) s.contours.insert(s.contours.end(), {kLeg, kMain, kSide});
    if (j == 3) s.contours.push_back(kTop);
    normalizeSection(s);
    stack.sections.push_back(std::move(s));
  }
  return stack;
}

TEST(ReconstructShapes, ForkedBoreHasAComplementLoopWithoutCuts) {
  auto r = reconstructAndCheck(forkedBore(), ReconstructionOptions{});
  ASSERT_TRUE(r.isOk()) << r.message();
  std::printf("[forked bore, no cuts] components %d, genus %d, cavities %d\n", r->guarantees.components,
              r->guarantees.genus, r->guarantees.cavities);
  EXPECT_EQ(r->guarantees.genus, 1);  // the test below is not vacuous
  EXPECT_EQ(r->reconstruction.complementLoopSlabs, 0);
}

TEST(ReconstructShapes, ForkedBorePitClosedByComplementLoops) {
  ReconstructionOptions options;
  options.cutTunnels = true;
  options.openCavities = true;
  auto r = reconstructAndCheck(forkedBore(), options);
  ASSERT_TRUE(r.isOk()) << r.message();
  const SurfaceGuarantees& g = r->guarantees;
  std::printf("[forked bore] prism slabs %d, complement loop slabs %d, components %d, genus %d, cavities %d\n",
              r->reconstruction.prismSlabs, r->reconstruction.complementLoopSlabs, g.components, g.genus,
              g.cavities);
  EXPECT_EQ(r->reconstruction.complementLoopSlabs, 1);
  expectOneBall(g);
}

// A lens whose widest section (2, radius 6 mm) has a small hole (radius
// 0.5 mm at (4.5, 0)) beyond the reach of its neighbours (radius 3.5 mm):
// in the prism slabs on both sides the hole's column opens into the
// neighbours' outside, so the ring of section 2 around the hole is a
// handle (genus 1; the Delaunay slabs open it alike), which an object known
// to be genus 0 cannot have: with cutTunnels one side's middle layer caps
// the hole (complement_caps.cpp) and it ends as a pit: genus 0, one cap.
ContourStack holedLens() {
  ContourStack stack;
  stack.name = "holed-lens";
  const double radius[5] = {2.0, 3.5, 6.0, 3.5, 2.0};
  auto circle = [](double cx, double r, int m) {
    Contour c;
    for (int i = 0; i < m; ++i) c.emplace_back(cx + r * std::cos(2 * M_PI * i / m), r * std::sin(2 * M_PI * i / m));
    return c;
  };
  for (int j = 0; j < 5; ++j) {
    Section s;
    s.offset = j * kSpacing;
    s.contours.push_back(circle(0.0, radius[j], 96));
    if (j == 2) s.contours.push_back(circle(4.5, 0.5, 24));
    normalizeSection(s);
    stack.sections.push_back(std::move(s));
  }
  return stack;
}

TEST(ReconstructShapes, HoledLensIsAHandleWithoutCuts) {
  for (bool prismsOnly : {true, false}) {
    ReconstructionOptions options;
    options.prismsOnly = prismsOnly;
    auto r = reconstructAndCheck(holedLens(), options);
    ASSERT_TRUE(r.isOk()) << r.message();
    EXPECT_EQ(r->guarantees.firstFailure(), "");
    EXPECT_EQ(r->guarantees.components, 1);
    EXPECT_EQ(r->guarantees.genus, 1) << "prisms only " << prismsOnly;  // the test below is not vacuous
    EXPECT_EQ(r->reconstruction.complementCaps, 0);
  }
}

TEST(ReconstructShapes, HoledLensHoleCappedAsAPit) {
  // Prism slabs, and Delaunay slabs (whose complement pieces join the
  // regions as the overlaps do: a cap converts one to prisms).
  for (bool prismsOnly : {true, false}) {
    ReconstructionOptions options;
    options.prismsOnly = prismsOnly;
    options.cutTunnels = true;
    options.openCavities = true;
    auto r = reconstructAndCheck(holedLens(), options);
    ASSERT_TRUE(r.isOk()) << r.message();
    const SurfaceGuarantees& g = r->guarantees;
    std::printf("[holed lens, prisms only %d] prism slabs %d, complement caps %d, components %d, genus %d, "
                "cavities %d\n",
                prismsOnly, r->reconstruction.prismSlabs, r->reconstruction.complementCaps, g.components, g.genus,
                g.cavities);
    expectOneBall(g);
    EXPECT_EQ(r->reconstruction.complementCaps, 1);
  }
}

// A ball (radius 6 mm) with a blob (radius 0.3 mm) beside its section 2,
// 0.3 mm off the next section's circle, which a thin spike (0.2 mm wide)
// from that circle reaches 0.1 mm into: one piece.  The Delaunay slabs cap
// the blob on both sides (an island); with cutTunnels the slab whose prisms
// join it through the spike's overlap becomes prisms (step 5a, islands).
ContourStack spikeTouchedIsland() {
  ContourStack stack;
  stack.name = "spike-touched-island";
  const double R = 6.0, gap = 0.3, blob = 0.3, reach = 0.1, halfWidth = 0.1;
  auto circle = [](double r, double cx, double step, double skip) {
    Contour c;
    const int n = std::max(8, static_cast<int>(std::ceil(2 * M_PI * r / step)));
    for (int i = 0; i < n; ++i) {
      const double t = 2 * M_PI * i / n;
      if (std::min(t, 2 * M_PI - t) > skip) c.emplace_back(cx + r * std::cos(t), r * std::sin(t));
    }
    return c;
  };
  auto radius = [&](int j) {
    const double z = -R + (j + 0.5) * kSpacing;
    return std::sqrt(R * R - z * z);
  };
  for (int j = 0; -R + (j + 0.5) * kSpacing < R; ++j) {
    Section s;
    s.offset = -R + (j + 0.5) * kSpacing;
    if (j == 3) {
      Contour c = circle(radius(j), 0.0, kStep, halfWidth / radius(j));
      c.emplace_back(radius(j) + gap + reach, 0.0);  // the spike, between the last point and the first
      s.contours.push_back(c);
    } else {
      s.contours.push_back(circle(radius(j), 0.0, kStep, -1.0));
    }
    if (j == 2) s.contours.push_back(circle(blob, radius(3) + gap + blob, 0.15, -1.0));
    normalizeSection(s);
    stack.sections.push_back(std::move(s));
  }
  return stack;
}

TEST(ReconstructShapes, SpikeTouchedIslandCappedWithoutCuts) {
  auto r = reconstructAndCheck(spikeTouchedIsland(), ReconstructionOptions{});
  ASSERT_TRUE(r.isOk()) << r.message();
  EXPECT_EQ(r->guarantees.components, 2);  // the test below is not vacuous
  EXPECT_EQ(r->reconstruction.islandSlabs, 0);
}

TEST(ReconstructShapes, SpikeTouchedIslandJoinedByPrisms) {
  ReconstructionOptions options;
  options.cutTunnels = true;
  auto r = reconstructAndCheck(spikeTouchedIsland(), options);
  ASSERT_TRUE(r.isOk()) << r.message();
  const SurfaceGuarantees& g = r->guarantees;
  std::printf("[spike-touched island] island slabs %d, components %d, genus %d, cavities %d\n",
              r->reconstruction.islandSlabs, g.components, g.genus, g.cavities);
  EXPECT_EQ(r->reconstruction.islandSlabs, 1);
  expectOneBall(g);
}

// A real cavity behind a wall thicker than the channels' reach (3 mm against
// 3 x 0.7 mm): openCavities says the object has no cavity, so the last step
// widens the reach and opens it, as the default reach (21 mm) opens it at
// once (without the option the sections keep it: the hollow-shell test
// above, so this one is not vacuous).
TEST(ReconstructShapes, ThickWalledCavityOpenedBeyondTheReach) {
  AnalyticSolid s{[](const V& p) { return std::max(p.norm() - 7.0, 4.0 - p.norm()); }, V(-7.5, -7.5, -7.5),
                  V(7.5, 7.5, 7.5), 2, 0, 1};
  const ContourStack stack = test::stackFromSolid(s, kSpacing, kStep);
  ReconstructionOptions options;
  options.openCavities = true;
  options.channelReach = 3.0;
  auto r = reconstructAndCheck(stack, options);
  ASSERT_TRUE(r.isOk()) << r.message();
  EXPECT_EQ(r->reconstruction.sulcalChannels, 1);
  EXPECT_TRUE(r->guarantees.selfIntersectionChecked && r->guarantees.selfIntersectionFree);
  expectOneBall(r->guarantees);
}

// The fallback alone (mid-height prisms in every slab) on the branching
// shapes: closed, manifold, oriented, contained, volume, no self-
// intersection, and the analytic genus and components.
TEST(ReconstructShapes, PrismsOnlyKeepEveryGuarantee) {
  const AnalyticSolid shapes[] = {
      {[](const V& p) { return test::torusSdf(p, V(0, 0, 0), V(1, 0, 0), 5.0, 2.0); }, V(-2.5, -7.5, -7.5),
       V(2.5, 7.5, 7.5), 1, 1},
      {[](const V& p) { return std::max(p.norm() - 7.0, 4.0 - p.norm()); }, V(-7.5, -7.5, -7.5), V(7.5, 7.5, 7.5),
       2, 0, 1},
      {[](const V& p) {
         return std::min({test::capsuleSdf(p, V(0, 0, -8), V(0, 0, 0), 2.0),
                          test::capsuleSdf(p, V(0, 0, 0), V(-5, 0, 7), 2.0),
                          test::capsuleSdf(p, V(0, 0, 0), V(5, 0, 7), 2.0)});
       },
       V(-7.5, -2.5, -10.5), V(7.5, 2.5, 9.5), 1, 0},
  };
  const char* names[] = {"prisms torus-across", "prisms hollow-shell", "prisms y-branch"};
  for (int i = 0; i < 3; ++i) expectReconstruction(shapes[i], names[i], true);
}

}  // namespace
}  // namespace bf
