// Smoothing and its contact correction on hand-made raw contours.
#include <gtest/gtest.h>

#include <cmath>

#include "contours/contour_smoothing.h"
#include "contours/polygon_geometry.h"

namespace bf {
namespace {

// Square [x0, x0+side] x [y0, y0+side] sampled every `step` along its edges (CCW).
Contour sampledSquare(double x0, double y0, double side, double step) {
  Contour c;
  const int n = static_cast<int>(std::round(side / step));
  for (int i = 0; i < n; ++i) c.emplace_back(x0 + i * step, y0);
  for (int i = 0; i < n; ++i) c.emplace_back(x0 + side, y0 + i * step);
  for (int i = 0; i < n; ++i) c.emplace_back(x0 + side - i * step, y0 + side);
  for (int i = 0; i < n; ++i) c.emplace_back(x0, y0 + side - i * step);
  return c;
}

TEST(ContourSmoothing, CircleIsResampledUniformlyAndStaysOnTheCircle) {
  Contour raw;
  const double r = 6;
  for (int i = 0; i < 90; ++i) raw.emplace_back(r * std::cos(2 * M_PI * i / 90), r * std::sin(2 * M_PI * i / 90));
  SmoothingOptions o;
  o.sampleSpacing = o.voxelSize = 0.5;
  o.pointSpacing = 0.5;
  auto c = fitAndResample(raw, smoothingFor(raw, o), o);
  ASSERT_TRUE(c.isOk()) << c.message();
  EXPECT_NEAR(static_cast<double>(c->size()), 2 * M_PI * r / 0.5, 1.0);
  // Dierckx's fit spends its residual budget F = S on as few knots as
  // possible, so even exact data deviate by about sigma = s' h in RMS.
  const double sigma = kDefaultRelativeSmoothing * 0.5;
  double sum2 = 0;
  for (size_t i = 0; i < c->size(); ++i) {
    const double e = (*c)[i].norm() - r;
    sum2 += e * e;
    EXPECT_LT(std::abs(e), 2 * sigma);
    EXPECT_NEAR(((*c)[(i + 1) % c->size()] - (*c)[i]).norm(), 0.5, 0.02);
  }
  EXPECT_LT(std::sqrt(sum2 / c->size()), 1.2 * sigma);
  // S = m (s' h)^2.
  EXPECT_DOUBLE_EQ(smoothingFor(raw, o), 90 * std::pow(kDefaultRelativeSmoothing * 0.5, 2));
}

TEST(ContourSmoothing, TinyContoursGetAtLeastEightPoints) {
  Contour raw = {{0, 0}, {0.5, 0}, {0.5, 0.5}, {0, 0.5}};
  SmoothingOptions o;
  o.sampleSpacing = o.voxelSize = 0.5;
  auto out = smoothSectionContours({raw}, o);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_GE(out[0].size(), static_cast<size_t>(kMinContourPoints));
}

TEST(ContourSmoothing, ContactsAreCorrectedDownToTheRawPolygon) {
  // Two squares 0.02 mm apart, closer than the contact tolerance (0.1 x 0.5 mm):
  // smoothing cannot separate them, so both end as their raw polygons,
  // after refits with halved S and an interpolating fit.
  SmoothingOptions o;
  o.sampleSpacing = o.voxelSize = 0.5;
  std::vector<Contour> raw = {sampledSquare(0, 0, 5, 0.5), sampledSquare(5.02, 0, 5, 0.5)};
  SmoothingStats stats;
  auto out = smoothSectionContours(raw, o, &stats);
  EXPECT_EQ(stats.rawFallbacks, 2);
  EXPECT_GE(stats.refits, 2 * 10);
  EXPECT_EQ(out[0], raw[0]);
  EXPECT_EQ(out[1], raw[1]);
  EXPECT_TRUE(findEdgeConflicts(out).empty());
  // Far apart, the same squares are smoothed (corners rounded) with no correction.
  SmoothingStats apart;
  raw[1] = sampledSquare(8, 0, 5, 0.5);
  out = smoothSectionContours(raw, o, &apart);
  EXPECT_EQ(apart.refits, 0);
  EXPECT_EQ(apart.rawFallbacks, 0);
  EXPECT_NE(out[0].size(), raw[0].size());
  ConflictSearchOptions contact;
  contact.tolerance = kContactToleranceCells * 0.5;
  EXPECT_TRUE(findEdgeConflicts(out, contact).empty());
}

}  // namespace
}  // namespace bf
