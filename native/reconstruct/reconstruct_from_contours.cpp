// The reconstruction from contours as a list of passes (see
// reconstruct_from_contours.h for the method; Boissonnat 1988, Boissonnat &
// Geiger 1993, Geiger's NUAGES).  Each pass has its own file:
//   1. section_triangulation  each section's conforming Delaunay triangulation
//   2. delaunay_slab          each slab's Delaunay tetrahedra, carved and checked,
//   3. slab_repair            with the local repair of its heuristic decisions;
//                             prism_slab where a slab does not stand
//   4. slab_set               the slabs joined into one numbering
//   5. tunnel_cuts            (cutTunnels) on the region graph (region_graph.h)
//   6. complement_loops       (cutTunnels) the dual graph, and islands
//      complement_caps        (cutTunnels) the dual graph's loops through prism slabs, capped
//   7. sulcal_channels        (openCavities) cavities reopened, islands bridged
//   8. assembly               the surface and the solid
#include "reconstruct/reconstruct_from_contours.h"

#include <chrono>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "core/parallel.h"
#include "reconstruct/delaunay_slab.h"
#include "reconstruct/prism_slab.h"
#include "reconstruct/reconstruction_passes.h"
#include "reconstruct/section_triangulation.h"
#include "reconstruct/slab_set.h"

namespace bf {
namespace {

// One slab as built on its thread, its own points numbered from firstNewId.
struct BuiltSlab {
  SlabOutput output;
  std::vector<Eigen::Vector3d> points;
  int internal = 0, skeleton = 0, conflicts = 0, repaired = 0;
};

// The Delaunay slab, or where it does not stand the mid-height prisms, valid
// by construction.  Reads the set's sections only, so slabs build at once.
BuiltSlab buildSlab(const SlabSet& set, int k, int firstNewId, const ReconstructionOptions& options) {
  DelaunaySlab delaunay = delaunaySlab(set.sections[k], set.sections[k + 1], set.base[k], set.base[k + 1],
                                       firstNewId, options.branchingRounds);
  BuiltSlab slab;
  slab.internal = delaunay.internal;
  slab.skeleton = delaunay.skeleton;
  slab.conflicts = delaunay.conflicts;
  slab.repaired = delaunay.repaired;
  if (delaunay.checked && (!delaunay.stands || options.prismsOnly)) {
    // The prisms number their points from the same first id: the Delaunay slab's go with it.
    auto prism = prismSlab(set.prismSection(k), set.prismSection(k + 1), firstNewId);
    if (prism) {
      slab.output.faces = std::move(prism->faces);
      slab.output.tets = std::move(prism->tets);
      slab.output.prism = true;
      slab.points = std::move(prism->newPoints);
      return slab;
    }
    // Otherwise the Delaunay slab stays; the guarantees will say what fails.
  }
  slab.output.faces = std::move(delaunay.faces);
  slab.output.tets = std::move(delaunay.tets);
  slab.points = std::move(delaunay.points);
  return slab;
}

// The slabs, each on whichever thread takes it next, joined in slab order.
void buildSlabs(SlabSet& set, const ReconstructionOptions& options, const Progress& progress,
                ContourReconstruction& result) {
  const int slabs = set.sectionCount() - 1, firstNewId = static_cast<int>(set.position.size());
  std::vector<BuiltSlab> built(slabs);
  std::mutex reporting;
  int done = 0;
  parallelForDynamic(slabs, [&](size_t k) {
    built[k] = buildSlab(set, static_cast<int>(k), firstNewId, options);
    std::lock_guard<std::mutex> lock(reporting);
    progress.report("slab tetrahedra", static_cast<double>(++done) / slabs);
  });
  set.slabs.resize(slabs);
  for (int k = 0; k < slabs; ++k) {
    BuiltSlab& slab = built[k];
    set.join(slab.output.faces, slab.output.tets, slab.points, firstNewId);
    set.slabs[k] = std::move(slab.output);
    result.internalPoints += slab.internal;
    result.skeletonPoints += slab.skeleton;
    result.unresolvedConflicts += slab.conflicts;
    result.repairedCells += slab.repaired;
    result.prismSlabs += set.slabs[k].prism ? 1 : 0;
    slab = BuiltSlab{};
  }
  set.drops.assign(slabs, {});
}

Result<ContourReconstruction> run(const ContourStack& stack, const ReconstructionOptions& options,
                                  const Progress& progress) {
  const int n = static_cast<int>(stack.sections.size());
  if (n < 2)
    return Result<ContourReconstruction>::fail("the stack has fewer than 2 sections: nothing to reconstruct");
  ContourReconstruction result;
  auto lap = [&result, t = std::chrono::steady_clock::now()](const char* phase) mutable {
    const auto now = std::chrono::steady_clock::now();
    result.phaseSeconds.emplace_back(phase, std::chrono::duration<double>(now - t).count());
    t = now;
  };
  SlabSet set;
  set.sections.reserve(n);
  for (int k = 0; k < n; ++k) {
    SectionMesh mesh;
    if (auto s = buildSection(stack.sections[k], k, mesh); !s)
      return Result<ContourReconstruction>::failFrom(s);
    result.steinerPoints += mesh.steiner;
    set.addSection(std::move(mesh));
    progress.report("section triangulations", (k + 1.0) / n);
  }
  lap("sections");
  buildSlabs(set, options, progress, result);
  lap("slabs");
  if (options.cutTunnels) {
    result.tunnelCuts = cutTunnels(set, progress);
    lap("tunnel_cuts");
    ComplementGraph graph;
    const ComplementLoopCounts loops = closeComplementLoops(set, progress, &graph);
    result.complementLoopSlabs = loops.replaced;
    result.islandSlabs = loops.islands;
    lap("complement_loops");
    result.complementCaps = capComplementLoops(set, graph, progress);
    lap("complement_caps");
  }
  if (options.openCavities) {
    const SulcalChannelCounts channels = cutSulcalChannels(set, options.channelReach, progress);
    result.sulcalChannels = channels.channels;
    result.bridges = channels.bridges;
    lap("sulcal_channels");
  }
  result.prismSlabs += set.converted;
  assembleSurface(set, stack, result);
  lap("assembly");
  return result;
}

}  // namespace

Result<ContourReconstruction> reconstructFromContours(const ContourStack& stack,
                                                      const ReconstructionOptions& options,
                                                      const Progress& progress) {
  return run(stack, options, progress);
}

}  // namespace bf
