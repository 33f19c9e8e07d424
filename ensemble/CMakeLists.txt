# blocksim_ensemble: parameter sweeps and Monte Carlo over one diagram (case generation with a
# specified random generator, a thread pool running the cases, per-case metrics and traces). An
# application on the engine and the design tools (step metrics); the engine does not know it.
# Linked by the CLI (ensemble/cli: the sweep command) and the Python module; installed with the
# CMake package as blocksim::ensemble. Static, like blocksim::design.
file(GLOB BLOCKSIM_ENSEMBLE_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_library(blocksim_ensemble STATIC ${BLOCKSIM_ENSEMBLE_SOURCES})
add_library(blocksim::ensemble ALIAS blocksim_ensemble)
set_target_properties(blocksim_ensemble PROPERTIES EXPORT_NAME ensemble)
target_include_directories(blocksim_ensemble PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
find_package(Threads REQUIRED)
target_link_libraries(blocksim_ensemble PUBLIC blocksim blocksim_design Threads::Threads
                      PRIVATE $<BUILD_INTERFACE:blocksim_warnings>)
# The portable generator and quantiles must give the same bits on every platform: no fused
# multiply-add contraction.
target_compile_options(blocksim_ensemble PRIVATE -ffp-contract=off)

# The CLI's sweep command, linked into the blocksim executable (core/cli/main.cpp calls
# add_sweep_command()). It shares the design commands' option flags (design/cli/table_flags.hpp)
# and the CLI's exit codes and Ctrl-C handling (core/cli/cli_common.hpp).
if(BLOCKSIM_WITH_CLI)
  add_library(blocksim_ensemble_cli OBJECT cli/sweep_command.cpp)
  target_include_directories(blocksim_ensemble_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cli
                             PRIVATE ${PROJECT_SOURCE_DIR}/core/cli)
  target_link_libraries(blocksim_ensemble_cli PUBLIC blocksim_ensemble blocksim_design_cli
                        CLI11::CLI11 PRIVATE blocksim_warnings)
  target_link_libraries(blocksim_cli PRIVATE blocksim_ensemble_cli)
endif()

if(NOT SKBUILD)
  include(GNUInstallDirs)
  install(TARGETS blocksim_ensemble EXPORT blocksimTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()
