# The `cyclik` command-line tool (build/bin/cyclik): subcommands ik, check, plan and view, each a file,
# on one argument parser (args.hpp, also built as a library for its tests in tests/tools).
if(NOT TARGET cyclik::planners)
  message(STATUS "cyclik: the planners component is not built, nor is the cyclik tool")
  return()
endif()

add_library(cyclik_tool_args STATIC args.cpp)
target_include_directories(cyclik_tool_args PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cyclik_tool_args PRIVATE cyclik::kinematics cyclik_warnings)

add_executable(cyclik_tool main.cpp command.cpp ik.cpp check.cpp plan.cpp view.cpp)
target_link_libraries(cyclik_tool PRIVATE cyclik_tool_args cyclik::planners cyclik::batch
  cyclik_viewer cyclik_warnings)
set_target_properties(cyclik_tool PROPERTIES OUTPUT_NAME cyclik
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin
  INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS cyclik_tool RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# `cyclik batch reach` (batch_reach.cpp: reachJobFromArgs) belongs in cyclik_tool beside the
# runner batch.cpp that calls it; compiled here on its own until the two meet.
if(TARGET cyclik::batch AND NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/batch.cpp)
  add_library(cyclik_tool_batch_reach OBJECT batch_reach.cpp)
  target_link_libraries(cyclik_tool_batch_reach PRIVATE cyclik_tool_args cyclik::batch
    cyclik_warnings)
endif()
