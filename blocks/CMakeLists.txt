# The built-in block library, compiled into libblocksim (see core/CMakeLists.txt).
target_sources(blocksim PRIVATE
  src/builtin.cpp
  src/subsystem.cpp
  src/constant.cpp
  src/step.cpp
  src/gain.cpp
  src/sum.cpp
  src/integrator.cpp
  src/hit_crossing.cpp
)
