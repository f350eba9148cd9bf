cmake_minimum_required(VERSION 3.20)
project(uvtrack VERSION 0.1.0 LANGUAGES CXX)

option(UVTRACK_BUILD_TESTS "Build the test suite" ON)
option(UVTRACK_BUILD_EXAMPLES "Build the examples" ON)
option(UVTRACK_BUILD_BENCHMARKS "Build the Google Benchmark targets" OFF)
option(UVTRACK_WITH_PYTHON "Build the Python module when pybind11 is found (docs/python.md)" ON)
option(UVTRACK_WITH_MPI "Distribute campaigns over MPI processes when an MPI library is found (docs/campaigns.md)" ON)
option(UVTRACK_BUILD_FUZZERS "Build the libFuzzer harnesses in fuzz/ (clang only, docs/fuzzing.md)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
# The reference QP solvers of optim/ (qp_baselines.hpp): NLopt's SLSQP and Ipopt, both private to
# the library; cmake/uvtrackConfig.cmake.in finds them again for the static library's users.
find_package(NLopt REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(UVTRACK_IPOPT REQUIRED IMPORTED_TARGET ipopt)
# Campaign results (campaign/, docs/campaigns.md): Debian's libsqlite3, the C API, private.
find_package(SQLite3 REQUIRED)
# Distributed campaigns (`mpirun -np N uvtrack campaign`): Open MPI from Debian, its C API through
# CMake's MPI_CXX target, used by the command-line tool only (apps/uvtrack/mpi_campaign.cpp); the
# library stays free of MPI.
set(UVTRACK_MPI OFF)
if(UVTRACK_WITH_MPI)
  set(MPI_CXX_SKIP_MPICXX TRUE)  # the C API only, not the deprecated C++ bindings
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    set(UVTRACK_MPI ON)
  else()
    message(STATUS "uvtrack: no MPI library found (libopenmpi-dev): `uvtrack campaign` runs on one machine only")
  endif()
endif()

# Warnings travel through an INTERFACE target, not global flags.
add_library(uvtrack_warnings INTERFACE)
target_compile_options(uvtrack_warnings INTERFACE -Wall -Wextra -Wpedantic
  $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)

file(GLOB_RECURSE UVTRACK_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
add_library(uvtrack ${UVTRACK_SOURCES})
add_library(uvtrack::uvtrack ALIAS uvtrack)
target_compile_features(uvtrack PUBLIC cxx_std_20)
set_target_properties(uvtrack PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME uvtrack)
target_include_directories(uvtrack
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(uvtrack PUBLIC Eigen3::Eigen
  PRIVATE yaml-cpp NLopt::nlopt PkgConfig::UVTRACK_IPOPT SQLite::SQLite3 $<BUILD_INTERFACE:uvtrack_warnings>)
# Where the shipped vehicle and scenario files live (build tree); the installed
# location is used as a fallback when the build tree is gone.
target_compile_definitions(uvtrack PRIVATE
  UVTRACK_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}"
  UVTRACK_INSTALL_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/uvtrack")
# The version a campaign database records (campaign.uvtrack_version).
set_source_files_properties(${PROJECT_SOURCE_DIR}/src/campaign/execute.cpp PROPERTIES
  COMPILE_DEFINITIONS UVTRACK_VERSION="${PROJECT_VERSION}")

add_subdirectory(apps/uvtrack)

if(UVTRACK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(UVTRACK_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(UVTRACK_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(UVTRACK_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
if(UVTRACK_WITH_PYTHON)
  add_subdirectory(python)
endif()

# ---- install and exported package ----
install(TARGETS uvtrack EXPORT uvtrackTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/uvtrack DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY vehicles scenarios campaigns DESTINATION ${CMAKE_INSTALL_DATADIR}/uvtrack)
install(EXPORT uvtrackTargets NAMESPACE uvtrack:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/uvtrack)
configure_package_config_file(cmake/uvtrackConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/uvtrackConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/uvtrack)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/uvtrackConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/uvtrackConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/uvtrackConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/uvtrack)
