# libblocksim: the engine (core/) and the built-in block library (blocks/) in one shared library,
# so that the CLI, the Python module and plugins all see one registry.
add_library(blocksim SHARED
  src/block.cpp
  src/errors.cpp
  src/suggest.cpp
  src/params.cpp
  src/registry.cpp
  src/diagram.cpp
  src/model.cpp
  src/cvode_integrator.cpp
  src/simulator.cpp
  src/result.cpp
  src/expressions.cpp
  src/diagram_loader.cpp
  src/diagram_saver.cpp
  src/describe.cpp
)
add_library(blocksim::blocksim ALIAS blocksim)
target_include_directories(blocksim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/blocks/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(blocksim
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense
          muparser::muparser blocksim_warnings)
set_target_properties(blocksim PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0)

add_executable(blocksim_cli cli/main.cpp)
set_target_properties(blocksim_cli PROPERTIES OUTPUT_NAME blocksim)
target_link_libraries(blocksim_cli PRIVATE blocksim CLI11::CLI11 blocksim_warnings)
