find_package(GTest REQUIRED)
file(GLOB ZSWEEP_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/reference/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_executable(zsweep_tests ${ZSWEEP_TEST_SOURCES})
target_link_libraries(zsweep_tests PRIVATE zsweep_core GTest::gtest GTest::gtest_main)
target_include_directories(zsweep_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
include(GoogleTest)
gtest_discover_tests(zsweep_tests DISCOVERY_TIMEOUT 60)

# Native renderer of dumped scenes for the WASM/native parity test
# (tests/wasm/native-parity.test.ts); not part of zsweep_tests.
add_executable(zsweep_render_native ${CMAKE_CURRENT_SOURCE_DIR}/../native-render/render_native.cpp)
target_link_libraries(zsweep_render_native PRIVATE zsweep_core)
