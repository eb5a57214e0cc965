cmake_minimum_required(VERSION 3.25)
project(buoyplan VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

# The libFuzzer targets of tests/fuzz/ (`make fuzz`) and the unit tests under ASan and UBSan
# (`make test-sanitize`): clang only; every object instrumented.
option(BUOYPLAN_FUZZ "Build with ASan and UBSan (clang), and the libFuzzer targets" OFF)
if(BUOYPLAN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "BUOYPLAN_FUZZ needs clang++ (-DCMAKE_CXX_COMPILER=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# The service unit tests under ThreadSanitizer (`make test-tsan`).
option(BUOYPLAN_TSAN "Build with ThreadSanitizer" OFF)
if(BUOYPLAN_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
add_compile_options(-Wall -Wextra -Wpedantic)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json REQUIRED)
find_package(spdlog REQUIRED)
find_package(doctest REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
pkg_check_modules(HIREDIS REQUIRED IMPORTED_TARGET hiredis)  # the Redis job store
find_package(OpenSSL REQUIRED)  # SHA-256 of API keys (httplib links it already)
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)

# Each layer is every .cpp in its folder: adding a file needs no edit here.
# solver/: the paper's model and methods. No HTTP, no JSON.
file(GLOB SOLVER_SOURCES CONFIGURE_DEPENDS solver/*.cpp solver/internal/*.cpp)
add_library(buoyplan_solver STATIC ${SOLVER_SOURCES})
target_include_directories(buoyplan_solver PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(buoyplan_solver PUBLIC Eigen3::Eigen PRIVATE PkgConfig::IPOPT)
target_compile_definitions(buoyplan_solver PUBLIC BUOYPLAN_VERSION="${PROJECT_VERSION}")

# api/: JSON <-> solver types, validation, output formats. No HTTP.
file(GLOB API_SOURCES CONFIGURE_DEPENDS api/*.cpp)
add_library(buoyplan_api STATIC ${API_SOURCES})
target_include_directories(buoyplan_api PUBLIC ${GeographicLib_INCLUDE_DIRS})
target_link_libraries(buoyplan_api PUBLIC buoyplan_solver nlohmann_json::nlohmann_json
                      ${GeographicLib_LIBRARIES})

# service/: HTTP, jobs, workers, config, logs, metrics; httplib lives only here. A library of
# every source of its rooms (cli/ app/ http/ jobs/ store/ exec/) but main.cpp, so that tests
# link the service's parts by target.
file(GLOB_RECURSE SERVICE_SOURCES CONFIGURE_DEPENDS service/*.cpp)
list(REMOVE_ITEM SERVICE_SOURCES ${CMAKE_SOURCE_DIR}/service/main.cpp)
include(${CMAKE_SOURCE_DIR}/web/embed.cmake)  # the page at / and /docs: BUOYPLAN_WEB_ASSETS_SOURCE
add_library(buoyplan_service STATIC ${SERVICE_SOURCES} ${BUOYPLAN_WEB_ASSETS_SOURCE})
target_link_libraries(buoyplan_service PUBLIC buoyplan_api spdlog::spdlog PkgConfig::HTTPLIB
                      PkgConfig::HIREDIS OpenSSL::Crypto)
target_compile_definitions(buoyplan_service PRIVATE BUOYPLAN_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# openapi_spec.cpp embeds openapi.yaml with .incbin, which the compiler's dependency scan cannot
# see: without this, an edit of the spec would not rebuild the binary's copy.
set_source_files_properties(service/http/openapi_spec.cpp PROPERTIES
  OBJECT_DEPENDS ${CMAKE_SOURCE_DIR}/openapi.yaml)

# The buoyplan binary: CLI, worker and HTTP service.
add_executable(buoyplan service/main.cpp)
target_link_libraries(buoyplan PRIVATE buoyplan_service)

# The time of a plan's risk: the bench's risk section runs it (bench/risk_bench.cpp).
add_executable(risk_bench bench/risk_bench.cpp)
target_link_libraries(risk_bench PRIVATE buoyplan_api)
target_compile_definitions(risk_bench PRIVATE BUOYPLAN_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

enable_testing()
include(doctest)
file(GLOB UNIT_TEST_SOURCES CONFIGURE_DEPENDS tests/unit/*.cpp)
add_executable(unit_tests ${UNIT_TEST_SOURCES})
target_link_libraries(unit_tests PRIVATE buoyplan_api doctest::doctest PkgConfig::IPOPT)
target_compile_definitions(unit_tests PRIVATE BUOYPLAN_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
doctest_discover_tests(unit_tests)

add_test(NAME cli_end_to_end
  COMMAND ${CMAKE_COMMAND} -E env BUOYPLAN=$<TARGET_FILE:buoyplan>
          bash ${CMAKE_SOURCE_DIR}/tests/cli_test.sh ${CMAKE_SOURCE_DIR})

# Every example solved and exported as a mission (about two minutes).
add_test(NAME examples_formats
  COMMAND ${CMAKE_COMMAND} -E env BUOYPLAN=$<TARGET_FILE:buoyplan>
          bash ${CMAKE_SOURCE_DIR}/tests/examples_formats_test.sh ${CMAKE_SOURCE_DIR})
# Its GeoJSON check needs node_modules/ (@placemarkio/check-geojson).
set_tests_properties(examples_formats PROPERTIES TIMEOUT 900
  FIXTURES_REQUIRED buoyplan_node_modules)

# --- the service's unit tests: owned by tests/service/ ---
include(${CMAKE_SOURCE_DIR}/tests/service/tests.cmake)

# --- integration tests (service): owned by tests/integration/ ---
if(EXISTS ${CMAKE_SOURCE_DIR}/tests/integration/tests.cmake)
  include(${CMAKE_SOURCE_DIR}/tests/integration/tests.cmake)
endif()

# --- the hostile-input suite (service): owned by tests/hostile/ ---
include(${CMAKE_SOURCE_DIR}/tests/hostile/tests.cmake)

# --- fuzzing: owned by tests/fuzz/ ---
if(BUOYPLAN_FUZZ)
  include(${CMAKE_SOURCE_DIR}/tests/fuzz/fuzz.cmake)
endif()

# --- bench: the verdict functions of docs/results.md, and that the page is current ---
include(${CMAKE_SOURCE_DIR}/bench/tests.cmake)
