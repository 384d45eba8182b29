// The subcommands of `brainforest`, named after the thesis's tools.
// Each takes its own arguments (after the subcommand name) and returns the
// process exit code; errors are printed as one line on stderr.
#pragma once

#include <string>
#include <vector>

namespace bf::cli {

using Argv = std::vector<std::string>;

int runSegment(const Argv& args);   // MRI -> white and pial solids (segment_command.cpp)
int runContours(const Argv& args);  // solid -> serial-section contour stack (contours_command.cpp)
int runInspect(const Argv& args);   // JSON summary of any BrainForest file (inspect_command.cpp)
int runBuild(const Argv& args);     // the main job on the default data (build_command.cpp)
int runFitSurface(const Argv& args);  // grid -> smoothing tensor spline (fit_command.cpp)
int runFitCurve(const Argv& args);    // points -> smoothing spline curve (fit_command.cpp)
int runReconstruct(const Argv& args);  // contour stack -> closed surface (reconstruct_command.cpp)
int runCurvature(const Argv& args);   // mesh -> curvatures, regions, extremal points (curvature_command.cpp)
int runAnatomy(const Argv& args);     // surfaces + atlas -> lobes, gyri, lines, columns (anatomy_command.cpp)
int runMacroElements(const Argv& args);  // anatomy -> quadrilateral macro elements (macro_elements_command.cpp)
int runElements(const Argv& args);  // macro elements -> hexahedral finite elements (elements_command.cpp)
int runLocate(const Argv& args);    // points -> element and local (u, v, w) (elements_command.cpp)
int runSection(const Argv& args);   // plane -> section polygons of the elements (elements_command.cpp)
int runNeurons(const Argv& args);   // SWC cells -> drawer tree: assign, place (neurons_command.cpp)

// Print "brainforest: <message>" on stderr and return the failure exit code.
int fail(const std::string& message);

}  // namespace bf::cli
