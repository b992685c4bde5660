include(GoogleTest)
# Tests read reference data that is not part of the project (wheel and rail
# profiles, the El Centro record): QUAKERAIL_REFERENCE_DATA, by default the
# data directory beside the project root. The program itself never reads it.
get_filename_component(default_reference_data "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)
set(QUAKERAIL_REFERENCE_DATA "${default_reference_data}" CACHE PATH "Reference data the tests read")
set(QUAKERAIL_TEST_DEFINITIONS
  QUAKERAIL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  QUAKERAIL_SHARED_DATA="${QUAKERAIL_REFERENCE_DATA}"
  QUAKERAIL_BINARY="$<TARGET_FILE:quakerail>")

# Every test may record rows of docs/validation.md (support/validation_record.hpp)
# into one directory per ctest run: cleared first, checked against the
# committed document last (ctest fixtures order the three).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(QUAKERAIL_VALIDATION_RECORDS "${CMAKE_BINARY_DIR}/validation-records")
add_test(NAME validation.clear_records
         COMMAND ${CMAKE_COMMAND} -E rm -rf "${QUAKERAIL_VALIDATION_RECORDS}")
set_tests_properties(validation.clear_records PROPERTIES FIXTURES_SETUP validation_records LABELS validation)
add_test(NAME validation.report_is_current
         COMMAND ${Python3_EXECUTABLE} "${PROJECT_SOURCE_DIR}/tools/validation_report.py" check
                 --records "${QUAKERAIL_VALIDATION_RECORDS}"
                 --document "${PROJECT_SOURCE_DIR}/docs/validation.md"
                 --report "${CMAKE_BINARY_DIR}/validation-report.json")
set_tests_properties(validation.report_is_current PROPERTIES
  FIXTURES_CLEANUP validation_records LABELS validation SKIP_RETURN_CODE 77)

file(GLOB support_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
foreach(suite unit validation regression)
  file(GLOB suite_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${suite}/*.cpp)
  if(suite_sources)
    add_executable(${suite}_tests ${suite_sources} ${support_sources})
    target_link_libraries(${suite}_tests PRIVATE quakerail_engine GTest::gtest_main nlohmann_json::nlohmann_json)
    target_include_directories(${suite}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(${suite}_tests PRIVATE ${QUAKERAIL_TEST_DEFINITIONS})
    add_dependencies(${suite}_tests quakerail)
    gtest_discover_tests(${suite}_tests TEST_PREFIX "${suite}." DISCOVERY_TIMEOUT 60
      PROPERTIES LABELS ${suite} FIXTURES_REQUIRED validation_records
                 ENVIRONMENT "QUAKERAIL_VALIDATION_RECORDS=${QUAKERAIL_VALIDATION_RECORDS}")
  endif()
endforeach()

if(QUAKERAIL_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
  if(bench_sources)
    add_executable(quakerail_bench ${bench_sources})
    target_link_libraries(quakerail_bench PRIVATE quakerail_engine benchmark::benchmark_main)
    target_compile_definitions(quakerail_bench PRIVATE ${QUAKERAIL_TEST_DEFINITIONS})
  endif()
endif()
