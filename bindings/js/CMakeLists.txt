# The WebAssembly module of the npm package (scripts/build_wasm.sh configures this with
# emscripten): the library's archive with every mdn_* function of the C header exported, written
# as wasm/meshdenoise.mjs (an ES module factory) and wasm/meshdenoise.wasm in this binary
# directory; build_wasm.sh puts them into the package as src/wasm/.

# The exports are the header's functions, read from it, so that a new function cannot be missed.
file(STRINGS ${PROJECT_SOURCE_DIR}/include/meshdenoise/meshdenoise.h mdn_api_lines
     REGEX "^MDN_API .*[ *]mdn_[a-z0-9_]+\\(")
set(mdn_wasm_exports _malloc _free _mdnjs_heap_in_use)
foreach(line ${mdn_api_lines})
  string(REGEX MATCH "mdn_[a-z0-9_]+\\(" name "${line}")
  string(REPLACE "(" "" name "${name}")
  list(APPEND mdn_wasm_exports _${name})
endforeach()
list(JOIN mdn_wasm_exports "," mdn_wasm_exports)

add_executable(meshdenoise_wasm heap.c)
target_link_libraries(meshdenoise_wasm PRIVATE meshdenoise_static)
set_target_properties(meshdenoise_wasm PROPERTIES OUTPUT_NAME meshdenoise SUFFIX ".mjs"
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/wasm)
# One module for the browser's page and workers and for Node.js: the package's loader
# (src/module.js) hands it the .wasm bytes itself, so emscripten's own file loading is not used.
# Memory grows as meshes need (up to wasm32's 4 GiB); no file system; 64-bit integers (the
# parameters' long long) cross as BigInt.
target_link_options(meshdenoise_wasm PRIVATE
  -sMODULARIZE=1 -sEXPORT_ES6=1 -sEXPORT_NAME=createMeshdenoiseModule
  -sENVIRONMENT=web,worker -sFILESYSTEM=0
  -sALLOW_MEMORY_GROWTH=1 -sMAXIMUM_MEMORY=4GB -sALLOW_TABLE_GROWTH=1
  "-sEXPORTED_FUNCTIONS=${mdn_wasm_exports}"
  "-sEXPORTED_RUNTIME_METHODS=addFunction,removeFunction,UTF8ToString,stringToUTF8,lengthBytesUTF8"
  -sWASM_BIGINT=1 -sINCOMING_MODULE_JS_API=wasmBinary)
