// A template cell's population placed in the model and gathered into its drawer tree
// (neurons/cell_population.h).  The cells are placed in 20 chunks of the population, each in parallel, so
// that progress can be reported between them; each cell's azimuth depends on its index alone.
#include "neurons/cell_population.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/parallel.h"

namespace bf {

Result<PlacedPopulation> placePopulation(const HexModel& model, const SwcCell& templateCell,
                                         const PlacementOptions& options, const std::string& templateName,
                                         Json index, size_t maxPoints, const Progress& progress) {
  using R = Result<PlacedPopulation>;
  if (templateCell.points.empty()) return R::fail("the template cell has no point");
  PlacedPopulation out;
  progress.report("somata", 0);
  auto somata = sampleSomata(model, options, std::max<size_t>(1, maxPoints / templateCell.points.size()),
                             &out.volumeMm3);
  if (!somata) return R::failFrom(somata);
  CellPlacer placer(model, templateCell);
  std::vector<DrawerCell> cells(somata->size());
  std::vector<size_t> clamped(cells.size(), 0);
  const size_t chunks = 20, chunk = (cells.size() + chunks - 1) / chunks;
  for (size_t begin = 0; begin < cells.size(); begin += chunk) {
    progress.report("cells", static_cast<double>(begin) / static_cast<double>(cells.size()));
    const size_t end = std::min(cells.size(), begin + chunk);
    parallelFor(end - begin, [&](size_t k) {
      const size_t i = begin + k;
      // The azimuth about the local w axis: one SplitMix64 draw from (seed, cell index), top 53 bits.
      uint64_t h = options.seed * 0x9E3779B97F4A7C15ull + i + 1;
      h = (h ^ (h >> 30)) * 0xBF58476D1CE4E5B9ull;
      h = (h ^ (h >> 27)) * 0x94D049BB133111EBull;
      h ^= h >> 31;
      const double azimuth = 2 * M_PI * static_cast<double>(h >> 11) * 0x1.0p-53;
      cells[i].soma = (*somata)[i];
      cells[i].cell = placer.place((*somata)[i], azimuth, &clamped[i]);
      cells[i].source = 0;
      cells[i].sourceCell = 1;
    });
  }
  progress.report("cells", 1);
  for (size_t n : clamped) out.clampedPoints += static_cast<double>(n);
  index.set("seed", static_cast<double>(options.seed));
  if (options.perElement)
    index.set("per_element", options.perElement);
  else
    index.set("density_per_mm3", options.density);
  index.set("clamped_points", out.clampedPoints);
  index.set("layer", Json::numbers(&options.w0, &options.w0 + 1).push(options.w1))
      .set("volume_mm3", out.volumeMm3);
  out.cells = cells.size();
  out.tree = buildDrawerTree(model, cells, {templateName}, std::move(index));
  return out;
}

}  // namespace bf
