# Finds the Debian 12 packages cyclik builds on and normalizes them to imported targets.
include(cyclikImportedTargets)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
if(NOT TARGET urdfdom::urdfdom_model)
  message(FATAL_ERROR "urdfdom was found but has no target urdfdom::urdfdom_model")
endif()
cyclik_import_tinyxml()

# cyclik::collision: FCL 0.7 (imported target `fcl`, no namespace), assimp 5.2 and nlohmann-json
# 3.11 (both private; nlohmann-json reads and writes scene files, header-only).
# FCL below 0.8 only: src/collision derives from fcl::CollisionObject and sets its protected
# members (cgeom, cgeom_const, t, aabb, user_data: internal.hpp's FclObject) and works around
# FCL 0.7's distance results (collision.cpp); a newer FCL is to be checked against both first.
option(CYCLIK_BUILD_COLLISION "Build the collision component (FCL, assimp, nlohmann-json)" ON)
set(CYCLIK_FCL_VERSIONS 0.7...<0.8)
if(CYCLIK_BUILD_COLLISION)
  find_package(fcl ${CYCLIK_FCL_VERSIONS} QUIET)
  if(NOT fcl_FOUND)
    list(REMOVE_DUPLICATES fcl_CONSIDERED_VERSIONS)
    message(FATAL_ERROR "cyclik::collision needs FCL ${CYCLIK_FCL_VERSIONS} (libfcl-dev); "
      "versions found: '${fcl_CONSIDERED_VERSIONS}'. It relies on FCL 0.7's internals (protected "
      "members of fcl::CollisionObject, distance workarounds): see cmake/cyclikDependencies.cmake.")
  endif()
  find_package(assimp REQUIRED)
  find_package(nlohmann_json 3.11 REQUIRED)
  # MoveIt's files (moveit_scene.hpp): yaml-cpp 0.7 (target yaml-cpp, private, also used by
  # cyclik::planners for MotionPlanRequest); the SRDF is read by cyclik::urdf (TinyXML 2.6).
  find_package(yaml-cpp 0.7 REQUIRED)
  if(NOT TARGET fcl OR NOT TARGET assimp::assimp OR NOT TARGET nlohmann_json::nlohmann_json
     OR NOT TARGET yaml-cpp)
    message(FATAL_ERROR "FCL, assimp, nlohmann-json or yaml-cpp was found without its "
      "imported target (fcl, assimp::assimp, nlohmann_json::nlohmann_json, yaml-cpp)")
  endif()
endif()

# cyclik::planners: OMPL 1.5.2 as ompl::ompl (cmake/cyclikImportedTargets.cmake).
option(CYCLIK_BUILD_PLANNERS "Build the planners component (OMPL; needs CYCLIK_BUILD_COLLISION)" ON)
if(CYCLIK_BUILD_PLANNERS)
  if(NOT CYCLIK_BUILD_COLLISION)
    message(FATAL_ERROR "CYCLIK_BUILD_PLANNERS needs CYCLIK_BUILD_COLLISION=ON")
  endif()
  find_package(ompl REQUIRED)
  find_package(Threads REQUIRED)
  cyclik_import_ompl()
  # cyclik::batch (built with the planners): zlib's CRC-32 for the chunk files, private.
  find_package(ZLIB REQUIRED)
endif()

if(CYCLIK_IMPORT_ERROR)
  message(FATAL_ERROR "${CYCLIK_IMPORT_ERROR}")
endif()
