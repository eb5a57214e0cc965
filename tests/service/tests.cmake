# Unit tests of the service's parts (tests/service/, one file per module of service/, in the
# same rooms), and the job stores' conformance suite (it starts its own redis-server).
file(GLOB_RECURSE SERVICE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/service/*.cpp)
add_executable(service_tests ${SERVICE_TEST_SOURCES})
target_link_libraries(service_tests PRIVATE buoyplan_service doctest::doctest)
# The fleet tests run real workers: solve children of the buoyplan binary.
add_dependencies(service_tests buoyplan)
target_compile_definitions(service_tests PRIVATE BUOYPLAN_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                                 BUOYPLAN_BINARY="$<TARGET_FILE:buoyplan>")
doctest_discover_tests(service_tests TEST_PREFIX "service.")
