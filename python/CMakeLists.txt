# The Python package `uvtrack` (pybind11 from Debian; docs/python.md): the compiled _uvtrack and
# uvtrack/__init__.py, built into <build>/python/uvtrack/, importable with PYTHONPATH=<build>/python.
# The interpreter: Debian's python3, whose numpy and pytest `make deps` installs (a python3 first on
# PATH, e.g. pyenv's, usually has neither); -DPython_EXECUTABLE=... chooses another.
if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the uvtrack module")
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "uvtrack: pybind11 not found, no Python module (`make deps` installs pybind11-dev)")
  if(UVTRACK_BUILD_TESTS)
    # The test suite expects the module: say what is missing instead of skipping it silently.
    add_test(NAME python.bindings
      COMMAND sh -c "echo 'pybind11 was not found when configuring: run make deps (pybind11-dev python3-numpy python3-pytest) and configure again'; exit 1")
  endif()
  return()
endif()

# NO_EXTRAS: no link-time optimization (its serial-LTRANS note would be a build warning) and no strip.
pybind11_add_module(uvtrack_python NO_EXTRAS uvtrack_module.cpp)
set_target_properties(uvtrack_python PROPERTIES
  OUTPUT_NAME _uvtrack
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/uvtrack)
# The package's pure-Python part beside the compiled module (configure_file: copied again
# whenever it changes, as CMake re-configures on a change of its input).
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/uvtrack/__init__.py ${CMAKE_BINARY_DIR}/python/uvtrack/__init__.py COPYONLY)
target_link_libraries(uvtrack_python PRIVATE uvtrack uvtrack_warnings)
target_compile_definitions(uvtrack_python PRIVATE UVTRACK_VERSION="${PROJECT_VERSION}")

if(UVTRACK_BUILD_TESTS)
  add_test(NAME python.bindings
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python.bindings PROPERTIES ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python")
endif()
