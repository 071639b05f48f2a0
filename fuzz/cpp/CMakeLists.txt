# libFuzzer targets (ZSWEEP_FUZZ=ON, clang only): fuzz_mesh, fuzz_tf, fuzz_camera.
# The core is built with coverage instrumentation and ASan + UBSan. UBSan checks
# stay recoverable so that fuzz/known-issues.supp can silence a reported, still
# open bug during long runs; scripts/fuzz.sh sets UBSAN_OPTIONS=halt_on_error=1,
# so any other report aborts and libFuzzer keeps the input.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(WARNING "ZSWEEP_FUZZ: the fuzz targets need clang (-DCMAKE_CXX_COMPILER=clang++-14); none added")
  return()
endif()
set(ZSWEEP_FUZZ_SAN -fsanitize=address,undefined -fno-omit-frame-pointer)
target_compile_options(zsweep_core PRIVATE -fsanitize=fuzzer-no-link)
target_compile_options(zsweep_core PUBLIC ${ZSWEEP_FUZZ_SAN})
target_link_options(zsweep_core PUBLIC ${ZSWEEP_FUZZ_SAN})
foreach(name mesh tf camera)
  add_executable(fuzz_${name} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE zsweep_core)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer -Wall -Wextra)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
