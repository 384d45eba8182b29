// Pass 7 of the reconstruction from contours, with openCavities: cavities and
// islands the sections cut off are reopened by channels and joined by bridges
// (prism_slab.h), shortest first over the stack with no loop (Kruskal 1956);
// then, for the cavities left, Delaunay slabs whose plain prisms differ from
// them are tried as prisms with channels, each kept only when the recount of
// the whole surface (Euler characteristic and components: a closed surface's
// genus is (2C - chi) / 2) shows it opened cavities and made no tunnel or
// island (a guarded local move: try, count, keep or undo); last, whatever
// is still cut off is recounted, relabelled and tried slab by slab under the
// same guard, with the reach widened in later rounds.
#include "reconstruct/reconstruction_passes.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/edge_key.h"

#include "core/parallel.h"
#include "core/union_find.h"
#include "reconstruct/region_graph.h"

namespace bf {

namespace {

constexpr int kLocal = 1 << 30;  // a slab's own new points, renumbered when it is joined

// The set's surface, counted once for the pass's choices and its checks: components (each named by its smallest
// vertex id, not by the union-find's root, so that labels numbered in that order and ties broken by label do
// not depend on the union order), the volume each encloses (negative: a cavity), the genus.
struct SurfaceCounts {
  std::vector<int> component;             // per vertex: its component's name
  std::unordered_map<int, double> volume;  // per component with faces, in (u, v, w): the frame is orthonormal
  int cavities = 0, islands = 0, genus = 0;
  std::vector<char> atCavity;  // per slab: some face of a cavity in it
};

SurfaceCounts countSurface(const SlabSet& set) {
  std::vector<std::array<int, 3>> faces;
  std::vector<int> slabOf;
  for (size_t k = 0; k < set.slabs.size(); ++k) {
    faces.insert(faces.end(), set.slabs[k].faces.begin(), set.slabs[k].faces.end());
    slabOf.insert(slabOf.end(), set.slabs[k].faces.size(), static_cast<int>(k));
  }
  const std::vector<char> drop = set.cancelledFaces(faces);
  const int nv = static_cast<int>(set.position.size());
  UnionFind components(nv);
  std::vector<char> used(set.position.size(), 0);
  std::vector<std::uint64_t> edges;
  long long chi = 0;
  for (size_t f = 0; f < faces.size(); ++f) {
    if (drop[f]) continue;
    const auto& t = faces[f];
    components.unite(t[0], t[1]);
    components.unite(t[0], t[2]);
    ++chi;
    for (int c = 0; c < 3; ++c) {
      used[t[c]] = 1;
      edges.push_back(edgeKey(t[c], t[(c + 1) % 3]));
    }
  }
  std::sort(edges.begin(), edges.end());
  chi -= std::unique(edges.begin(), edges.end()) - edges.begin();
  for (size_t v = 0; v < used.size(); ++v) chi += used[v];
  SurfaceCounts counts;
  std::vector<int> smallest(set.position.size(), -1);
  counts.component.resize(set.position.size());
  for (int v = 0; v < nv; ++v) {
    int& s = smallest[components.find(v)];
    if (s < 0) s = v;
    counts.component[v] = s;
  }
  for (size_t f = 0; f < faces.size(); ++f) {
    if (drop[f]) continue;
    const auto& t = faces[f];
    counts.volume[counts.component[t[0]]] +=
        set.position[t[0]].dot(set.position[t[1]].cross(set.position[t[2]])) / 6.0;
  }
  for (const auto& [r, v] : counts.volume) (v < 0 ? counts.cavities : counts.islands) += 1;
  counts.islands -= 1;  // the main solid
  counts.genus = static_cast<int>((2 * static_cast<long long>(counts.volume.size()) - chi) / 2);
  counts.atCavity.assign(set.slabs.size(), 0);
  for (size_t f = 0; f < faces.size(); ++f)
    if (!drop[f] && counts.volume.at(counts.component[faces[f][0]]) < 0) counts.atCavity[slabOf[f]] = 1;
  return counts;
}

// The cavities and islands of a count, labelled 1, 2, ... in name order
// (0: the outside, the main solid), and the label outside and inside each
// contour edge (prismSection's edge order).
struct PieceLabels {
  int cavities = 0, islands = 0;
  std::vector<std::vector<int>> outside, inside;  // per section, per contour edge
  std::vector<char> touched;                      // per section: a contour of a cavity or island
};

PieceLabels labelPieces(const SlabSet& set, const SurfaceCounts& counts) {
  int mainName = -1;
  for (const auto& [r, v] : counts.volume)
    if (v > 0 &&
        (mainName < 0 || v > counts.volume.at(mainName) || (v == counts.volume.at(mainName) && r < mainName)))
      mainName = r;
  std::vector<int> cavityNames, islandNames;
  for (const auto& [r, v] : counts.volume) {
    if (v < 0) cavityNames.push_back(r);
    if (v > 0 && r != mainName) islandNames.push_back(r);
  }
  std::sort(cavityNames.begin(), cavityNames.end());
  std::sort(islandNames.begin(), islandNames.end());
  std::unordered_map<int, int> cavity, island;
  for (size_t i = 0; i < cavityNames.size(); ++i) cavity.emplace(cavityNames[i], static_cast<int>(i) + 1);
  for (size_t i = 0; i < islandNames.size(); ++i) island.emplace(islandNames[i], static_cast<int>(i) + 1);
  const int n = set.sectionCount();
  PieceLabels labels;
  labels.cavities = static_cast<int>(cavity.size());
  labels.islands = static_cast<int>(island.size());
  labels.outside.resize(n);
  labels.inside.resize(n);
  labels.touched.assign(n, 0);
  for (int k = 0; k < n; ++k)
    for (const auto& c : set.sections[k].contours) {
      const int name = counts.component[set.base[k] + c.front()];
      const auto it = cavity.find(name), is = island.find(name);
      const int out = it == cavity.end() ? 0 : it->second, in = is == island.end() ? 0 : is->second;
      labels.outside[k].insert(labels.outside[k].end(), c.size(), out);
      labels.inside[k].insert(labels.inside[k].end(), c.size(), in);
      labels.touched[k] = labels.touched[k] || out != 0 || in != 0;
    }
  return labels;
}

// The channel and bridge candidates of slab k under `labels`, shortest first.
std::vector<ChannelCandidate> slabCandidates(const SlabSet& set, int k, const PieceLabels& labels,
                                             double maxLength, PlainRefinementCounts* plain) {
  ChannelRequest request;
  request.outsideLabel[0] = &labels.outside[k];
  request.outsideLabel[1] = &labels.outside[k + 1];
  request.insideLabel[0] = &labels.inside[k];
  request.insideLabel[1] = &labels.inside[k + 1];
  request.maxLength = maxLength;
  return channelCandidates(set.prismSection(k), set.prismSection(k + 1), request, &set.drops[k], plain,
                           nullptr, kLocal);
}

// 5. The cavities and islands left after steps 2-4.  Step 2's union-finds
// join a cavity to the outside (an island to the main solid) as soon as a
// channel (bridge) is chosen, but prismSlab leaves out a strip that fails
// its checks, with the longest of the slab's others, so a cavity may be
// counted as opened, stay closed, and every later candidate for it be
// refused.  Here the recount is the truth: its cavities and islands are
// labelled afresh, and each slab at one is rebuilt with the strips it
// already has and the new ones that join labels not yet joined, slabs with
// the shortest candidate first, each kept only when the recount has fewer
// cavities and islands together, neither more, and no more genus (step 4's
// guard, with islands counted too).  A Delaunay slab rebuilt as prisms may
// open its pocket and close another (a hole its tetrahedra had opened
// sideways): then the candidates in that slab of every piece the rebuilt
// slab's recount still cuts off are added, twice at most, before the slab is
// given up.  The pocket of a tube below the sections' resolution (its
// smaller contours in the neighbouring sections left out by the contour
// stage) may lie farther from any other piece of the complement than the
// reach, so the rounds widen it: 1, 4 times, then without bound (the option
// promises that the object has no cavity; the reach only makes the short
// channels the first tried).
void reopenWhatIsLeft(SlabSet& set, SurfaceCounts& now, double channelReach, SulcalChannelCounts& counts) {
  const int n = static_cast<int>(set.sections.size());
  auto fewer = [](const SurfaceCounts& after, const SurfaceCounts& before) {
    return after.cavities + after.islands < before.cavities + before.islands &&
           after.cavities <= before.cavities && after.islands <= before.islands &&
           after.genus <= before.genus;
  };
  auto channelsIn = [](const std::vector<ChannelCandidate>& s) {
    return static_cast<int>(
        std::count_if(s.begin(), s.end(), [](const ChannelCandidate& c) { return !c.bridge; }));
  };
  for (int round = 0; round < 4 && now.cavities + now.islands > 0; ++round) {
    const double reach = round == 0 ? 1.0 : round == 1 ? 4.0 : std::numeric_limits<double>::infinity();
    auto maxLength = [&](int k) {
      return reach * channelReach * std::abs(set.sections[k + 1].offset - set.sections[k].offset);
    };
    const PieceLabels labels = labelPieces(set, now);
    std::vector<int> tried;
    for (int k = 0; k + 1 < n; ++k)
      if (labels.touched[k] || labels.touched[k + 1]) tried.push_back(k);
    std::vector<std::vector<ChannelCandidate>> candidates(tried.size());
    std::vector<PlainRefinementCounts> plainCounts(tried.size());
    parallelForDynamic(tried.size(), [&](size_t i) {
      candidates[i] = slabCandidates(set, tried[i], labels, maxLength(tried[i]), &plainCounts[i]);
    });
    std::vector<size_t> order;
    for (size_t i = 0; i < tried.size(); ++i)
      if (!candidates[i].empty()) order.push_back(i);
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
      return candidates[a].front().length < candidates[b].front().length;
    });
    UnionFind complementJoined(labels.cavities + 1), solidJoined(labels.islands + 1);
    const int before = now.cavities + now.islands;
    for (size_t i : order) {
      if (now.cavities + now.islands == 0) break;
      const int k = tried[i];
      UnionFind complementTried = complementJoined, solidTried = solidJoined;
      std::vector<ChannelCandidate> strips = set.slabs[k].strips;
      const size_t old = strips.size();
      for (const ChannelCandidate& c : candidates[i])  // shortest first
        if ((c.bridge ? solidTried : complementTried).unite(c.labelX, c.labelY)) strips.push_back(c);
      if (strips.size() == old) continue;
      const SlabOutput saved = set.slabs[k];
      const int channelsBefore = channelsIn(saved.strips),
                bridgesBefore = static_cast<int>(old) - channelsBefore;
      for (int attempt = 0; attempt < 3; ++attempt) {
        auto prism = prismSlab(set.prismSection(k), set.prismSection(k + 1), kLocal, &strips, 0.05,
                               &set.drops[k], &plainCounts[i]);
        if (!prism) break;
        const int channelsCut = prism->channels, bridgesCut = prism->bridges;
        set.install(k, *prism, kLocal);
        const SurfaceCounts after = countSurface(set);
        if (fewer(after, now)) {
          now = after;
          complementJoined = complementTried;
          solidJoined = solidTried;
          if (!saved.prism) ++set.converted;
          counts.channels += channelsCut - channelsBefore;
          counts.bridges += bridgesCut - bridgesBefore;
          break;
        }
        // What the rebuilt slab's recount still cuts off, joined in this slab under a union-find over its
        // labels, so that the added strips close no loop among themselves.
        const PieceLabels fresh = labelPieces(set, after);
        set.slabs[k] = saved;  // its prisms' points stay appended, used by no face
        if (attempt == 2) break;
        UnionFind freshComplement(fresh.cavities + 1), freshSolid(fresh.islands + 1);
        const size_t had = strips.size();
        for (const ChannelCandidate& c : slabCandidates(set, k, fresh, maxLength(k), nullptr))
          if ((c.bridge ? freshSolid : freshComplement).unite(c.labelX, c.labelY)) strips.push_back(c);
        if (strips.size() == had) break;
      }
    }
    if (now.cavities + now.islands == before && round >= 2) break;
  }
}

}  // namespace

// Sulcal channels and bridges (prism_slab.h): the surface components
// enclosing negative volume are cavities, those enclosing positive volume
// but the largest islands; channels reopen the first, bridges join the
// second.  Cavities are pieces of the complement the slabs cut off
// (a thin oblique sulcus whose cross-sections do not overlap).  Each prism
// slab where a contour bounds a cavity is rebuilt with channels through its
// overlap towards another piece of the complement, or bridges across the
// gap to another piece of the solid; union-finds over the cavities (label
// 0 is the outside) and the islands (0 is the main solid) keep either from
// closing a loop, which would trade the cavity or island for a tunnel.
SulcalChannelCounts cutSulcalChannels(SlabSet& set, double channelReach, const Progress& progress) {
  SulcalChannelCounts counts;
  std::vector<SlabOutput>& slabs = set.slabs;
  const int n = static_cast<int>(set.sections.size());
  // Cavities (negative volume) label the complement, islands (positive,
  // all but the largest) the solid; label 0 is the outside, the main solid.
  const PieceLabels labels = labelPieces(set, countSurface(set));
  if (labels.cavities + labels.islands == 0) return counts;
  const auto& edgeLabel = labels.outside;
  const auto& solidLabel = labels.inside;
  // 1. Candidates per slab at a cavity, on every core.  A Delaunay slab
  // takes part only where the prisms have its topology: the same lateral
  // pieces, joining the same contours.
  std::vector<int> wanted;
  for (int k = 0; k + 1 < n; ++k)
    if (labels.touched[k] || labels.touched[k + 1]) wanted.push_back(k);
  std::vector<std::vector<ChannelCandidate>> candidates(wanted.size());
  std::vector<PlainRefinementCounts> plainCounts(wanted.size());
  std::vector<char> convert(wanted.size(), 0);
  // The candidates of Delaunay slabs whose plain prisms differ, for step 4.
  std::vector<std::vector<ChannelCandidate>> deferred(wanted.size());
  // The largest slabs first (the refinement's crossings grow with the
  // product of the sections' sizes), so that the threads finish together.
  std::vector<size_t> largestFirst(wanted.size());
  for (size_t i = 0; i < wanted.size(); ++i) largestFirst[i] = i;
  auto slabSize = [&](size_t i) {
    return static_cast<double>(set.sections[wanted[i]].points.size()) *
           set.sections[wanted[i] + 1].points.size();
  };
  std::stable_sort(largestFirst.begin(), largestFirst.end(),
                   [&](size_t a, size_t b) { return slabSize(a) > slabSize(b); });
  parallelForDynamic(wanted.size(), [&](size_t j) {
    const size_t i = largestFirst[j];
    const int k = wanted[i];
    ChannelRequest request;
    request.outsideLabel[0] = &edgeLabel[k];
    request.outsideLabel[1] = &edgeLabel[k + 1];
    request.insideLabel[0] = &solidLabel[k];
    request.insideLabel[1] = &solidLabel[k + 1];
    request.maxLength = channelReach * std::abs(set.sections[k + 1].offset - set.sections[k].offset);
    // The plain prisms (for a Delaunay slab) from the refinement the candidates came from.
    auto plain = Result<PrismSlab>::fail("a prism slab already");
    candidates[i] = channelCandidates(set.prismSection(k), set.prismSection(k + 1), request, &set.drops[k],
                                      &plainCounts[i], slabs[k].prism ? nullptr : &plain, kLocal);
    if (candidates[i].empty() || slabs[k].prism) return;
    if (plain &&
        lateralSignature(set, plain->faces, k, kLocal) == lateralSignature(set, slabs[k].faces, k, kLocal))
      convert[i] = 1;
    else
      deferred[i] = std::move(candidates[i]), candidates[i].clear();
  });
  progress.report("sulcal channels", 0.3);
  // 2. Shortest first over the whole stack (Kruskal): a channel between
  // labels already joined would close a loop of the complement.
  // Bridges likewise over the solid's pieces, a loop of which is a tunnel.
  UnionFind complementJoined(labels.cavities + 1), solidJoined(labels.islands + 1);
  struct Pick {
    double length;
    size_t slab, index;
  };
  std::vector<Pick> order;
  for (size_t i = 0; i < wanted.size(); ++i)
    for (size_t j = 0; j < candidates[i].size(); ++j) order.push_back({candidates[i][j].length, i, j});
  std::sort(order.begin(), order.end(), [](const Pick& a, const Pick& b) {
    return std::tie(a.length, a.slab, a.index) < std::tie(b.length, b.slab, b.index);
  });
  std::vector<std::vector<ChannelCandidate>> chosen(wanted.size());
  for (const Pick& p : order) {
    const ChannelCandidate& c = candidates[p.slab][p.index];
    if (!(c.bridge ? solidJoined : complementJoined).unite(c.labelX, c.labelY)) continue;
    chosen[p.slab].push_back(c);
  }

  // 3. The slabs with channels, rebuilt on every core, joined in slab order.
  std::vector<Result<PrismSlab>> rebuilt(wanted.size(), Result<PrismSlab>::fail("no channel"));
  parallelForDynamic(wanted.size(), [&](size_t j) {
    const size_t i = largestFirst[j];
    if (chosen[i].empty()) return;
    const int k = wanted[i];
    rebuilt[i] = prismSlab(set.prismSection(k), set.prismSection(k + 1), kLocal, &chosen[i], 0.05,
                           &set.drops[k], &plainCounts[i]);
  });
  for (size_t i = 0; i < wanted.size(); ++i) {
    if (!rebuilt[i] || rebuilt[i]->channels + rebuilt[i]->bridges == 0)
      continue;  // the labels stay joined: a count, not a guarantee
    const int k = wanted[i];
    PrismSlab& prism = *rebuilt[i];
    set.install(k, prism, kLocal);
    if (convert[i]) ++set.converted;
    counts.channels += prism.channels;
    counts.bridges += prism.bridges;
  }

  // 4. The cavities left at Delaunay slabs whose plain prisms differ from
  // them (another lateral piece or join elsewhere in the slab, so that the
  // prisms' topology is not known to be the slab's): a small hole seen by
  // one section only, capped on both sides by tetrahedra, whose pocket opens
  // to the outside between sections.  Such a slab is rebuilt as prisms with
  // its channels (and bridges), shortest first under the same union-finds,
  // and kept only when the whole surface, recounted, has fewer cavities, no
  // more islands and no more genus; otherwise it is restored.
  SurfaceCounts now = countSurface(set);
  for (size_t i = 0; i < wanted.size() && now.cavities > 0; ++i) {
    const int k = wanted[i];
    if (deferred[i].empty() || slabs[k].prism || !now.atCavity[k]) continue;
    UnionFind complementTried = complementJoined, solidTried = solidJoined;
    std::vector<ChannelCandidate> picked;
    for (const ChannelCandidate& c : deferred[i])  // shortest first (channelCandidates' order)
      if ((c.bridge ? solidTried : complementTried).unite(c.labelX, c.labelY)) picked.push_back(c);
    if (picked.empty()) continue;
    auto prism = prismSlab(set.prismSection(k), set.prismSection(k + 1), kLocal, &picked, 0.05, &set.drops[k],
                           &plainCounts[i]);
    if (!prism || prism->channels + prism->bridges == 0) continue;
    SlabOutput saved = slabs[k];
    const int channelsHere = prism->channels, bridgesHere = prism->bridges;
    set.install(k, *prism, kLocal);
    const SurfaceCounts after = countSurface(set);
    if (after.cavities < now.cavities && after.islands <= now.islands && after.genus <= now.genus) {
      now = after;
      complementJoined = complementTried;
      solidJoined = solidTried;
      ++set.converted;
      counts.channels += channelsHere;
      counts.bridges += bridgesHere;
    } else {
      slabs[k] = std::move(saved);  // its prisms' points stay appended, used by no face
    }
  }
  reopenWhatIsLeft(set, now, channelReach, counts);
  progress.report("sulcal channels", 1.0);
  return counts;
}

}  // namespace bf
