# libblocksim: the engine (core/) and the built-in block library (blocks/, added as objects by
# blocks/CMakeLists.txt) in one shared library, so that the CLI, the Python module and plugins
# all see one registry. The engine's include path is core/include only.
add_library(blocksim SHARED
  src/block.cpp
  src/errors.cpp
  src/suggest.cpp
  src/params.cpp
  src/registry.cpp
  src/diagram.cpp
  src/subsystem.cpp
  src/model.cpp
  src/cvode_integrator.cpp
  src/simulator.cpp
  src/run_state.cpp
  src/linearize.cpp
  src/linearize_sampled.cpp
  src/discretize.cpp
  src/trim.cpp
  src/trim_check.cpp
  src/model_eval.cpp
  src/model_fold.cpp
  src/output_log.cpp
  src/event_instant.cpp
  src/run_guards.cpp
  src/zeno_guard.cpp
  src/result.cpp
  src/expressions.cpp
  src/diagram_loader.cpp
  src/param_overrides.cpp
  src/json_reader.cpp
  src/sim_options.cpp
  src/diagram_saver.cpp
  src/describe.cpp
  src/plugin.cpp
  src/rebind.cpp
  src/jacobian_structure.cpp
  src/jacobian.cpp
  src/files.cpp
  src/parquet_writer.cpp
  src/result_files.cpp
  src/snapshot.cpp
)
add_library(blocksim::blocksim ALIAS blocksim)
target_include_directories(blocksim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(blocksim
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense
          SUNDIALS::sunmatrixband SUNDIALS::sunlinsolband
          SUNDIALS::sunmatrixsparse SUNDIALS::sunlinsolklu
          muparser::muparser ${CMAKE_DL_LIBS} blocksim_warnings)
set_target_properties(blocksim PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0)
# The bundled SUNDIALS is linked in statically and kept private: its symbols are not exported,
# so a process that also loads another SUNDIALS (a system one, another package's) keeps both
# apart.
if(BLOCKSIM_SUNDIALS STREQUAL "bundled")
  target_link_options(blocksim PRIVATE "LINKER:--exclude-libs,ALL")
endif()
if(BLOCKSIM_WITH_HDF5)
  target_sources(blocksim PRIVATE src/hdf5_writer.cpp)
  target_link_libraries(blocksim PRIVATE ${BLOCKSIM_HDF5_LIBRARIES})
  # HDF5's headers (as system headers: not under our warnings) and the version the files name,
  # for the one file that writes them.
  list(TRANSFORM HDF5_C_INCLUDE_DIRS PREPEND "-isystem" OUTPUT_VARIABLE hdf5_include_options)
  set_source_files_properties(src/hdf5_writer.cpp PROPERTIES
    COMPILE_OPTIONS "${hdf5_include_options}"
    COMPILE_DEFINITIONS "BLOCKSIM_VERSION=\"${PROJECT_VERSION}\";${HDF5_C_DEFINITIONS}")
else()
  target_sources(blocksim PRIVATE src/hdf5_absent.cpp)
endif()

include(GNUInstallDirs)
if(BLOCKSIM_WITH_CLI)
  add_executable(blocksim_cli cli/main.cpp cli/analysis_commands.cpp)
  set_target_properties(blocksim_cli PROPERTIES OUTPUT_NAME blocksim)
  target_link_libraries(blocksim_cli PRIVATE blocksim CLI11::CLI11 blocksim_warnings)
  target_compile_definitions(blocksim_cli PRIVATE BLOCKSIM_VERSION="${PROJECT_VERSION}")
  set_target_properties(blocksim_cli PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
endif()

# Installation: headers, library, CLI and the CMake package (not inside a Python wheel, where
# python/CMakeLists.txt installs the library next to the module instead).
if(NOT SKBUILD)
  include(GNUInstallDirs)
  include(CMakePackageConfigHelpers)
  install(TARGETS blocksim EXPORT blocksimTargets
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(TARGETS blocksim_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  set(config_dir ${CMAKE_INSTALL_LIBDIR}/cmake/blocksim)
  install(EXPORT blocksimTargets NAMESPACE blocksim:: DESTINATION ${config_dir})
  configure_package_config_file(cmake/blocksimConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/blocksimConfig.cmake INSTALL_DESTINATION ${config_dir})
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/blocksimConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/blocksimConfig.cmake
                ${CMAKE_CURRENT_BINARY_DIR}/blocksimConfigVersion.cmake
                cmake/blocksimPlugin.cmake
          DESTINATION ${config_dir})
endif()
