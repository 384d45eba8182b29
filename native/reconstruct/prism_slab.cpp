// Mid-height prisms for one slab (prism_slab.h): the driver.  The plain
// two-layer slab is always possible; a cut one (channels, bridges, drops)
// is kept only when its refinement passes the topology checks
// (prism_topology.cpp), and when it does not, fewer strips are tried before
// giving up on them, since one bad strip must not cost the others.  The
// passes it runs are listed in prism_refinement.h.
#include "reconstruct/prism_slab.h"

#include <algorithm>
#include <utility>
#include <vector>

#include "reconstruct/prism_refinement.h"

namespace bf {

using prism::buildRefinement;
using prism::buildSlab;
using prism::cutValid;
using prism::plainCounts;
using prism::Quad;
using prism::Refinement;

namespace {

// The strip of a channel: it overlaps both pieces by its half-width, so it
// opens into them across their boundary instead of touching it.
Quad channelStrip(const ChannelCandidate& c, double w) {
  const Eigen::Vector2d d = (c.q - c.p) / c.length, n(-d.y(), d.x());
  const Eigen::Vector2d p = c.p - w * d, q = c.q + w * d;
  return {p - w * n, q - w * n, q + w * n, p + w * n};
}

}  // namespace

Result<PrismSlab> prismSlab(const PrismSection& A, const PrismSection& B, int firstNewId,
                            const std::vector<ChannelCandidate>* channels, double halfWidth,
                            const std::vector<Eigen::Vector2d>* drops, const PlainRefinementCounts* known) {
  const PrismSection* const sections[2] = {&A, &B};
  const bool cutting = channels && !channels->empty();
  const int dropCount = drops ? static_cast<int>(drops->size()) : 0;
  // Known counts are those of the refinement with the drops: the cut is compared with them.
  const bool useKnown = cutting && known && known->known;
  Refinement plain;
  PlainRefinementCounts base;
  if (!useKnown) {
    buildRefinement(sections, {}, {}, plain);
    if (plain.cdt.number_of_faces() == 0) return PrismSlab{};
    if (cutting || dropCount > 0) base = plainCounts(plain);
  }
  // The three-layer slab with these strips and all the drops, if it passes the checks.
  auto attempt = [&](const std::vector<ChannelCandidate>* strips, PrismSlab& slab) {
    std::vector<Quad> quads, bridges;
    if (strips)
      for (const auto& c : *strips) (c.bridge ? bridges : quads).push_back(channelStrip(c, halfWidth));
    if (quads.empty() && bridges.empty() && dropCount == 0) return false;
    Refinement cut;
    if (!buildRefinement(sections, quads, bridges, cut, drops)) return false;
    // Points of `drops` outside both sections are complement caps (complement_caps.cpp).
    if (!cutValid(useKnown ? *known : base, cut, static_cast<int>(quads.size()), static_cast<int>(bridges.size()),
                  useKnown ? 0 : dropCount - cut.caps, useKnown ? 0 : cut.caps))
      return false;
    auto built = buildSlab(sections, cut, firstNewId, true);
    if (!built) return false;
    slab = std::move(*built);
    slab.channels = static_cast<int>(quads.size());
    slab.bridges = static_cast<int>(bridges.size());
    slab.strips = strips ? *strips : std::vector<ChannelCandidate>{};
    slab.caps = cut.caps;
    slab.cuts = dropCount - cut.caps;
    return true;
  };
  PrismSlab slab;
  if (cutting) {
    if (attempt(channels, slab)) return slab;
    // One strip that fails the checks (a long one crossing more than one
    // complement piece) must not cost the others: without the longest
    // strips, a few times.
    std::vector<ChannelCandidate> fewer = *channels;
    std::stable_sort(fewer.begin(), fewer.end(),
                     [](const ChannelCandidate& a, const ChannelCandidate& b) { return a.length < b.length; });
    for (int retry = 0; retry < 3 && fewer.size() > 1; ++retry) {
      fewer.pop_back();
      if (attempt(&fewer, slab)) return slab;
    }
    if (useKnown) return Result<PrismSlab>::fail("mid-height prisms: the channels were rejected");
  }
  if (dropCount > 0 && attempt(nullptr, slab)) return slab;
  return buildSlab(sections, plain, firstNewId, false);
}

}  // namespace bf
