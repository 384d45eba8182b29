// embind bindings: the BrainForest core as raw functions for wasm/brainforest*.mjs
// (contour stacks and the version; the other stages are in wasm/*_bindings.cpp).
//
// As in elalish/manifold, the boundary carries plain values and flat typed
// arrays only, and errors are values: every function returns an object
// {ok: false, error: message} instead of throwing, since the build cannot catch
// a C++ exception (wasm/binding_helpers.h says why and holds the helpers).  The
// JS layer checks arguments before calling and turns error values into
// BrainForestError (wasm/errors.mjs).
#include <emscripten/bind.h>
#include <emscripten/val.h>

#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "binding_helpers.h"
#include "contours/contour_stack_io.h"

namespace {

using emscripten::val;
using namespace bf::wasm;

// parseContours(text) -> {ok, error, name, summary, sections, frame, geometry} where
//   summary   JSON string of summarizeContourStack (the same as `brainforest inspect`)
//   sections  Float64Array (#sections) of section offsets, mm along the normal
//   frame     Float64Array (12): origin xyz, uAxis xyz, vAxis xyz, normal xyz
//   geometry  {points: Float32Array (3 * #points) world xyz mm,
//              uv: Float32Array (2 * #points) section coordinates mm,
//              contourStart: Uint32Array (#contours + 1), point index where each contour starts
//                            (the last entry is #points; a contour is closed, its last point is
//                            not a repeat of the first),
//              contourSection: Uint32Array (#contours), section index of each contour,
//              contourDepth: Int32Array (#contours), nesting depth (0 = outer, odd = hole),
//              sectionStart: Uint32Array (#sections + 1), first contour of each section}
// Contours are listed section by section, in file order within a section.
val parseContours(const std::string& text) {
  bf::Result<bf::ContourStack> parsed = bf::parseContourStack(text);
  if (!parsed) return failure(parsed.message());
  const bf::ContourStack& stack = *parsed;

  std::vector<double> offsets;
  std::vector<float> points, uv;
  std::vector<uint32_t> contourStart, contourSection, sectionStart;
  std::vector<int32_t> contourDepth;
  offsets.reserve(stack.sections.size());
  for (size_t s = 0; s < stack.sections.size(); ++s) {
    const bf::Section& section = stack.sections[s];
    offsets.push_back(section.offset);
    sectionStart.push_back(static_cast<uint32_t>(contourSection.size()));
    for (size_t c = 0; c < section.contours.size(); ++c) {
      contourStart.push_back(static_cast<uint32_t>(points.size() / 3));
      contourSection.push_back(static_cast<uint32_t>(s));
      contourDepth.push_back(c < section.depth.size() ? section.depth[c] : 0);
      for (const Eigen::Vector2d& p : section.contours[c]) {
        const Eigen::Vector3d w = stack.toWorld(section.offset, p);
        points.insert(points.end(), {float(w.x()), float(w.y()), float(w.z())});
        uv.insert(uv.end(), {float(p.x()), float(p.y())});
      }
    }
  }
  contourStart.push_back(static_cast<uint32_t>(points.size() / 3));
  sectionStart.push_back(static_cast<uint32_t>(contourSection.size()));

  const bf::SectionFrame& f = stack.frame;
  std::vector<double> frame;
  for (const Eigen::Vector3d* a : {&f.origin, &f.uAxis, &f.vAxis, &f.normal})
    frame.insert(frame.end(), {a->x(), a->y(), a->z()});

  val geometry = val::object();
  geometry.set("points", typedArrayCopy("Float32Array", points));
  geometry.set("uv", typedArrayCopy("Float32Array", uv));
  geometry.set("contourStart", typedArrayCopy("Uint32Array", contourStart));
  geometry.set("contourSection", typedArrayCopy("Uint32Array", contourSection));
  geometry.set("contourDepth", typedArrayCopy("Int32Array", contourDepth));
  geometry.set("sectionStart", typedArrayCopy("Uint32Array", sectionStart));

  val r = success();
  r.set("name", stack.name);
  r.set("summary", bf::summarizeContourStack(stack).dump());
  r.set("sections", typedArrayCopy("Float64Array", offsets));
  r.set("frame", typedArrayCopy("Float64Array", frame));
  r.set("geometry", geometry);
  return r;
}

std::string version() { return BF_VERSION; }

// Kills the module on purpose, the way a failed check or an uncaught C++ throw does (Emscripten's
// abort: the module is dead afterwards), so that the viewer's browser tests can check that a worker
// whose core died is restarted (issue 19).  Only the workers' debug message calls it.
void debugAbort() { std::abort(); }

}  // namespace

EMSCRIPTEN_BINDINGS(brainforest) {
  emscripten::function("parseContours", &parseContours);
  emscripten::function("version", &version);
  emscripten::function("debugAbort", &debugAbort);
}
