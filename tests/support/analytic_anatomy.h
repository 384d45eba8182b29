// The anatomy stage's answer on the anatomy phantom, analytically: gyri
// labelled by the fundus circles (vertexGyri), each band's crest circle
// outside the medial wedge as its line of symmetry (the caps' crests are
// their poles: no line), no ribs, columns to the pial vertices and back (the
// exact normal offsets).  The input of the macro-element tests, so that what they
// measure is the macro-element stage alone.  Header-only, core types only.
// (Lines: the circle's closest points on the meshes, within the chord error of the circle.)
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "anatomy/gyral_anatomy.h"
#include "surfaces/triangle_bvh.h"
#include "volume/label_table.h"
#include "anatomy_phantom.h"

namespace bf::test {

inline GyralAnatomy analyticAnatomy(const AnatomyPhantom& ph) {
  GyralAnatomy a;
  // The lines are put on the meshes (as the anatomy traces them on edges): the analytic circle's closest points.
  const TriangleBvh whiteTree(ph.white), pialTree(ph.pial);
  a.whiteLabels = ph.vertexGyri();
  a.pialLabels = a.whiteLabels;
  a.columnEnds = ph.pial.vertices;
  a.pialColumnEnds = ph.white.vertices;
  for (int g = 1; g <= ph.N() + 1; ++g) {
    Gyrus gy;
    gy.id = g;
    gy.name = ph.gyri[g - 1].name;
    gy.atlasIndex = ph.gyri[g - 1].atlasIndex;
    gy.atlasCode = ph.gyri[g - 1].atlasCode;
    // One lobe per AAL lobe group of the phantom's gyri, in order of appearance.
    const int group = ph.gyri[g - 1].group;
    auto lobe = std::find_if(a.lobes.begin(), a.lobes.end(), [&](const Lobe& l) { return l.group == group; });
    if (lobe == a.lobes.end()) {
      Lobe l;
      l.id = static_cast<int>(a.lobes.size()) + 1;
      l.name = lobeGroupName(group);
      l.group = group;
      a.lobes.push_back(l);
      lobe = a.lobes.end() - 1;
    }
    lobe->gyri.push_back(g);
    gy.lobe = lobe->id;
    if (g > 1) gy.neighbours.push_back(g - 1);
    if (g <= ph.N()) gy.neighbours.push_back(g + 1);
    if (g > 1 && g <= ph.N()) {
      // The crest circle, sampled every degree outside the wedge (a degree inside its edges).
      for (int s = 0; s < 2; ++s) {
        const PhantomCircle& c = (s == 0 ? ph.crests[0] : ph.crests[1])[g - 1];
        Polyline3& line = s == 0 ? gy.symmetryWhite : gy.symmetryPial;
        const double w = ph.options.wedgeHalfAngleDeg + 1;
        for (double deg = 180 + w; deg <= 540 - w; deg += 1) {
          const double phi = deg * M_PI / 180;
          const Eigen::Vector3d p = ph.options.centre + Eigen::Vector3d(c.rho * std::cos(phi), c.rho * std::sin(phi), c.z);
          line.push_back((s == 0 ? whiteTree : pialTree).closestPoint(p).point);
        }
      }
    }
    a.gyri.push_back(gy);
  }
  for (int g = 1; g <= ph.N(); ++g) {
    SulcalBoundary b;
    b.gyrusA = g;
    b.gyrusB = g + 1;
    b.onFundus = true;
    a.boundaries.push_back(b);
  }
  return a;
}

}  // namespace bf::test
