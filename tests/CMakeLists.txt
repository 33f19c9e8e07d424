find_package(GTest REQUIRED)
file(GLOB BLOCKSIM_TEST_SOURCES CONFIGURE_DEPENDS core/*.cpp blocks/*.cpp design/*.cpp ensemble/*.cpp)
if(NOT BLOCKSIM_WITH_HDF5)
  list(FILTER BLOCKSIM_TEST_SOURCES EXCLUDE REGEX "hdf5_result_test\\.cpp$")
endif()
add_executable(blocksim_tests ${BLOCKSIM_TEST_SOURCES})
target_link_libraries(blocksim_tests PRIVATE blocksim blocksim_blocks blocksim_design blocksim_ensemble GTest::gtest_main blocksim_warnings)
target_compile_definitions(blocksim_tests PRIVATE BLOCKSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(blocksim_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/examples)
# The SUNDIALS kernels test compares the engine's kernels (exported by libblocksim, declared in
# core/src) with SUNDIALS' own.
target_include_directories(blocksim_tests PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
# The Fcn block's expression compiler (blocks/src/fcn_program.hpp) against muParser.
target_include_directories(blocksim_tests PRIVATE ${PROJECT_SOURCE_DIR}/blocks/src)
target_link_libraries(blocksim_tests PRIVATE muparser::muparser)
target_link_libraries(blocksim_tests PRIVATE SUNDIALS::cvode SUNDIALS::nvecserial
                      SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense SUNDIALS::sunmatrixband
                      SUNDIALS::sunlinsolband)
# The HDF5 result test reads the files back with the C API (headers for that file only).
if(BLOCKSIM_WITH_HDF5)
  target_link_libraries(blocksim_tests PRIVATE ${BLOCKSIM_HDF5_LIBRARIES})
  list(TRANSFORM HDF5_C_INCLUDE_DIRS PREPEND "-isystem" OUTPUT_VARIABLE hdf5_include_options)
  set_source_files_properties(core/hdf5_result_test.cpp PROPERTIES
    COMPILE_OPTIONS "${hdf5_include_options}" COMPILE_DEFINITIONS "${HDF5_C_DEFINITIONS}")
endif()
# The headers nearly every test file includes (GoogleTest, the engine's API with Eigen and
# nlohmann-json), compiled once instead of in each of ~100 files: the bulk of CI's compile time.
target_precompile_headers(blocksim_tests PRIVATE <gtest/gtest.h> <cmath> <string> <vector>
                          <blocksim/simulator.hpp> <blocksim/diagram.hpp>
                          <blocksim/diagram_file.hpp> <blocksim/errors.hpp>)
if(BLOCKSIM_WITH_HDF5)  # compiled with HDF5's definitions, which the header was not
  set_source_files_properties(core/hdf5_result_test.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
endif()
include(GoogleTest)
# Every test has a time limit, so that a hang fails the suite instead of stalling CI.
gtest_discover_tests(blocksim_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)

# Test plugins for the plugin loader's success and error paths.
foreach(p good clash abi no_entry)
  add_library(test_${p}_plugin MODULE plugins/${p}_plugin.cpp)
  target_link_libraries(test_${p}_plugin PRIVATE blocksim blocksim_blocks)
  set_target_properties(test_${p}_plugin PROPERTIES CXX_VISIBILITY_PRESET hidden)
  add_dependencies(blocksim_tests test_${p}_plugin)
  string(TOUPPER ${p} P)
  target_compile_definitions(blocksim_tests PRIVATE TEST_${P}_PLUGIN="$<TARGET_FILE:test_${p}_plugin>")
endforeach()
