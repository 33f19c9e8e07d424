# blocksim._core: the pybind11 module (one bind_*.cpp per area) over the same libblocksim the
# CLI uses. Built by scikit-build-core (`pip install .`, see pyproject.toml).
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 3 CONFIG REQUIRED)

pybind11_add_module(_core
  src/module.cpp
  src/json_convert.cpp
  src/bind_errors.cpp
  src/bind_result.cpp
  src/bind_snapshot.cpp
  src/bind_block.cpp
  src/bind_diagram.cpp
  src/bind_design.cpp
  src/bind_registry.cpp
  src/bind_ensemble.cpp
  src/bind_analysis.cpp)
target_link_libraries(_core PRIVATE blocksim blocksim_design blocksim_ensemble blocksim_warnings)
# pybind11's own headers trip -Wshadow; keep our warnings on our code only.
target_compile_options(_core PRIVATE -Wno-shadow)
set_target_properties(_core PROPERTIES INSTALL_RPATH "$ORIGIN")
install(TARGETS _core LIBRARY DESTINATION blocksim)
# One file: a wheel holds no symlinks, so libblocksim.so, .so.0 and .so.0.1.0 would be three
# copies. The soname stays libblocksim.so.0, the one plugins built elsewhere link against.
set_target_properties(blocksim PROPERTIES VERSION 0)
install(TARGETS blocksim LIBRARY DESTINATION blocksim NAMELINK_SKIP)
# The command line, next to the library (blocksim/bin/blocksim), run by the `blocksim` console
# script of the wheel (blocksim/_cli.py). Without CLI11 at build time there is none.
if(TARGET blocksim_cli)
  set_target_properties(blocksim_cli PROPERTIES INSTALL_RPATH "$ORIGIN/..")
  install(TARGETS blocksim_cli RUNTIME DESTINATION blocksim/bin)
endif()
# The diagrams the paper reproduction runs (python -m blocksim.paper), as package data laid out
# like the source tree's diagrams/ (paper/ with its subsystems, and the non-paper loop of the
# generalisation), so the job runs from an installed package.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/diagrams/paper/ DESTINATION blocksim/diagrams/paper)
install(FILES ${PROJECT_SOURCE_DIR}/diagrams/mass_spring_damper_pid.json
        DESTINATION blocksim/diagrams)
