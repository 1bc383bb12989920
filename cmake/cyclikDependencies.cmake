# Finds the Debian 12 packages cyclik builds on and normalizes them to imported targets.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
if(NOT TARGET urdfdom::urdfdom_model)
  message(FATAL_ERROR "urdfdom was found but has no target urdfdom::urdfdom_model")
endif()

# cyclik::collision: FCL 0.7 (imported target `fcl`, no namespace) and assimp 5.2 (private).
option(CYCLIK_BUILD_COLLISION "Build the collision component (FCL, assimp)" ON)
if(CYCLIK_BUILD_COLLISION)
  find_package(fcl 0.7 REQUIRED)
  find_package(assimp REQUIRED)
  if(NOT TARGET fcl OR NOT TARGET assimp::assimp)
    message(FATAL_ERROR "FCL or assimp was found without its imported target (fcl, assimp::assimp)")
  endif()
endif()
