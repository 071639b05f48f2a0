# The WebAssembly module: dist/wasm/zsweep_core.js (ES6 factory
# createZSweepModule) + zsweep_core.wasm. Added by the top-level CMakeLists only
# under Emscripten; this directory is the only place with Emscripten code.

set(ZSWEEP_WASM_OUTPUT_DIR ${PROJECT_SOURCE_DIR}/dist/wasm CACHE PATH
  "Directory that receives zsweep_core.js and zsweep_core.wasm")

# Native WebAssembly exceptions (zero cost until thrown) in the core and here,
# instead of -fno-exceptions: a failed memory growth makes operator new throw
# std::bad_alloc inside the core's std::vectors, and wasm_api.cpp turns it into
# StatusCode::OutOfMemory. With -fno-exceptions it would abort the module.
target_compile_options(zsweep_core PUBLIC -fwasm-exceptions)
# 128-bit SIMD (Chromium and Node 20 run it): the integrators' two-lane series
# and the compiler's auto-vectorisation use it.
target_compile_options(zsweep_core PUBLIC -msimd128)
# Saturating float-to-int conversions (no range-check branches around each
# trunc) and memory.copy/fill for memcpy/memset; both run wherever SIMD does.
target_compile_options(zsweep_core PUBLIC -mnontrapping-fptoint -mbulk-memory)

# The pthread build (-DZSWEEP_WASM_THREADS=ON, its own build tree, output
# dist/wasm-mt/): the core's image tiles run on std::thread, i.e. Web Workers
# over a SharedArrayBuffer. The workers are started with the module (a pool):
# a thread created later would need the JS event loop to start its Worker, and
# render() blocks in join(), so wasm_api.cpp caps threads at pool size + 1.
# The TS wrapper loads it where memory can be shared (cross-origin isolated
# pages, Node) and the single-thread module elsewhere.
option(ZSWEEP_WASM_THREADS "Build the pthread module (Web Workers, shared memory)" OFF)
set(ZSWEEP_WASM_POOL_SIZE 4 CACHE STRING "Workers started with the pthread module")
if(ZSWEEP_WASM_THREADS)
  target_compile_options(zsweep_core PUBLIC -pthread)
endif()

add_executable(zsweep_wasm wasm_api.cpp)
target_link_libraries(zsweep_wasm PRIVATE zsweep_core)
# The C ABI takes the core's warning set too (CMakeLists.txt).
target_compile_options(zsweep_wasm PRIVATE ${ZSWEEP_WARNINGS})
set_target_properties(zsweep_wasm PROPERTIES
  OUTPUT_NAME zsweep_core
  SUFFIX ".js"
  RUNTIME_OUTPUT_DIRECTORY ${ZSWEEP_WASM_OUTPUT_DIR})

set(ZSWEEP_WASM_EXPORTS
  _zs_abi_version _zs_stats_fields _zs_load_report_fields _zs_camera_fields
  _zs_create _zs_destroy _zs_last_error_code _zs_last_error_message
  _zs_set_mesh _zs_get_load_report _zs_set_transfer_function _zs_set_camera
  _zs_set_options _zs_render _zs_rgba8 _zs_rgba_float _zs_width _zs_height
  _zs_get_stats _zs_max_threads _zs_layout_json _malloc _free)
list(JOIN ZSWEEP_WASM_EXPORTS "," ZSWEEP_WASM_EXPORTS_CSV)

set(ZSWEEP_PRE_JS ${CMAKE_CURRENT_SOURCE_DIR}/node_shim.pre.js)
target_link_options(zsweep_wasm PRIVATE
  -O3
  -fwasm-exceptions
  -sMODULARIZE=1
  -sEXPORT_ES6=1
  -sEXPORT_NAME=createZSweepModule
  -sENVIRONMENT=web,worker,node
  -sALLOW_MEMORY_GROWTH=1
  -sMAXIMUM_MEMORY=4GB
  # With memory growth malloc returns null instead of aborting; say so explicitly.
  -sABORTING_MALLOC=0
  -sFILESYSTEM=0
  # No eval / new Function: the module must run under a strict CSP.
  -sDYNAMIC_EXECUTION=0
  # A library must not install process-wide handlers in its host.
  -sNODEJS_CATCH_EXIT=0
  -sNODEJS_CATCH_REJECTION=0
  -sTEXTDECODER=2
  -sEXPORTED_FUNCTIONS=${ZSWEEP_WASM_EXPORTS_CSV}
  -sEXPORTED_RUNTIME_METHODS=HEAPU8
  "SHELL:--pre-js ${ZSWEEP_PRE_JS}")
set_property(TARGET zsweep_wasm APPEND PROPERTY LINK_DEPENDS ${ZSWEEP_PRE_JS})
if(ZSWEEP_WASM_THREADS)
  target_compile_definitions(zsweep_wasm PRIVATE ZSWEEP_WASM_POOL_SIZE=${ZSWEEP_WASM_POOL_SIZE})
  # Typed catch clauses under -pthread need it with this toolchain (see the file).
  target_sources(zsweep_wasm PRIVATE unwind_pthreads.cpp)
  # Memory growth with shared memory makes JS heap views slower to use; the
  # boundary is coarse (whole arrays per call), so that costs nothing here.
  target_link_options(zsweep_wasm PRIVATE -pthread -sPTHREAD_POOL_SIZE=${ZSWEEP_WASM_POOL_SIZE}
    -sPTHREAD_POOL_SIZE_STRICT=2 -Wno-pthreads-mem-growth)
endif()

# The native GoogleTest suite (tests/cpp) compiled to WASM and run under Node,
# so the core is tested as it runs in the browser (32-bit size_t, wasm float
# semantics). Off by default: npm test configures it in its own build tree.
option(ZSWEEP_WASM_TESTS "Build tests/cpp as zsweep_tests_wasm.js (run with node)" OFF)
if(ZSWEEP_WASM_TESTS)
  set(ZSWEEP_GTEST_SOURCE_DIR /usr/src/googletest/googletest CACHE PATH "GoogleTest sources (libgtest-dev)")
  set(gtest_disable_pthreads ON CACHE BOOL "" FORCE)
  add_subdirectory(${ZSWEEP_GTEST_SOURCE_DIR} ${CMAKE_BINARY_DIR}/googletest EXCLUDE_FROM_ALL)
  target_compile_options(gtest PRIVATE -fwasm-exceptions)
  target_compile_options(gtest_main PRIVATE -fwasm-exceptions)
  set(ZSWEEP_TESTS_DIR ${PROJECT_SOURCE_DIR}/tests/cpp)
  file(GLOB ZSWEEP_WASM_TEST_SOURCES CONFIGURE_DEPENDS ${ZSWEEP_TESTS_DIR}/*.cpp
    ${ZSWEEP_TESTS_DIR}/reference/*.cpp ${ZSWEEP_TESTS_DIR}/support/*.cpp)
  add_executable(zsweep_tests_wasm ${ZSWEEP_WASM_TEST_SOURCES})
  target_include_directories(zsweep_tests_wasm PRIVATE ${ZSWEEP_TESTS_DIR})
  target_link_libraries(zsweep_tests_wasm PRIVATE zsweep_core gtest gtest_main)
  # CommonJS glue: .cjs, since package.json says "type": "module".
  set_target_properties(zsweep_tests_wasm PROPERTIES SUFFIX ".cjs")
  target_link_options(zsweep_tests_wasm PRIVATE
    -O3 -fwasm-exceptions -sENVIRONMENT=node -sNODERAWFS=1 -sEXIT_RUNTIME=1
    -sALLOW_MEMORY_GROWTH=1 -sMAXIMUM_MEMORY=4GB -sTOTAL_STACK=8MB
    "SHELL:--pre-js ${CMAKE_CURRENT_SOURCE_DIR}/node_tests.pre.js")
  set_property(TARGET zsweep_tests_wasm APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/node_tests.pre.js)
endif()
