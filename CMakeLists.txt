cmake_minimum_required(VERSION 3.20)
project(zsweep CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(ZSWEEP_TESTS "Build the native unit tests" ON)
option(ZSWEEP_SANITIZE "Build with ASan and UBSan" OFF)

# GLM alone, never all of /usr/include (the WASM build must not see host headers).
find_path(GLM_INCLUDE_DIR glm/glm.hpp PATHS /usr/include NO_CMAKE_FIND_ROOT_PATH)
if(NOT GLM_INCLUDE_DIR)
  message(FATAL_ERROR "GLM not found: apt-get install -y libglm-dev")
endif()
set(GLM_ONLY_DIR ${CMAKE_BINARY_DIR}/glm-include)
file(MAKE_DIRECTORY ${GLM_ONLY_DIR})
if(NOT EXISTS ${GLM_ONLY_DIR}/glm)
  file(CREATE_LINK ${GLM_INCLUDE_DIR}/glm ${GLM_ONLY_DIR}/glm SYMBOLIC)
endif()

# The core: the same sources for the native and the WASM build.
file(GLOB ZSWEEP_CORE_SOURCES CONFIGURE_DEPENDS
  cpp/mesh/*.cpp cpp/sweep/*.cpp cpp/integrate/*.cpp)
add_library(zsweep_core STATIC ${ZSWEEP_CORE_SOURCES})
target_include_directories(zsweep_core PUBLIC cpp/include cpp)
target_include_directories(zsweep_core SYSTEM PUBLIC ${GLM_ONLY_DIR})
target_compile_definitions(zsweep_core PUBLIC GLM_FORCE_XYZW_ONLY)
if(NOT EMSCRIPTEN)
  target_compile_options(zsweep_core PRIVATE -Wall -Wextra)
endif()
if(ZSWEEP_SANITIZE)
  target_compile_options(zsweep_core PUBLIC -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(zsweep_core PUBLIC -fsanitize=address,undefined)
endif()

if(EMSCRIPTEN)
  add_subdirectory(cpp/bindings)
elseif(ZSWEEP_TESTS)
  enable_testing()
  add_subdirectory(tests/cpp)
endif()
