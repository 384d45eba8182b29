# The WebAssembly edge: embind bindings over bf_core, linked twice from the same objects.
#   brainforest_core_node.js/.wasm  CommonJS factory `createBrainForest` for the Node test layer
#   brainforest_core.mjs/.wasm      ES6 factory for the browser viewer (web and worker only)
# The helpers every bindings file shares are binding_helpers.h.  The idiomatic JS layer (argument
# checks, BrainForestError) is wasm/brainforest*.mjs, wasm/*_api.mjs and wasm/errors.mjs; the server
# (tools/serve.mjs) serves this output folder first and wasm/ second under /wasm/.
add_library(bf_bindings OBJECT bindings.cpp splines_bindings.cpp features_bindings.cpp elements_bindings.cpp)
target_link_libraries(bf_bindings PRIVATE bf_core)
target_compile_options(bf_bindings PRIVATE -Wall -Wextra -Wno-unused-parameter -Werror)
target_compile_definitions(bf_bindings PRIVATE BF_VERSION="${PROJECT_VERSION}")

set(BF_WASM_LINK_FLAGS
  --bind
  -O3
  -sMODULARIZE=1
  -sEXPORT_NAME=createBrainForest
  -sALLOW_MEMORY_GROWTH=1
  -sDISABLE_EXCEPTION_CATCHING=1
  -sFILESYSTEM=0)

add_executable(brainforest_core_node $<TARGET_OBJECTS:bf_bindings>)
target_link_libraries(brainforest_core_node PRIVATE bf_core)
target_link_options(brainforest_core_node PRIVATE ${BF_WASM_LINK_FLAGS} -sENVIRONMENT=node)
set_target_properties(brainforest_core_node PROPERTIES SUFFIX ".js")

add_executable(brainforest_core_web $<TARGET_OBJECTS:bf_bindings>)
target_link_libraries(brainforest_core_web PRIVATE bf_core)
target_link_options(brainforest_core_web PRIVATE ${BF_WASM_LINK_FLAGS} -sEXPORT_ES6=1 -sENVIRONMENT=web,worker)
set_target_properties(brainforest_core_web PROPERTIES OUTPUT_NAME brainforest_core SUFFIX ".mjs")

# The repo's package.json has no "type", so .js here is CommonJS; say it explicitly so that the
# Node module stays CommonJS even if that changes.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/package.json "{\"type\": \"commonjs\"}\n")
