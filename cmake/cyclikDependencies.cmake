# Finds the Debian 12 packages cyclik builds on and normalizes them to imported targets.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
if(NOT TARGET urdfdom::urdfdom_model)
  message(FATAL_ERROR "urdfdom was found but has no target urdfdom::urdfdom_model")
endif()
