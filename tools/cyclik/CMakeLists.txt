# The `cyclik` command-line tool (build/bin/cyclik): subcommands ik, check, plan and view, each a file,
# on one argument parser (args.hpp, also built as a library for its tests in tests/tools).
if(NOT TARGET cyclik::planners)
  message(STATUS "cyclik: the planners component is not built, nor is the cyclik tool")
  return()
endif()

add_library(cyclik_tool_args STATIC args.cpp)
target_include_directories(cyclik_tool_args PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cyclik_tool_args PRIVATE cyclik::kinematics cyclik_warnings)

# The runner of `cyclik batch` (threads; MPI ranks under mpirun), a library of its own so that
# the tests run it on a toy kind of job (tests/batch). CYCLIK_WITH_MPI: AUTO builds the MPI
# runner when MPI (libopenmpi-dev) is found, except in sanitizer builds (Open MPI's leaks at exit
# would fail LeakSanitizer; the tool then runs on threads only); ON requires MPI; OFF never.
set(CYCLIK_WITH_MPI AUTO CACHE STRING "The MPI runner of cyclik batch: AUTO, ON or OFF")
set_property(CACHE CYCLIK_WITH_MPI PROPERTY STRINGS AUTO ON OFF)
set(_cyclik_mpi OFF)
if(CYCLIK_WITH_MPI STREQUAL "ON")
  find_package(MPI REQUIRED COMPONENTS CXX)
  set(_cyclik_mpi ON)
elseif(CYCLIK_WITH_MPI STREQUAL "AUTO")
  if(CMAKE_CXX_FLAGS MATCHES "-fsanitize")
    message(STATUS "cyclik: cyclik batch without MPI in a sanitizer build (${CMAKE_CXX_FLAGS})")
  else()
    find_package(MPI COMPONENTS CXX)
    set(_cyclik_mpi ${MPI_CXX_FOUND})
    if(NOT MPI_CXX_FOUND)
      message(STATUS "cyclik: MPI (libopenmpi-dev) not found: cyclik batch runs on threads only")
    endif()
  endif()
endif()
set(CYCLIK_BATCH_MPI ${_cyclik_mpi} CACHE INTERNAL "cyclik batch has its MPI runner")
if(_cyclik_mpi)
  add_library(cyclik_tool_batch STATIC batch.cpp batch_mpi.cpp)
  target_link_libraries(cyclik_tool_batch PRIVATE MPI::MPI_CXX)
else()
  add_library(cyclik_tool_batch STATIC batch.cpp batch_no_mpi.cpp)
endif()
target_link_libraries(cyclik_tool_batch PUBLIC cyclik_tool_args cyclik::batch
  PRIVATE cyclik_warnings)

add_executable(cyclik_tool main.cpp command.cpp ik.cpp check.cpp plan.cpp view.cpp
  batch_kinds.cpp batch_reach.cpp batch_plan.cpp)
target_link_libraries(cyclik_tool PRIVATE cyclik_tool_args cyclik_tool_batch cyclik::planners
  cyclik_viewer cyclik_warnings)
set_target_properties(cyclik_tool PROPERTIES OUTPUT_NAME cyclik
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS cyclik_tool RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
