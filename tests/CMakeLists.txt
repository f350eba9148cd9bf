find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB_RECURSE UVTRACK_TEST_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/unit/*_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/conformance/*_test.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/integration/*_test.cpp)
file(GLOB UVTRACK_TEST_UTIL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_utilities/*.cpp)
# The fuzz harnesses' entry functions (fuzz/fuzz_entries.cpp): unit/fuzz_regression_test.cpp
# replays tests/fuzz_regressions/<harness>/ through them.
add_executable(uvtrack_tests ${UVTRACK_TEST_SOURCES} ${UVTRACK_TEST_UTIL_SOURCES}
  ${PROJECT_SOURCE_DIR}/fuzz/fuzz_entries.cpp)
target_include_directories(uvtrack_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src
  ${PROJECT_SOURCE_DIR}/fuzz)
# SQLite: the campaign tests read the databases they check directly (C API).
target_link_libraries(uvtrack_tests PRIVATE uvtrack::uvtrack GTest::gtest GTest::gtest_main SQLite::SQLite3 uvtrack_warnings)
target_compile_definitions(uvtrack_tests PRIVATE
  UVTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  UVTRACK_CLI="$<TARGET_FILE:uvtrack_cli>")
add_dependencies(uvtrack_tests uvtrack_cli)
# Time limit per gtest test (s). `make test-sanitize` raises it: ASan + UBSan slow the long studies
# several-fold (StudyJhu: 59 s in Release, over 300 s under the sanitizers).
set(UVTRACK_TEST_TIMEOUT 300 CACHE STRING "ctest time limit of each gtest test, s")
gtest_discover_tests(uvtrack_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${UVTRACK_TEST_TIMEOUT})

# The exported package: install into a temporary prefix and build a find_package(uvtrack) consumer.
# The consumer is compiled and linked with this build's compiler and flags: a library built with
# sanitizers (make test-sanitize) needs its consumer linked with the same -fsanitize options.
add_test(NAME package.find_package_consumer
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/run_consumer.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
    ${CMAKE_CXX_COMPILER} "${CMAKE_CXX_FLAGS}" "${CMAKE_EXE_LINKER_FLAGS}")
set_tests_properties(package.find_package_consumer PROPERTIES TIMEOUT 400)

# Every registry refuses at compile time a type in its variant without a Registration. For each,
# `reject` compiles the registry's .cpp with a probe macro that adds such a type and must fail
# with the registry's static_assert message; `clean` compiles the same file without it, so the
# first test cannot pass through an unrelated compile error.
get_target_property(UVTRACK_EIGEN_INCLUDE Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
function(uvtrack_registry_compile_fail source probe_macro clean_name)
  set(check ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only -I${PROJECT_SOURCE_DIR}/include
    -I${PROJECT_SOURCE_DIR}/src -I${UVTRACK_EIGEN_INCLUDE} ${PROJECT_SOURCE_DIR}/${source})
  add_test(NAME compile_fail.${clean_name} COMMAND ${check})
  set_tests_properties(compile_fail.${clean_name} PROPERTIES TIMEOUT 120)
  # The remaining arguments: pairs of test name and expected message.
  set(rest ${ARGN})
  while(rest)
    list(POP_FRONT rest name message)
    add_test(NAME compile_fail.${name} COMMAND ${check} -D${probe_macro})
    set_tests_properties(compile_fail.${name} PROPERTIES PASS_REGULAR_EXPRESSION "${message}" TIMEOUT 120)
  endwhile()
endfunction()
uvtrack_registry_compile_fail(src/control/registry.cpp UVTRACK_REGISTRY_COMPILE_FAIL_PROBE
  registry_compiles_without_probe
  registry_rejects_unregistered_controller "ControllerSpec alternative is not registered")
uvtrack_registry_compile_fail(src/actuation/registry.cpp UVTRACK_ACTUATION_REGISTRY_COMPILE_FAIL_PROBE
  actuation_registry_compiles_without_probe
  registry_rejects_unregistered_actuation "ActuationSpec alternative is not registered")
uvtrack_registry_compile_fail(src/reference/registry.cpp UVTRACK_TRAJECTORY_REGISTRY_COMPILE_FAIL_PROBE
  trajectory_registry_compiles_without_probe
  registry_rejects_unregistered_trajectory "TrajectorySpec alternative is not registered")
uvtrack_registry_compile_fail(src/environment/registry.cpp UVTRACK_ENVIRONMENT_REGISTRY_COMPILE_FAIL_PROBE
  environment_registry_compiles_without_probe
  registry_rejects_unregistered_current "CurrentSpec alternative is not registered"
  registry_rejects_unregistered_disturbance "DisturbanceSpec alternative is not registered")
uvtrack_registry_compile_fail(src/estimation/registry.cpp UVTRACK_OBSERVER_REGISTRY_COMPILE_FAIL_PROBE
  observer_registry_compiles_without_probe
  registry_rejects_unregistered_observer "ObserverSpec alternative is not registered")

# report.html of reproduce, compare and campaign rendered in headless Chromium (docs/reports.md):
# figures inlined, verdict classes, no network request, no console message. Screenshots are kept
# in build/tests/html_reports/screenshots/. Fails (does not skip) without Chromium: `make deps`.
add_test(NAME browser.html_reports
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/browser/html_reports.sh $<TARGET_FILE:uvtrack_cli> ${PROJECT_SOURCE_DIR}
    ${CMAKE_CURRENT_BINARY_DIR}/html_reports)
set_tests_properties(browser.html_reports PROPERTIES TIMEOUT 300)

# A distributed campaign under a real Open MPI job (docs/campaigns.md "Distributed campaigns"):
# `mpiexec -n 2 --oversubscribe` gives the single-process rows, reports a bad file once, and resumes
# after its ranks are killed with SIGKILL; SIGTERM to one worker rank interrupts the whole campaign.
# Registered when the CLI is built with MPI.
if(UVTRACK_MPI)
  add_test(NAME mpi.campaign
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/campaign_mpi.sh $<TARGET_FILE:uvtrack_cli> ${PROJECT_SOURCE_DIR}
      ${CMAKE_CURRENT_BINARY_DIR}/mpi_campaign ${MPIEXEC_EXECUTABLE})
  set_tests_properties(mpi.campaign PROPERTIES TIMEOUT 300)
endif()
