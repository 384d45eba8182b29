// An analytic finite-element model for the tests of the element stage's
// core and exports: a sector of a spherical shell, white radius rw, pial
// radius rp, theta in [theta0, theta1] along u, phi in [phi0, phi1] along v,
// divided into meU x meV macro elements of eu x ev x ew elements each.  The
// map x(u, v, w) = r(w) (sin th cos ph, sin th sin ph, cos th), r = rw + w (rp -
// rw), so u x v and w point outward as in the real model; nodes sampled from
// it on the lattice (3 eu meU + 1) x (3 ev meV + 1) x (3 ew + 1), one node per
// lattice point (shared faces share nodes).  Gyrus = ME column (u index) + 1,
// lobe 1 for the first half of the gyri, 2 for the rest.  Exact volume of the
// sector: (rp^3 - rw^3) / 3 (cos th0 - cos th1) (ph1 - ph0).
#pragma once

#include <cmath>
#include <string>

#include "elements/element_adjacency.h"
#include "elements/hex_model.h"
#include "elements/tricubic_map.h"

namespace bf::test {

struct ShellSector {
  double rw = 40, rp = 43, theta0 = 0.6, theta1 = 1.4, phi0 = 0.2, phi1 = 1.1;
  int meU = 2, meV = 2, eu = 2, ev = 3, ew = 1;

  Eigen::Vector3d map(double u, double v, double w) const {
    const double th = theta0 + u * (theta1 - theta0), ph = phi0 + v * (phi1 - phi0), r = rw + w * (rp - rw);
    return r * Eigen::Vector3d(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
  }
  double volume() const {
    return (rp * rp * rp - rw * rw * rw) / 3.0 * (std::cos(theta0) - std::cos(theta1)) * (phi1 - phi0);
  }
};

inline HexModel makeShellSectorModel(const ShellSector& s) {
  HexModel m;
  m.hemisphere = "right";
  const int nu = s.eu * s.meU, nv = s.ev * s.meV, nw = s.ew;
  const int lu = 3 * nu + 1, lv = 3 * nv + 1, lw = 3 * nw + 1;
  auto lattice = [&](int a, int b, int c) { return a + lu * (b + lv * c); };
  m.nodes.resize(static_cast<size_t>(lu) * lv * lw);
  for (int c = 0; c < lw; ++c)
    for (int b = 0; b < lv; ++b)
      for (int a = 0; a < lu; ++a)
        m.nodes[lattice(a, b, c)] = s.map(a / double(lu - 1), b / double(lv - 1), c / double(lw - 1));
  m.lobes = {{1, "Lobe_A"}, {2, "Lobe_B"}};
  for (int g = 1; g <= s.meU; ++g) m.gyri.push_back({g, g <= (s.meU + 1) / 2 ? 1 : 2, "Gyrus_" + std::to_string(g)});
  for (int mu = 0; mu < s.meU; ++mu)
    for (int mv = 0; mv < s.meV; ++mv) {
      ModelMacroElement me;
      me.id = static_cast<int>(m.macroElements.size()) + 1;
      me.gyrus = mu + 1;
      me.lobe = m.gyri[mu].lobe;
      me.name = m.gyri[mu].name + "." + std::to_string(mv + 1);
      auto idOf = [&](int a, int b) { return a < 0 || b < 0 || a >= s.meU || b >= s.meV ? 0 : a * s.meV + b + 1; };
      me.neighbours = {idOf(mu, mv - 1), idOf(mu + 1, mv), idOf(mu, mv + 1), idOf(mu - 1, mv)};
      me.elements = {s.eu, s.ev, s.ew};
      me.firstElement = static_cast<int>(m.elements.size()) + 1;
      for (int k = 0; k < s.ew; ++k)
        for (int j = 0; j < s.ev; ++j)
          for (int i = 0; i < s.eu; ++i) {
            HexElement e;
            e.id = static_cast<int>(m.elements.size()) + 1;
            e.macroElement = me.id;
            e.gyrus = me.gyrus;
            e.lobe = me.lobe;
            e.index = {i, j, k};
            e.u = {i / double(s.eu), (i + 1) / double(s.eu)};
            e.v = {j / double(s.ev), (j + 1) / double(s.ev)};
            e.w = {k / double(s.ew), (k + 1) / double(s.ew)};
            const int a0 = 3 * (mu * s.eu + i), b0 = 3 * (mv * s.ev + j), c0 = 3 * k;
            for (int c = 0; c < 4; ++c)
              for (int b = 0; b < 4; ++b)
                for (int a = 0; a < 4; ++a) e.nodes[a + 4 * b + 16 * c] = lattice(a0 + a, b0 + b, c0 + c);
            const auto nodes = elementNodes(m, e);
            e.volume = tricubicVolume(nodes);
            m.elements.push_back(e);
          }
      m.macroElements.push_back(me);
    }
  (void)connectElements(m);
  return m;
}

}  // namespace bf::test
