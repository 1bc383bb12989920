# The Python module `cyclik` (pybind11, NumPy): the package python/cyclik (__init__.py, the
# stub __init__.pyi) around the extension cyclik._core. Built by default when pybind11, the
# Python headers and NumPy are found (Debian: pybind11-dev, python3-dev, python3-numpy). In the
# build tree: PYTHONPATH=build/python python3 -c "import cyclik". `cmake --install` puts it into
# CYCLIK_PYTHON_INSTALL_DIR under the prefix, a directory on Debian's Python path.
option(CYCLIK_BUILD_PYTHON "Build the Python module when pybind11, NumPy and Python are found" ON)
if(NOT CYCLIK_BUILD_PYTHON)
  return()
endif()

set(_cyclik_python_skip "")
if(NOT BUILD_SHARED_LIBS AND NOT CMAKE_POSITION_INDEPENDENT_CODE)
  set(_cyclik_python_skip "static libraries without -DCMAKE_POSITION_INDEPENDENT_CODE=ON")
elseif(CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  # A sanitized module cannot load into an interpreter that was not (the runtime must come first).
  set(_cyclik_python_skip "a sanitizer build (${CMAKE_CXX_FLAGS})")
endif()
if(NOT _cyclik_python_skip)
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.6 CONFIG QUIET)
  if(NOT Python3_Development.Module_FOUND OR NOT pybind11_FOUND)
    set(_cyclik_python_skip "pybind11 (pybind11-dev) or the Python headers (python3-dev) not found")
  else()
    execute_process(COMMAND ${Python3_EXECUTABLE} -c "import numpy"
      RESULT_VARIABLE _numpy_missing OUTPUT_QUIET ERROR_QUIET)
    if(_numpy_missing)
      set(_cyclik_python_skip "NumPy not found for ${Python3_EXECUTABLE} (python3-numpy)")
    endif()
  endif()
endif()
if(_cyclik_python_skip)
  message(STATUS "cyclik: the Python module is not built: ${_cyclik_python_skip}")
  return()
endif()

# Split in a few files so that a change recompiles little (pybind11 compiles slowly).
pybind11_add_module(cyclik_python MODULE NO_EXTRAS
  src/module.cpp src/kinematics.cpp src/collision.cpp src/planners.cpp src/viewer.cpp
  src/batch.cpp src/robot.cpp)
target_link_libraries(cyclik_python PRIVATE cyclik::planners cyclik::batch cyclik_viewer
  cyclik_warnings)
set(CYCLIK_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/cyclik)
set_target_properties(cyclik_python PROPERTIES OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${CYCLIK_PYTHON_PACKAGE_DIR}
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
set(_cyclik_python_files cyclik/__init__.py cyclik/__init__.pyi cyclik/py.typed)
foreach(file IN LISTS _cyclik_python_files)
  add_custom_command(TARGET cyclik_python POST_BUILD
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/${file}
      ${PROJECT_BINARY_DIR}/python/${file})
endforeach()

# Installed into the prefix's Python path (Debian: lib/python3.X/dist-packages, on sys.path for
# /usr/local), finding the cyclik libraries through its RUNPATH.
execute_process(COMMAND ${Python3_EXECUTABLE} -c
  "import sys; print('dist-packages' if any(p.endswith('dist-packages') for p in sys.path) else 'site-packages')"
  OUTPUT_VARIABLE _site OUTPUT_STRIP_TRAILING_WHITESPACE)
set(CYCLIK_PYTHON_INSTALL_DIR
  "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/${_site}"
  CACHE STRING "Where cmake --install puts the Python package cyclik, under the prefix")
file(RELATIVE_PATH _libdir_from_module
  ${CMAKE_INSTALL_PREFIX}/${CYCLIK_PYTHON_INSTALL_DIR}/cyclik ${CMAKE_INSTALL_FULL_LIBDIR})
set_target_properties(cyclik_python PROPERTIES INSTALL_RPATH "$ORIGIN/${_libdir_from_module}")
install(TARGETS cyclik_python LIBRARY DESTINATION ${CYCLIK_PYTHON_INSTALL_DIR}/cyclik)
install(FILES ${_cyclik_python_files} DESTINATION ${CYCLIK_PYTHON_INSTALL_DIR}/cyclik)

if(CYCLIK_BUILD_TESTS)
  # The pytest suite with Debian's interpreter on the build tree's package.
  add_test(NAME cyclik_python_pytest
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set(_cyclik_pytest_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;CYCLIK_SOURCE_DIR=${PROJECT_SOURCE_DIR};CYCLIK_VIEWER_PAGE=$<BOOL:${CYCLIK_VIEWER_PAGE}>")
  if(CYCLIK_BUILD_TOOLS)  # the tool's answers against Python's (test_robot.py)
    list(APPEND _cyclik_pytest_env "CYCLIK_TOOL=$<TARGET_FILE:cyclik_tool>")
  endif()
  set_tests_properties(cyclik_python_pytest PROPERTIES TIMEOUT 120
    ENVIRONMENT "${_cyclik_pytest_env}")
endif()
