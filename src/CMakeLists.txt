# The library cyclik_NAME (shared or static by BUILD_SHARED_LIBS) as cyclik::NAME: versioned,
# exported, installed, and finding the cyclik libraries it links beside itself (RUNPATH $ORIGIN),
# so a program linking one of them needs no LD_LIBRARY_PATH. Warnings only while building it.
function(cyclik_library name)
  set(target cyclik_${name})
  add_library(${target} ${ARGN})
  target_link_libraries(${target} PRIVATE $<BUILD_INTERFACE:cyclik_warnings>)
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME ${target}
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
    INSTALL_RPATH "$ORIGIN")
  add_library(cyclik::${name} ALIAS ${target})
  install(TARGETS ${target} EXPORT cyclikTargets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

# cyclik::kinematics: model, joints, FK, Jacobian, the paper's IK methods. Eigen only.
cyclik_library(kinematics
  kinematics/error.cpp
  kinematics/format.cpp
  kinematics/geometry.cpp
  kinematics/joint.cpp
  kinematics/kinematic_model.cpp
  kinematics/kinematics.cpp
  kinematics/random.cpp
  kinematics/ik_target.cpp
  kinematics/ik_methods.cpp
  kinematics/ik.cpp
)
target_compile_features(cyclik_kinematics PUBLIC cxx_std_17)
target_include_directories(cyclik_kinematics PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(cyclik_kinematics PUBLIC Eigen3::Eigen)

# cyclik::urdf: URDF -> KinematicModel, SRDF -> planning groups. urdfdom and TinyXML (read
# directly too) stay private.
cyclik_library(urdf urdf/urdf_loader.cpp urdf/urdf_collision.cpp urdf/xml_depth.cpp urdf/srdf.cpp)
target_link_libraries(cyclik_urdf PUBLIC cyclik_kinematics
  PRIVATE urdfdom::urdfdom_model tinyxml::tinyxml)

# cyclik::collision: FCL on assimp-loaded meshes (its own CMakeLists.txt).
if(CYCLIK_BUILD_COLLISION)
  add_subdirectory(collision)
endif()

# cyclik::cyclik: everything that was built.
add_library(cyclik_cyclik INTERFACE)
target_link_libraries(cyclik_cyclik INTERFACE cyclik_kinematics cyclik_urdf
  $<$<BOOL:${CYCLIK_BUILD_COLLISION}>:cyclik::collision>
  $<$<BOOL:${CYCLIK_BUILD_PLANNERS}>:cyclik::planners>
  $<$<BOOL:${CYCLIK_BUILD_PLANNERS}>:cyclik::batch>)
set_target_properties(cyclik_cyclik PROPERTIES EXPORT_NAME cyclik)
add_library(cyclik::cyclik ALIAS cyclik_cyclik)

install(TARGETS cyclik_cyclik EXPORT cyclikTargets)
