# The built-in block library: one header (include/blocksim/blocks/) and one source (src/) per
# block, compiled as objects into libblocksim (one shared library, so that the CLI, the Python
# module and plugins all see one registry). The engine (core/) does not see these headers: its
# include path is core/include only, so an engine file that names a block does not compile.
file(GLOB BLOCKSIM_BLOCK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(blocksim_blocks_objects OBJECT ${BLOCKSIM_BLOCK_SOURCES})
target_include_directories(blocksim_blocks_objects PRIVATE
  ${CMAKE_CURRENT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/core/include)
target_link_libraries(blocksim_blocks_objects PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json
                      muparser::muparser blocksim_warnings)  # muparser: the Fcn block
target_sources(blocksim PRIVATE $<TARGET_OBJECTS:blocksim_blocks_objects>)

# blocksim::blocks: the block classes' headers, for code that uses a built-in block as a C++ type
# (tests, the design tools, custom programs); the blocks themselves live in libblocksim.
add_library(blocksim_blocks INTERFACE)
add_library(blocksim::blocks ALIAS blocksim_blocks)
set_target_properties(blocksim_blocks PROPERTIES EXPORT_NAME blocks)
target_include_directories(blocksim_blocks INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(blocksim_blocks INTERFACE blocksim)
if(NOT SKBUILD)
  install(TARGETS blocksim_blocks EXPORT blocksimTargets)
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()
