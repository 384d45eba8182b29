// Tricubic Lagrange map of an element (header: elements/tricubic_map.h).
#include "elements/tricubic_map.h"

#include <Eigen/Dense>

namespace bf {

ElementNodes elementNodes(const HexModel& model, const HexElement& element) {
  ElementNodes out;
  for (int i = 0; i < 64; ++i) out[i] = model.nodes[element.nodes[i]];
  return out;
}

void lagrangeCubic(double t, double basis[4], double derivative[4]) {
  // Nodes t_i = i / 3; L_i(t) = prod_{j != i} (t - t_j) / (t_i - t_j).
  const double d0 = t, d1 = t - 1.0 / 3.0, d2 = t - 2.0 / 3.0, d3 = t - 1.0;
  basis[0] = -4.5 * d1 * d2 * d3;
  basis[1] = 13.5 * d0 * d2 * d3;
  basis[2] = -13.5 * d0 * d1 * d3;
  basis[3] = 4.5 * d0 * d1 * d2;
  derivative[0] = -4.5 * (d2 * d3 + d1 * d3 + d1 * d2);
  derivative[1] = 13.5 * (d2 * d3 + d0 * d3 + d0 * d2);
  derivative[2] = -13.5 * (d1 * d3 + d0 * d3 + d0 * d1);
  derivative[3] = 4.5 * (d1 * d2 + d0 * d2 + d0 * d1);
}

TricubicSample sampleTricubic(const ElementNodes& nodes, const Eigen::Vector3d& p) {
  double la[4], da[4], lb[4], db[4], lc[4], dc[4];
  lagrangeCubic(p.x(), la, da);
  lagrangeCubic(p.y(), lb, db);
  lagrangeCubic(p.z(), lc, dc);
  TricubicSample s;
  s.x.setZero();
  s.jacobian.setZero();
  for (int c = 0; c < 4; ++c) {
    for (int b = 0; b < 4; ++b) {
      // Contract a first: value and a-derivative of the row (b, c).
      Eigen::Vector3d row = Eigen::Vector3d::Zero(), rowA = Eigen::Vector3d::Zero();
      for (int a = 0; a < 4; ++a) {
        const Eigen::Vector3d& n = nodes[a + 4 * b + 16 * c];
        row += la[a] * n;
        rowA += da[a] * n;
      }
      const double wbc = lb[b] * lc[c];
      s.x += wbc * row;
      s.jacobian.col(0) += wbc * rowA;
      s.jacobian.col(1) += db[b] * lc[c] * row;
      s.jacobian.col(2) += lb[b] * dc[c] * row;
    }
  }
  return s;
}

Eigen::Vector3d mapTricubic(const ElementNodes& nodes, const Eigen::Vector3d& p) {
  double la[4], da[4], lb[4], db[4], lc[4], dc[4];
  lagrangeCubic(p.x(), la, da);
  lagrangeCubic(p.y(), lb, db);
  lagrangeCubic(p.z(), lc, dc);
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  for (int c = 0; c < 4; ++c)
    for (int b = 0; b < 4; ++b) {
      Eigen::Vector3d row = Eigen::Vector3d::Zero();
      for (int a = 0; a < 4; ++a) row += la[a] * nodes[a + 4 * b + 16 * c];
      x += lb[b] * lc[c] * row;
    }
  return x;
}

double tricubicVolume(const ElementNodes& nodes) {
  // Gauss-Legendre on [0, 1], 4 points.
  static const double g[4] = {0.5 - 0.5 * 0.8611363115940526, 0.5 - 0.5 * 0.3399810435848563,
                              0.5 + 0.5 * 0.3399810435848563, 0.5 + 0.5 * 0.8611363115940526};
  static const double wt[4] = {0.5 * 0.3478548451374538, 0.5 * 0.6521451548625461, 0.5 * 0.6521451548625461,
                               0.5 * 0.3478548451374538};
  double v = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k)
        v += wt[i] * wt[j] * wt[k] * sampleTricubic(nodes, Eigen::Vector3d(g[i], g[j], g[k])).jacobian.determinant();
  return v;
}

}  // namespace bf
