# Integration tests of the HTTP service: the real `buoyplan serve` on a free loopback port,
# driven over HTTP through Stoplight Prism (validating proxy) by Python stdlib clients; and
# a lint of openapi.yaml. Included by the top-level CMakeLists.txt.

# The spec is embedded in the binary; this makes an edit of openapi.yaml rebuild it.
include(${CMAKE_SOURCE_DIR}/service/embed.cmake)

find_program(BUOYPLAN_PYTHON3 python3 REQUIRED)
set(_it ${CMAKE_SOURCE_DIR}/tests/integration)

# Installs Redocly CLI and Prism from package-lock.json when they are missing.
add_test(NAME integration_node_modules COMMAND bash ${_it}/setup_node.sh)
set_tests_properties(integration_node_modules PROPERTIES
  FIXTURES_SETUP buoyplan_node_modules TIMEOUT 300)

add_test(NAME integration_openapi_lint COMMAND bash ${_it}/lint_openapi.sh)
set_tests_properties(integration_openapi_lint PROPERTIES
  FIXTURES_REQUIRED buoyplan_node_modules TIMEOUT 120)

foreach(name lifecycle bad_inputs queue_full worker_killed concurrency shutdown formats)
  add_test(NAME integration_${name}
    COMMAND ${CMAKE_COMMAND} -E env BUOYPLAN=$<TARGET_FILE:buoyplan> SOURCE_DIR=${CMAKE_SOURCE_DIR}
            ${BUOYPLAN_PYTHON3} ${_it}/test_${name}.py
    WORKING_DIRECTORY ${_it})
  set_tests_properties(integration_${name} PROPERTIES
    FIXTURES_REQUIRED buoyplan_node_modules TIMEOUT 180)
endforeach()

# Unit tests of the service's parts that need no process or socket (tests/service/). The
# service has no library target, so the sources they need are compiled in here.
set(_service_units config job memory_store jobs metrics log problem job_json workers
    child_process formats admission)
list(TRANSFORM _service_units PREPEND ${CMAKE_SOURCE_DIR}/service/)
list(TRANSFORM _service_units APPEND .cpp)
add_executable(service_tests ${CMAKE_SOURCE_DIR}/tests/service/service_test.cpp ${_service_units})
target_link_libraries(service_tests PRIVATE buoyplan_api spdlog::spdlog doctest::doctest)
doctest_discover_tests(service_tests TEST_PREFIX "service.")
