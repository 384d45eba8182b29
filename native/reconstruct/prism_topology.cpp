// The topology of a prism slab from its refinement alone (prism_slab.h):
// its pieces and Euler characteristic, counted on the refinement's faces
// (V - E + F of each layer and of where layers meet, by inclusion-exclusion)
// rather than on the built slab, so that a cut slab can be rejected before
// its tetrahedra are made.  A cut is kept only when it changes the topology
// by exactly what its channels, bridges and drops are for.
#include "reconstruct/prism_refinement.h"

#include <tuple>
#include <utility>
#include <vector>

#include "core/union_find.h"

namespace bf::prism {
namespace {

// Topology of the three-layer slab A x [zA, z1] u M x [z1, z2] u B x [z2, zB]
// from the refinement: its pieces (section regions glued through M) and its
// Euler characteristic chi(A) + chi(B) + chi(M) - chi(A n M) - chi(B n M),
// each a set of refinement faces.
std::pair<int, long long> slabTopology(Refinement& r) {
  std::vector<CdtPlus::Face_handle> faces;
  for (auto f = r.cdt.finite_faces_begin(); f != r.cdt.finite_faces_end(); ++f) faces.push_back(f);
  auto chi = [&](auto member) {
    std::vector<char> vertices(r.indexed, 0);
    long long c = 0;
    for (auto f : faces) {
      if (!member(f)) continue;
      ++c;
      for (int i = 0; i < 3; ++i) {
        const int a = r.idx(f->vertex(i));
        r.idx(f->vertex((i + 1) % 3));  // numbered in the same order as ever (buildSlab's diagonals follow it)
        if (static_cast<size_t>(a) >= vertices.size()) vertices.resize(a + 1, 0);
        if (!vertices[a]) vertices[a] = 1, ++c;
        // The edge (i, i + 1), once: from the member face of lower id across it.
        const auto g = f->neighbor((i + 2) % 3);
        if (!member(g) || f->info().id < g->info().id) --c;
      }
    }
    return c;
  };
  auto inA = [&](CdtPlus::Face_handle f) { return r.inA(f); };
  auto inB = [&](CdtPlus::Face_handle f) { return r.inB(f); };
  auto inM = [&](CdtPlus::Face_handle f) { return r.inM(f); };
  const long long x = chi(inA) + chi(inB) + chi(inM) - chi([&](CdtPlus::Face_handle f) { return r.inA(f) && r.inM(f); }) -
                      chi([&](CdtPlus::Face_handle f) { return r.inB(f) && r.inM(f); });
  // Pieces: components of A, B and M faces, joined where M shares a face with A or B.
  FaceMap la, lb, lm;
  const int na = faceComponents(r, [&](CdtPlus::Face_handle f) { return !r.cdt.is_infinite(f) && inA(f); }, la);
  const int nb = faceComponents(r, [&](CdtPlus::Face_handle f) { return !r.cdt.is_infinite(f) && inB(f); }, lb);
  const int nm = faceComponents(r, [&](CdtPlus::Face_handle f) { return !r.cdt.is_infinite(f) && inM(f); }, lm);
  UnionFind pieceSets(na + nb + nm);
  int pieces = na + nb + nm;
  for (auto f : faces) {
    if (!inM(f)) continue;
    const int m = na + nb + lm.at(f);
    if (inA(f) && pieceSets.unite(la.at(f), m)) --pieces;
    if (inB(f) && pieceSets.unite(na + lb.at(f), m)) --pieces;
  }
  return {pieces, x};
}

}  // namespace

PlainRefinementCounts plainCounts(Refinement& plain) {
  FaceMap label;
  PlainRefinementCounts c;
  c.known = true;
  c.gaps = faceComponents(plain, [&plain](CdtPlus::Face_handle f) { return plain.cdt.is_infinite(f) || !plain.inM(f); }, label);
  std::tie(c.pieces, c.euler) = slabTopology(plain);
  return c;
}

// The cut refinement is used when each channel merges two complement pieces
// and each bridge two solid pieces, nothing else changes (the Euler
// characteristic falls by one per strip), and the surface stays a manifold:
// M in at most one fan at each vertex and, where M and a section's solid
// both meet a vertex, sharing a face there (otherwise the two layers touch
// in a point), and no edge with the section's solid on one side only and M
// on the other only (four faces at the edge).  `drops`: overlap components
// left out of the cut that `plain` has.
//
// A cap (a lid over a component of the complement at mid-height, its ring on
// one section's solid) joins no pieces and raises the Euler characteristic by
// one (a ball glued on along an annulus: the loop of the solid around the
// hole now bounds the lid).  The complement at mid-height loses the
// component when M surrounded it; the ring may split a gap (a band of one
// section's solid beside the hole), which changes the slab's topology only
// if it cuts a join of the complement, and that the Euler characteristic
// would show (b0 - b1 + b2 with the pieces kept), so the gaps are only
// bounded below.
bool cutValid(const PlainRefinementCounts& plain, Refinement& cut, int channels, int bridges, int drops,
              int caps) {
  FaceMap label;
  auto gap = [](const Refinement& r) {
    return [&r](CdtPlus::Face_handle f) { return r.cdt.is_infinite(f) || !r.inM(f); };
  };
  const int gaps = faceComponents(cut, gap(cut), label) + channels;
  if ((caps == 0 && gaps != plain.gaps) || gaps + caps < plain.gaps) return false;
  const auto after = slabTopology(cut);
  // A drop splits at most one piece (its two regions joined elsewhere in the slab, or not).
  if (after.first + bridges < plain.pieces || after.first + bridges > plain.pieces + drops ||
      after.second + channels + bridges - drops - caps != plain.euler)
    return false;
  auto m = [&](CdtPlus::Face_handle f) { return !cut.cdt.is_infinite(f) && cut.inM(f); };
  for (auto v = cut.cdt.finite_vertices_begin(); v != cut.cdt.finite_vertices_end(); ++v) {
    auto f = cut.cdt.incident_faces(v), done = f;
    int changes = 0;
    bool anyM = false, anyA = false, anyB = false, sharedA = false, sharedB = false;
    do {
      auto g = f;
      ++g;
      changes += m(f) != m(g);
      const bool finite = !cut.cdt.is_infinite(f);
      const bool a = finite && cut.inA(f), b = finite && cut.inB(f);
      anyM = anyM || m(f);
      anyA = anyA || a;
      anyB = anyB || b;
      sharedA = sharedA || (a && m(f));
      sharedB = sharedB || (b && m(f));
    } while (++f != done);
    if (changes > 2) return false;
    if (anyM && ((anyA && !sharedA) || (anyB && !sharedB))) return false;
  }
  for (auto e = cut.cdt.finite_edges_begin(); e != cut.cdt.finite_edges_end(); ++e) {
    auto f = e->first, g = f->neighbor(e->second);
    for (int side = 0; side < 2; ++side) {
      auto in = [&](CdtPlus::Face_handle h) {
        return !cut.cdt.is_infinite(h) && (side == 0 ? cut.inA(h) : cut.inB(h));
      };
      if ((in(f) && !m(f) && !in(g) && m(g)) || (in(g) && !m(g) && !in(f) && m(f))) return false;
    }
  }
  return true;
}

}  // namespace bf::prism
