// `brainforest build`: the main job.  With no arguments it runs the pipeline
// on the default data (Colin27 + AAL from Debian's mricron-data, right
// hemisphere) and writes everything under out/:
//   out/segment/{white,pial,ribbon}.nii.gz, out/segment/segment.json
//   out/contours/{pial,white}.json     (brainforest-contours v1)
//   out/surfaces/{pial,white}.ply, .surf.gii (Delaunay reconstruction, when every guarantee holds)
//   out/anatomy/                       (lobes, gyri, lines, columns: docs/formats.md "Gyral anatomy")
//   out/macro_elements/                (quadrilateral macro elements, patches: docs/formats.md "Macro elements")
//   out/model/                         (hexahedral elements: docs/formats.md "Finite-element model"), unless
//                                      the elements stage refuses (an inverted element): the report says why
//   out/neurons/                       (a demo population of Debian's pyramid.nrn in the model's drawer tree:
//                                      docs/formats.md "Drawer tree"), when out/model/ is written
//   out/{pial,white}.glb               (each written surface with its features, for the viewer)
//   out/report.json                    (the whole run, stage by stage)
// A surface that fails a guarantee has none of its .ply, .surf.gii, .glb: an earlier run's are
// removed (the report's surfaces.NAME.removed_stale lists them), so that nothing stale looks current.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

#include <optional>

#include "anatomy/anatomy_stage.h"
#include "cli/args.h"
#include "cli/commands.h"
#include "cli/progress_printer.h"
#include "cli/segment_step.h"
#include "contours/contour_stack_io.h"
#include "contours/section_contours.h"
#include "core/parallel.h"
#include "core/report_timings.h"
#include "elements/elements_stage.h"
#include "features/surface_features.h"
#include "io/file_io.h"
#include "io/gltf_writer.h"
#include "io/mesh_writers.h"
#include "io/nifti_io.h"
#include "macro/anatomy_folder.h"
#include "macro/macro_element_stage.h"
#include "neurons/demo_population.h"
#include "reconstruct/checked_reconstruction.h"
#include "volume/label_table.h"

namespace bf::cli {
namespace {

const char* kBuildUsage =
    "usage: brainforest build [--t1 T1.nii.gz] [--atlas LABELS.nii.gz] [--atlas-table TABLE.txt]\n"
    "                         [--hemisphere left|right] [--atlas-shift DX,DY,DZ]\n"
    "                         [--spacing MM] [--point-spacing MM] [--out DIR] [--quiet]\n"
    "Runs segment -> contours -> surfaces (pial and white) -> anatomy -> macro elements -> elements -> neurons ->\n"
    "features and writes DIR (default out/) with report.json; each surface that meets every guarantee also as\n"
    "DIR/NAME.glb for the viewer, the finite-element model as DIR/model/ unless an element is inverted (the report\n"
    "says which), and with it a demo population of Debian's pyramid.nrn in its drawer tree DIR/neurons/.\n"
    "Defaults: Colin27 ch2better + AAL (Debian mricron-data), right hemisphere, 0.7 mm coronal sections.\n";

double secondsSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

int runBuild(const Argv& argv) {
  auto args = Args::parse(argv, {"t1", "atlas", "atlas-table", "hemisphere", "atlas-shift", "spacing", "point-spacing", "out"},
                          {"help", "quiet"});
  if (!args) return fail("build: " + args.message() + "\n" + kBuildUsage);
  if (args->has("help")) {
    std::fputs(kBuildUsage, stdout);
    return 0;
  }
  if (!args->positional().empty()) return fail("build: unexpected argument '" + args->positional().front() + "'");
  auto request = segmentRequestFrom(*args);
  if (!request) return fail("build: " + request.message());
  ContourOptions contourOptions;
  auto spacing = args->number("spacing", contourOptions.spacing);
  if (!spacing || !(*spacing > 0)) return fail("build: --spacing must be a number > 0 (mm)");
  auto pointSpacing = args->number("point-spacing", contourOptions.pointSpacing);
  if (!pointSpacing || !(*pointSpacing > 0)) return fail("build: --point-spacing must be a number > 0 (mm)");
  contourOptions.spacing = *spacing;
  contourOptions.pointSpacing = *pointSpacing;
  const std::string out = args->get("out", "out");
  const bool quiet = args->has("quiet");

  const auto start = std::chrono::steady_clock::now();
  Json report = Json::object();
  report.set("format", "brainforest-build-report").set("version", 1);
  // A run killed before renaming its outputs into place leaves hidden temporaries; this run's own replace them.
  if (const auto stale = io::removeStaleTemporaries(out); !stale.empty() && !quiet)
    std::fprintf(stderr, "build: removed %zu temporary file(s) of an interrupted run under %s\n", stale.size(),
                 out.c_str());

  // Stage 1: segmentation.
  ProgressPrinter segmentPrinter("segment", quiet);
  HemisphereSegmentation solids;
  auto t0 = std::chrono::steady_clock::now();
  auto segmentation = runSegmentStep(*request, out + "/segment", segmentPrinter.progress(), &solids);
  if (!segmentation) return fail(segmentation.message());
  Json segmentJson = *segmentation;
  segmentJson.set("time_s", secondsSince(t0));
  report.set("segment", segmentJson);

  // Stage 2: contours of both solids.
  if (auto s = io::makeDirectories(out + "/contours"); !s) return fail(s.message());
  // The two stacks are independent: extract them side by side.
  struct StackJob {
    const char* name;
    const MaskVolume* solid;
    ProgressPrinter printer;
    ContourStats stats;
    Result<ContourStack> stack = Result<ContourStack>::fail("not run");
    double seconds = 0;
  };
  StackJob jobs[] = {{"pial", &solids.pial, ProgressPrinter("contours pial", quiet), {}},
                     {"white", &solids.white, ProgressPrinter("contours white", quiet), {}}};
  std::vector<std::function<void()>> tasks;
  for (StackJob& job : jobs)
    tasks.push_back([&job, &contourOptions] {
      ContourOptions options = contourOptions;
      options.name = job.name;
      auto c0 = std::chrono::steady_clock::now();
      job.stack = extractContours(*job.solid, options, job.printer.progress(), &job.stats);
      job.seconds = secondsSince(c0);
    });
  parallelInvoke(tasks);
  Json contoursJson = Json::object();
  for (StackJob& job : jobs) {
    if (!job.stack) return fail(std::string("contours of the ") + job.name + " solid: " + job.stack.message());
    // Re-validate what we are about to write, with the same reader users get.
    std::string text = writeContourStack(*job.stack);
    if (auto check = parseContourStack(text); !check)
      return fail(std::string("contour guarantee failed for ") + job.name + ": " + check.message());
    const std::string path = out + "/contours/" + job.name + ".json";
    if (auto s = io::writeFileAtomic(path, text); !s) return fail(s.message());
    Json c = summarizeContourStack(*job.stack);
    c.set("path", path)
        .set("links", job.stack->links.size())
        .set("corrections", job.stats.corrections())
        .set("refits", job.stats.refits)
        .set("raw_fallbacks", job.stats.rawFallbacks)
        .set("dropped_small", job.stats.droppedSmall)
        .set("spacing_mm", contourOptions.spacing)
        .set("point_spacing_mm", contourOptions.pointSpacing)
        .set("time_s", job.seconds);
    contoursJson.set(job.name, c);
  }
  report.set("contours", contoursJson);

  // ---- Stage 3: surfaces (reconstruct/checked_reconstruction.h) ----------
  // Delaunay reconstruction of both stacks, side by side; a surface is
  // written only when every guarantee holds, otherwise the report names the
  // first one that failed and the stage warns (the later stages then have
  // no surface to read).
  {
    if (auto s = io::makeDirectories(out + "/surfaces"); !s) return fail(s.message());
    struct SurfaceJob {
      StackJob* stack;
      ProgressPrinter printer;
      Result<CheckedReconstruction> result = Result<CheckedReconstruction>::fail("not run");
    };
    SurfaceJob surfaceJobs[] = {{&jobs[0], ProgressPrinter("surface pial", quiet)},
                                {&jobs[1], ProgressPrinter("surface white", quiet)}};
    std::vector<std::function<void()>> surfaceTasks;
    for (SurfaceJob& job : surfaceJobs)
      surfaceTasks.push_back([&job] {
        // The segmentation guarantees balls (segment_step.cpp): a tunnel or
        // a cavity is the sections' doing; tunnel cuts and sulcal channels
        // undo them, and a surface they leave with another topology fails.
        ReconstructionOptions options;
        options.openCavities = true;
        options.cutTunnels = true;
        options.expectedTopology = SolidTopology{1, 0, 0};
        job.result = reconstructAndCheck(*job.stack->stack, options, job.printer.progress());
      });
    parallelInvoke(surfaceTasks);
    Json surfacesJson = Json::object();
    double enclosed[2] = {0, 0};
    bool allMet = true;
    for (int i = 0; i < 2; ++i) {
      SurfaceJob& job = surfaceJobs[i];
      const std::string name = job.stack->name;
      if (!job.result) return fail("surface of the " + name + " contours: " + job.result.message());
      Json j = job.result->toJson();
      const std::string failed = job.result->guarantees.firstFailure();
      if (failed.empty()) {
        const TriangleMesh& mesh = job.result->reconstruction.surface;
        const std::string ply = out + "/surfaces/" + name + ".ply", gii = out + "/surfaces/" + name + ".surf.gii";
        if (auto s = io::writeSurfaceByExtension(ply, mesh); !s) return fail(s.message());
        if (auto s = io::writeGiftiSurface(gii, mesh, "CortexRight"); !s) return fail(s.message());
        j.set("ply", ply).set("gifti", gii);
      } else {
        allMet = false;
        std::fprintf(stderr, "brainforest: build: %s surface not written: guarantee not met: %s (%s)\n", name.c_str(),
                     failed.c_str(), job.result->guarantees.failureDetail().c_str());
        // This surface's outputs of an earlier run would pass for this run's: remove them.
        auto removed = io::removeIfPresent({out + "/surfaces/" + name + ".ply", out + "/surfaces/" + name + ".surf.gii",
                                            out + "/" + name + ".glb"});
        if (!removed) return fail("build: stale output of an earlier run: " + removed.message());
        Json stale = Json::array();
        for (const std::string& path : *removed) {
          std::fprintf(stderr, "brainforest: build: removed %s of an earlier run\n", path.c_str());
          stale.push(path);
        }
        j.set("removed_stale", stale);
      }
      j.set("written", failed.empty());
      enclosed[i] = job.result->guarantees.enclosedVolume;
      surfacesJson.set(name, j);
    }
    // The cortical shell between the two surfaces, next to the segmented
    // ribbon it reconstructs (1 ml = 1000 mm3).
    surfacesJson.set("shell_volume_ml", (enclosed[0] - enclosed[1]) / 1000.0);
    if (const Json* seg = report.find("segment"))
      if (const Json* ribbon = seg->find("ribbon"))
        if (const Json* ml = ribbon->find("volume_ml")) surfacesJson.set("ribbon_volume_ml", *ml);
    surfacesJson.set("all_guarantees_met", allMet);

    // ---- Stage 4: anatomy of both surfaces -> out/anatomy/ ----------------
    // Lobes, gyri on the sulcal fundi, lines of symmetry, ribs, columns
    // (native/anatomy/anatomy_stage.h); it also pushes the two surfaces apart
    // where the two reconstructions weave (nesting_repair.h), and the
    // viewer's glbs are those surfaces.  A failure is reported and
    // warned about, and an earlier run's anatomy is removed.
    std::optional<AnatomyResult> anatomy;
    if (allMet) {
      const auto a0 = std::chrono::steady_clock::now();
      ProgressPrinter printer("anatomy", quiet);
      AnatomyInputs in;
      in.pial = surfaceJobs[0].result->reconstruction.surface;
      in.white = surfaceJobs[1].result->reconstruction.surface;
      in.pialPath = out + "/surfaces/pial.ply";
      in.whitePath = out + "/surfaces/white.ply";
      in.atlasPath = request->atlas;
      in.tablePath = request->atlasTable;
      in.atlasShift = request->options.atlasShift;
      in.rightHemisphere = request->options.hemisphere == Hemisphere::Right;
      Status status = Status::ok();
      auto atlas = io::readLabelVolume(request->atlas);
      auto tableText = io::readTextFile(request->atlasTable);
      if (!atlas) status = atlas.status();
      else if (!tableText) status = tableText.status();
      else if (auto table = parseLabelTable(*tableText); !table) status = Status::fail(request->atlasTable + ": " + table.message());
      else {
        in.atlas = std::move(*atlas);
        in.table = std::move(*table);
        auto result = computeAnatomy(in, {}, printer.progress());
        if (!result) status = result.status();
        else if (auto s = writeAnatomy(out + "/anatomy", in, *result); !s) status = s;
        else anatomy = std::move(*result);
      }
      Json anatomyJson = Json::object();
      if (anatomy) {
        anatomyJson = anatomy->report;
        anatomyJson.set("nesting", anatomy->nesting).set("dir", out + "/anatomy");
      } else {
        std::fprintf(stderr, "brainforest: build: anatomy not written: %s\n", status.message().c_str());
        anatomyJson.set("error", status.message());
        auto removed = io::removeIfPresent({out + "/anatomy/anatomy.json", out + "/anatomy/pial.gyri.label.gii",
                                            out + "/anatomy/white.gyri.label.gii", out + "/anatomy/white.columns.func.gii",
                                            out + "/anatomy/pial.columns.func.gii",
                                            out + "/anatomy/pial.surf.gii", out + "/anatomy/pial.input.surf.gii",
                                            out + "/anatomy/white.surf.gii"});
        if (!removed) return fail("build: stale output of an earlier run: " + removed.message());
      }
      anatomyJson.set("written", anatomy.has_value()).set("time_s", secondsSince(a0));
      report.set("anatomy", anatomyJson);
    }

    // ---- Stage 5: macro elements of the anatomy -> out/macro_elements/ ----
    // The conforming quadrilateral layout, a patch per element on each surface,
    // blended and paired (native/macro/macro_element_stage.h), from the files
    // just written (what `brainforest macro-elements --anatomy out/anatomy` reads).
    // A failure is reported and warned about, and an earlier run's output removed.
    std::optional<MacroElementResult> macro;
    if (anatomy) {
      const auto m0 = std::chrono::steady_clock::now();
      ProgressPrinter printer("macro-elements", quiet);
      Status status = Status::ok();
      auto folder = readAnatomyFolder(out + "/anatomy");
      if (!folder) status = folder.status();
      else if (auto result = runMacroElements(*folder, {}, printer.progress()); !result) status = result.status();
      else if (auto s = writeMacroElements(out + "/macro_elements", *folder, *result); !s) status = s;
      else macro = std::move(*result);
      Json macroJson = Json::object();
      if (macro) {
        macroJson = macro->layout;
        macroJson.set("dir", out + "/macro_elements");
        if (const Json* r = macro->json.find("report")) {
          if (const Json* fit = r->find("fit")) macroJson.set("fit", *fit);
          if (const Json* al = r->find("alignment_deg")) macroJson.set("alignment_deg", *al);
          if (const Json* seams = r->find("seams")) macroJson.set("seams", *seams);
        }
      } else {
        std::fprintf(stderr, "brainforest: build: macro elements not written: %s\n", status.message().c_str());
        macroJson.set("error", status.message());
        auto removed = io::removeIfPresent(
            {out + "/macro_elements/macro_elements.json", out + "/macro_elements/white.surf.gii",
             out + "/macro_elements/pial.surf.gii", out + "/macro_elements/white.macro_elements.label.gii",
             out + "/macro_elements/pial.macro_elements.label.gii", out + "/macro_elements/white.uv.func.gii",
             out + "/macro_elements/pial.uv.func.gii"});
        if (!removed) return fail("build: stale output of an earlier run: " + removed.message());
      }
      macroJson.set("written", macro.has_value()).set("time_s", secondsSince(m0));
      report.set("macro_elements", macroJson);
    }
    // ---- Stage 6: hexahedral finite elements -> out/model/ ------------------
    // The thesis's defaults (a split at every second knot, one layer, equidistant) on the macro elements just
    // written (what `brainforest elements --macro-elements out/macro_elements` reads).  The stage refuses a
    // model with an inverted element, naming the first; the refusal is reported and warned about, and an
    // earlier run's model removed, so that no model that fails a guarantee looks current.
    std::optional<ElementsResult> elements;
    Status modelStatus = Status::fail("the macro elements were not written");
    {
      const auto e0 = std::chrono::steady_clock::now();
      Json modelJson = Json::object();
      Status& status = modelStatus;
      if (macro) {
        ProgressPrinter printer("elements", quiet);
        auto result = bf::runElements(out + "/macro_elements", SubdivisionOptions{}, printer.progress());
        if (!result) status = result.status();
        else if (auto s = writeElements(out + "/model", *result); !s) status = s;
        else {
          status = Status::ok();
          modelJson = result->report;
          modelJson.set("dir", out + "/model");
          elements = std::move(*result);
        }
      }
      if (!status) {
        if (macro) std::fprintf(stderr, "brainforest: build: elements not written: %s\n", status.message().c_str());
        modelJson.set("error", status.message());
        std::vector<std::string> stale;
        for (const char* f : {"model.json", "model.geometry.bin", "model.vtu", "model.msh", "model.glb",
                              "white.elements.label.gii", "pial.elements.label.gii"})
          stale.push_back(out + "/model/" + f);
        auto removed = io::removeIfPresent(stale);
        if (!removed) return fail("build: stale output of an earlier run: " + removed.message());
      }
      modelJson.set("written", status.isOk()).set("time_s", secondsSince(e0));
      report.set("model", modelJson);
    }

    // ---- Stage 7: the demo population -> out/neurons/ -------------------------
    // Copies of Debian's traced pyramidal cell (read from its hoc by neurons/ntscable_cell: no NEURON, no
    // Python) at kDemoDensity over the model just written, as `brainforest neurons place` would place them
    // (native/neurons/demo_population.h).  Without a model, or on a failure, the report says why and an
    // earlier run's drawer tree is removed.
    {
      ProgressPrinter printer("neurons", quiet);
      auto neurons = runDemoPopulation(elements ? &elements->model : nullptr, modelStatus.message(),
                                       out + "/model/model.json", out + "/neurons", DemoPopulationOptions{},
                                       printer.progress());
      if (!neurons) return fail("build: stale output of an earlier run: " + neurons.message());
      if (elements && !neurons->find("written")->asBool())
        std::fprintf(stderr, "brainforest: build: neurons not written: %s\n", neurons->find("error")->asString().c_str());
      report.set("neurons", *neurons);
    }

    // The element of each of the anatomy's vertices, for the glbs (the white's first #V: the layout's own
    // vertices come after them).
    std::vector<int> whiteElements, pialElements;
    if (macro) {
      whiteElements.assign(macro->whiteLabels.begin(), macro->whiteLabels.begin() + anatomy->white.vertices.size());
      pialElements = macro->pialLabels;
    }

    // ---- Stage 4: features of each written surface -> out/<name>.glb ----
    // The feature stage at the millimetre scale (a Taubin-smoothed copy, 2 mm
    // neighbourhoods: the folds' curvatures, not the 0.7 mm terraces'; regions,
    // extremal points) and the viewer's Draco-compressed glb (io/gltf_writer.h), side by side.
    struct GlbJob {
      std::string name;
      const TriangleMesh* mesh;
      const std::vector<int>* gyri;  // the anatomy's gyrus per vertex, or null
      const std::vector<int>* elements;  // the macro element per vertex, or null
      std::string path;
      Status status;
      std::size_t bytes = 0;
      double seconds = 0;
      std::string fit;   // the curvature fit auto chose: interpolate (order 4) or approximate (order 2)
      int fitOrder = 0;
    };
    std::vector<GlbJob> glbJobs;
    for (SurfaceJob& job : surfaceJobs)
      if (job.result->guarantees.firstFailure().empty())
        glbJobs.push_back({job.stack->name,
                           !anatomy ? &job.result->reconstruction.surface
                           : job.stack->name == std::string("white") ? &anatomy->white
                                                                     : &anatomy->pial,
                           anatomy ? (job.stack->name == std::string("white") ? &anatomy->anatomy.whiteLabels
                                                                              : &anatomy->anatomy.pialLabels)
                                   : nullptr,
                           macro ? (job.stack->name == std::string("white") ? &whiteElements : &pialElements) : nullptr,
                           out + "/" + job.stack->name + ".glb", Status::ok(), 0, 0, "", 0});
    std::vector<std::function<void()>> glbTasks;
    for (GlbJob& job : glbJobs)
      glbTasks.push_back([&job, quiet] {
        const auto g0 = std::chrono::steady_clock::now();
        ProgressPrinter printer("features " + job.name, quiet);
        const SurfaceFeatureOptions options = millimetreScaleFeatureOptions();
        auto features = surfaceFeatures(*job.mesh, options, printer.progress());
        if (!features) {
          job.status = Status::fail("features of the " + job.name + " surface: " + features.message());
          return;
        }
        const bool approximated = features->curvatures.chosenFit == CurvatureFit::kApproximate;
        job.fit = approximated ? "approximate" : "interpolate";
        job.fitOrder = approximated ? 2 : 4;
        io::GlbStats stats;
        io::GlbSurface surface = io::glbSurfaceOf(job.name, *job.mesh, *features, options.curvature.neighbourhood);
        surface.gyrusIds = job.gyri;
        surface.macroElementIds = job.elements;
        job.status = io::writeSurfaceGlb(job.path, {surface}, {}, &stats);
        job.bytes = stats.bytes;
        job.seconds = secondsSince(g0);
      });
    parallelInvoke(glbTasks);
    for (GlbJob& job : glbJobs) {
      if (!job.status) return fail(job.status.message());
      if (Json* j = surfacesJson.find(job.name)) j->set("glb", job.path).set("glb_bytes", job.bytes).set("features_s", job.seconds)
                                                    .set("features_smoothing_iterations", kFeatureSmoothingIterations)
                                                    .set("features_radius_mm", kFeatureRadiusMm)
                                                    .set("features_fit", job.fit)
                                                    .set("features_fit_order", job.fitOrder);
    }
    report.set("surfaces", surfacesJson);
  }

  report.set("total_s", secondsSince(start));
  if (auto s = io::writeFileAtomic(out + "/report.json", withoutTimings(report).dump(2) + "\n"); !s) return fail(s.message());
  if (auto s = io::writeFileAtomic(out + "/timings.json", timingsOf(report).dump(2) + "\n"); !s) return fail(s.message());

  Json summary = Json::object();
  summary.set("out", out).set("report", out + "/report.json").set("total_s", std::round(secondsSince(start) * 100) / 100);
  std::printf("%s\n", summary.dump().c_str());
  return 0;
}

}  // namespace bf::cli
