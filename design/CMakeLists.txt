# blocksim_design: the control-design tools (step metrics, second-order identification, SMC
# designs, deovershoot), an application on top of the engine. It uses the engine's and the block
# library's headers; the engine does not know it. Linked by the CLI (design/cli: the stepinfo,
# identify and deovershoot commands) and the Python module; installed with the CMake package as
# blocksim::design. Static (position-independent): it adds no shared library to load next to
# libblocksim, and its users share libblocksim's one registry.
add_library(blocksim_design STATIC
  src/step_metrics.cpp
  src/second_order.cpp
  src/smc_design.cpp
  src/deovershoot.cpp
  src/options.cpp)
add_library(blocksim::design ALIAS blocksim_design)
set_target_properties(blocksim_design PROPERTIES EXPORT_NAME design)
target_include_directories(blocksim_design PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(blocksim_design PUBLIC blocksim blocksim_blocks PRIVATE $<BUILD_INTERFACE:blocksim_warnings>)

# The CLI's design commands, linked into the blocksim executable (core/cli/main.cpp calls
# add_design_commands()).
if(BLOCKSIM_WITH_CLI)
  add_library(blocksim_design_cli OBJECT cli/design_commands.cpp)
  target_include_directories(blocksim_design_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cli)
  target_link_libraries(blocksim_design_cli PUBLIC blocksim_design CLI11::CLI11
                        PRIVATE blocksim_warnings)
  target_link_libraries(blocksim_cli PRIVATE blocksim_design_cli)
endif()

if(NOT SKBUILD)
  include(GNUInstallDirs)
  install(TARGETS blocksim_design EXPORT blocksimTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()
