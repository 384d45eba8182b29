// Reconstruct, then check (see checked_reconstruction.h).
#include "reconstruct/checked_reconstruction.h"

#include <chrono>

#include "reconstruct/self_intersection.h"

namespace bf {

Result<CheckedReconstruction> reconstructAndCheck(const ContourStack& stack, const Progress& progress) {
  return reconstructAndCheck(stack, ReconstructionOptions{}, progress);
}

Result<CheckedReconstruction> reconstructAndCheck(const ContourStack& stack, const ReconstructionOptions& options,
                                                  const Progress& progress) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  auto r = reconstructFromContours(stack, options, progress);
  if (!r) return Result<CheckedReconstruction>::failFrom(r);
  CheckedReconstruction out;
  out.reconstruction = std::move(*r);
  const auto t1 = Clock::now();
  const ContourReconstruction& rec = out.reconstruction;
  ContourEmbedding emb{rec.vertexSection, rec.contourVertices, rec.contourInputPoint};
  out.guarantees = checkSurfaceGuarantees(rec.surface, rec.solid, stack, emb);
  if (options.expectedTopology) out.guarantees.checkExpectedTopology(*options.expectedTopology);
  // The self-intersection test reads a shared pair of vertices as a shared
  // edge, which holds in a 2-manifold: it runs when the combinatorial checks passed.
  const auto t2 = Clock::now();
  if (out.guarantees.manifold && out.guarantees.oriented) {
    auto si = meshSelfIntersects(rec.surface);
    out.guarantees.selfIntersectionChecked = si.isOk();
    out.guarantees.selfIntersectionFree = si.isOk() && *si == SelfIntersection::none;
  }
  out.reconstructSeconds = std::chrono::duration<double>(t1 - t0).count();
  const auto t3 = Clock::now();
  out.checkSeconds = std::chrono::duration<double>(t3 - t1).count();
  out.selfIntersectionSeconds = std::chrono::duration<double>(t3 - t2).count();
  return out;
}

Json CheckedReconstruction::toJson() const {
  const ContourReconstruction& r = reconstruction;
  Json j = Json::object();
  j.set("vertices", static_cast<double>(r.surface.vertices.size()));
  j.set("triangles", static_cast<double>(r.surface.triangles.size()));
  j.set("tetrahedra", static_cast<double>(r.solid.tetrahedra.size()));
  j.set("solid_vertices", static_cast<double>(r.solid.vertices.size()));
  j.set("steiner_points", r.steinerPoints);
  j.set("internal_points", r.internalPoints);
  j.set("skeleton_points", r.skeletonPoints);
  j.set("unresolved_conflicts", r.unresolvedConflicts);
  j.set("repaired_cells", r.repairedCells);
  j.set("prism_slabs", r.prismSlabs);
  j.set("sulcal_channels", r.sulcalChannels);
  j.set("bridges", r.bridges);
  j.set("tunnel_cuts", r.tunnelCuts);
  j.set("complement_loop_slabs", r.complementLoopSlabs);
  j.set("island_slabs", r.islandSlabs);
  j.set("complement_caps", r.complementCaps);
  j.set("components", guarantees.components);
  j.set("genus", guarantees.genus);
  j.set("cavities", guarantees.cavities);
  j.set("area_mm2", guarantees.area);
  j.set("volume_mm3", guarantees.enclosedVolume);
  j.set("reconstruct_s", reconstructSeconds);
  j.set("check_s", checkSeconds);
  j.set("self_intersection_s", selfIntersectionSeconds);
  Json phases = Json::object();
  for (const auto& [phase, seconds] : r.phaseSeconds) phases.set(phase, seconds);
  j.set("phase_s", std::move(phases));
  j.set("guarantees", guarantees.toJson());
  return j;
}

}  // namespace bf
