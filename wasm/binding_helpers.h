// What every embind binding file of wasm/ (bindings.cpp, features_bindings.cpp,
// splines_bindings.cpp, elements_bindings.cpp) shares: copies between std::vector
// and JS typed arrays, the {ok, error} result objects, and the argument checks
// that more than one binding makes.  One place, so that the four files keep one
// convention at the boundary:
//
// - Errors are values.  The WASM build links with -sDISABLE_EXCEPTION_CATCHING=1
//   (smaller, faster code), so a C++ throw is fatal to the call: no C++ catch
//   sees it, it leaves the module as a bare number, skipping every destructor,
//   and the heap is not to be trusted afterwards.  So no path reachable from a
//   binding throws (issue 19); every function returns an object
//   {ok: true, error: "", ...} or {ok: false, error: message} (as in
//   elalish/manifold), and the JS layer (wasm/errors.mjs unwrap) turns the
//   failure into a BrainForestError carrying the message unchanged.
// - Flat typed arrays in and out, copied: a view into the WASM heap would be
//   detached when the heap grows (-sALLOW_MEMORY_GROWTH=1), a copy stays valid.
// - The JS layer checks argument types and sizes first; the checks here are the
//   contract the core relies on and also guard direct calls of the raw module.
#pragma once

#include <emscripten/bind.h>
#include <emscripten/val.h>

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

namespace bf::wasm {

// A JS typed array (`ctor` names it: "Float64Array", "Uint32Array", ...) holding a copy of `data`.
template <class T>
emscripten::val typedArrayCopy(const char* ctor, const std::vector<T>& data) {
  return emscripten::val::global(ctor).new_(emscripten::typed_memory_view(data.size(), data.data()));
}

// A copy of a JS typed array of T's type (Float64Array for double, Int32Array for int32_t: the JS
// layer checks the type) made by one TypedArray.set into the heap, not element by element.
template <class T>
std::vector<T> copyTypedArray(const emscripten::val& array) {
  std::vector<T> out(array["length"].as<size_t>());
  if (!out.empty())
    emscripten::val(emscripten::typed_memory_view(out.size(), out.data())).call<void>("set", array);
  return out;
}

// Numbers of a JS array or typed array of any type, as doubles (exact for every JS number).
inline std::vector<double> numbers(const emscripten::val& v) {
  return emscripten::convertJSArrayToNumberVector<double>(v);
}

// {ok: false, error: message}: what a binding returns instead of throwing.
inline emscripten::val failure(const std::string& message) {
  emscripten::val r = emscripten::val::object();
  r.set("ok", false);
  r.set("error", message);
  return r;
}

// {ok: true, error: ""}: a binding sets its outputs on it.
inline emscripten::val success() {
  emscripten::val r = emscripten::val::object();
  r.set("ok", true);
  r.set("error", std::string());
  return r;
}

inline bool isFiniteVector(const std::vector<double>& x) {
  for (double a : x)
    if (!std::isfinite(a)) return false;
  return true;
}

// "<what>: <name> has N numbers, not a multiple of 3" when `count` is not whole xyz triples, else
// empty: the check of every array of points or triangles that crosses the boundary.
inline std::string notTriples(const std::string& what, const char* name, size_t count) {
  if (count % 3 == 0) return {};
  return what + ": " + name + " has " + std::to_string(count) + " numbers, not a multiple of 3";
}

}  // namespace bf::wasm
