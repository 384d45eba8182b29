// `brainforest`: the command-line program.  Dispatches to one subcommand per
// pipeline stage (commands.h).
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <new>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>

#include "cli/commands.h"
#include "core/parallel.h"
#include "io/file_io.h"

namespace {

struct Command {
  const char* name;
  int (*run)(const bf::cli::Argv&);
  const char* summary;
};

const Command kCommands[] = {
    {"segment", bf::cli::runSegment, "segment one hemisphere of a T1 MRI into white and pial solids"},
    {"contours", bf::cli::runContours, "cut a solid into serial-section contours (B-spline Contourer)"},
    {"inspect", bf::cli::runInspect, "print a JSON summary of a BrainForest file"},
    {"build", bf::cli::runBuild, "run the whole pipeline (default: Colin27 right hemisphere)"},
    {"fit-surface", bf::cli::runFitSurface, "smoothing B-spline surface of a data grid (Dierckx regrid)"},
    {"fit-curve", bf::cli::runFitCurve, "smoothing B-spline curve of a point sequence (Dierckx curfit/percur)"},
    {"reconstruct", bf::cli::runReconstruct, "closed surface from a contour stack (Delaunay, NUAGES)"},
    {"curvature", bf::cli::runCurvature, "principal curvatures, shape metrics, regions, crest/valley points of a mesh"},
    {"anatomy", bf::cli::runAnatomy, "lobes, gyri bounded by sulcal fundi, lines of symmetry, ribs, columns of a hemisphere"},
    {"macro-elements", bf::cli::runMacroElements, "quadrilateral macro elements of the neocortex, patches on both surfaces"},
    {"elements", bf::cli::runElements, "hexahedral finite elements of the macro elements, the model's hierarchy"},
    {"locate", bf::cli::runLocate, "the element and local (u, v, w) of points in a model"},
    {"section", bf::cli::runSection, "the section of a model's elements by a plane: polygons and area"},
    {"neurons", bf::cli::runNeurons, "SWC cells in the model's drawers: assign traced cells, place a population"},
};

void usage(FILE* to) {
  std::fprintf(to, "usage: brainforest <command> [options]\n\ncommands:\n");
  for (const auto& c : kCommands) std::fprintf(to, "  %-14s %s\n", c.name, c.summary);
  std::fprintf(to, "\n`brainforest <command> --help` describes a command's options.\n");
  std::fprintf(to, "BRAINFOREST_THREADS=N limits the threads to N (default: the cores); outputs are the same.\n");
  std::fprintf(to, "Every command also takes --max-json-mb N: the largest JSON file read whole into a document tree\n"
                   "(model.json, anatomy.json, macro_elements.json, GRID/PTS JSON; default %g MB; contour stacks are\n"
                   "streamed and have no limit).\n", bf::io::kDefaultJsonLimitMb);
}

}  // namespace

namespace bf::cli {
int fail(const std::string& message) {
  std::fprintf(stderr, "brainforest: %s\n", message.c_str());
  return 1;
}
}  // namespace bf::cli

int main(int argc, char** argv) {
  if (argc < 2) {
    usage(stderr);
    return 2;
  }
  // Every output is the same at any thread count (the byte-identity tests run 1 and 8); the variable lets a
  // shared machine's user, or those tests, choose.
  if (const char* threads = std::getenv("BRAINFOREST_THREADS"); threads && *threads) {
    char* end = nullptr;
    const long n = std::strtol(threads, &end, 10);
    if (*end != '\0' || n < 1 || n > 256) {
      std::fprintf(stderr, "brainforest: BRAINFOREST_THREADS=%s: expected a whole number of threads from 1 to 256\n",
                   threads);
      return 2;
    }
    bf::setThreadLimit(static_cast<unsigned>(n));
  }
  std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    usage(stdout);
    return 0;
  }
  if (name == "--version") {
    std::printf("brainforest %s\n", BF_VERSION);
    return 0;
  }
  bf::cli::Argv rest;
  // --max-json-mb N, global: taken out before the command parses its own options (file_io.h).
  for (int i = 2; i < argc; ++i) {
    if (std::strcmp(argv[i], "--max-json-mb") != 0) {
      rest.emplace_back(argv[i]);
      continue;
    }
    char* end = nullptr;
    const double mb = i + 1 < argc ? std::strtod(argv[i + 1], &end) : 0.0;
    if (i + 1 >= argc || end == argv[i + 1] || *end != '\0' || !std::isfinite(mb) || mb <= 0) {
      std::fprintf(stderr, "brainforest: --max-json-mb: expected a positive number of MB\n");
      return 2;
    }
    bf::io::setJsonLimitMb(mb);
    ++i;
  }
  for (const auto& c : kCommands)
    if (name == c.name) {
      // Errors are values; what still throws (memory exhausted, a library's exception, a worker's exception
      // rethrown by parallelInvoke) ends here as one line and exit 1, never as std::terminate's abort.
      try {
        return c.run(rest);
      } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "brainforest: %s: out of memory\n", name.c_str());
      } catch (const std::exception& e) {
        std::fprintf(stderr, "brainforest: %s: internal error: %s\n", name.c_str(), e.what());
      } catch (...) {
        std::fprintf(stderr, "brainforest: %s: internal error: an unknown exception\n", name.c_str());
      }
      return 1;
    }
  std::fprintf(stderr, "brainforest: unknown command '%s'\n", name.c_str());
  usage(stderr);
  return 2;
}
