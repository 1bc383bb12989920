# cyclik::collision: FCL 0.7 on meshes read with assimp 5.2 (private), self collision with an
# allowed-collision matrix, worlds and scene files (JSON by nlohmann-json, private, header-only),
# distance queries, collision-free IK; MoveIt's PlanningScene YAML (yaml-cpp 0.7, private) and
# SRDF (read by cyclik::urdf).
cyclik_library(collision
  allowed_collision_matrix.cpp
  collision.cpp
  collision_free_ik.cpp
  collision_model.cpp
  collision_world.cpp
  mesh_loader.cpp
  moveit_scene.cpp
  robot_loader.cpp
  sphere_collision.cpp
  sphere_kernels.cpp
  sphere_model.cpp
)

# The sphere tier's SIMD kernels (sphere_kernels.cpp alone) are compiled for the instruction set
# CYCLIK_SPHERE_SIMD names: auto (the widest this machine runs: avx512, avx2, else sse2), avx512
# (8 doubles a vector), avx2 (4, with FMA), sse2 (2) or none (scalar). The rest of the library
# keeps the default flags. A binary built with avx2 or avx512 needs a CPU that has them.
set(CYCLIK_SPHERE_SIMD "auto" CACHE STRING "Sphere-tier SIMD: auto, avx512, avx2, sse2, none")
set_property(CACHE CYCLIK_SPHERE_SIMD PROPERTY STRINGS auto avx512 avx2 sse2 none)
set(_simd ${CYCLIK_SPHERE_SIMD})
if(_simd STREQUAL "auto")
  set(_simd none)
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND NOT CMAKE_CROSSCOMPILING)
    include(CheckCXXSourceRuns)
    check_cxx_source_runs("int main() { return __builtin_cpu_supports(\"avx512f\") ? 0 : 1; }"
                          CYCLIK_CPU_HAS_AVX512)
    check_cxx_source_runs("int main() { return __builtin_cpu_supports(\"avx2\") &&
                             __builtin_cpu_supports(\"fma\") ? 0 : 1; }" CYCLIK_CPU_HAS_AVX2)
    if(CYCLIK_CPU_HAS_AVX512)
      set(_simd avx512)
    elseif(CYCLIK_CPU_HAS_AVX2)
      set(_simd avx2)
    else()
      set(_simd sse2)
    endif()
  endif()
endif()
if(_simd STREQUAL "avx512")
  set(_simd_flags -mavx512f -mavx2 -mfma)
  set(_simd_lanes 8)
elseif(_simd STREQUAL "avx2")
  set(_simd_flags -mavx2 -mfma)
  set(_simd_lanes 4)
elseif(_simd STREQUAL "sse2")
  set(_simd_flags "")
  set(_simd_lanes 2)
elseif(_simd STREQUAL "none")
  set(_simd_flags "")
  set(_simd_lanes 1)
else()
  message(FATAL_ERROR "CYCLIK_SPHERE_SIMD must be auto, avx512, avx2, sse2 or none, not '${_simd}'")
endif()
message(STATUS "cyclik sphere tier: ${_simd} (${_simd_lanes} doubles a vector)")
set_source_files_properties(sphere_kernels.cpp PROPERTIES
  COMPILE_OPTIONS "${_simd_flags};-fno-math-errno"
  COMPILE_DEFINITIONS CYCLIK_SPHERE_LANES=${_simd_lanes})
# Its headers need only cyclik::kinematics (the geometry description, geometry.hpp); cyclik::urdf
# is private: loadCollisionModel() and scene mesh URIs (resolveResourceUri()) use it.
target_link_libraries(cyclik_collision
  PUBLIC cyclik::kinematics fcl
  PRIVATE cyclik::urdf assimp::assimp nlohmann_json::nlohmann_json yaml-cpp)
# src/yaml: the YAML reading shared with cyclik::planners (header-only, private).
target_include_directories(cyclik_collision PRIVATE ${PROJECT_SOURCE_DIR}/src/yaml)

# For demos/CMakeLists.txt: a demo program NAME.cpp on cyclik::collision and cyclik::urdf (which
# loads its robot), defined here, so only when the collision component is built.
function(cyclik_add_collision_demo name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE cyclik::collision cyclik::urdf cyclik_warnings)
endfunction()
