cmake_minimum_required(VERSION 3.25)
project(buoyplan VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(BUOYPLAN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(BUOYPLAN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
add_compile_options(-Wall -Wextra -Wpedantic)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json REQUIRED)
find_package(spdlog REQUIRED)
find_package(doctest REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

# solver/: the paper's model and methods. No HTTP, no JSON.
add_library(buoyplan_solver STATIC
  solver/model.cpp
  solver/options.cpp
  solver/evaluate.cpp
  solver/schedule_lp.cpp
  solver/benchmark.cpp
  solver/paths.cpp
  solver/transit.cpp
  solver/internal/ipopt_run.cpp
  solver/internal/nlp_problem.cpp
  solver/internal/sca_subproblem.cpp
  solver/internal/sca.cpp
)
target_include_directories(buoyplan_solver PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(buoyplan_solver PUBLIC Eigen3::Eigen PRIVATE PkgConfig::IPOPT)
target_compile_definitions(buoyplan_solver PUBLIC BUOYPLAN_VERSION="${PROJECT_VERSION}")

# api/: JSON <-> solver types, validation, output formats. No HTTP.
add_library(buoyplan_api STATIC
  api/scenario_json.cpp
  api/plan_json.cpp
)
target_link_libraries(buoyplan_api PUBLIC buoyplan_solver nlohmann_json::nlohmann_json)

# service/: the command-line tool (and, later, the HTTP service).
add_executable(buoyplan service/main.cpp service/cli.cpp)
target_link_libraries(buoyplan PRIVATE buoyplan_api spdlog::spdlog)

enable_testing()
include(doctest)
add_executable(unit_tests
  tests/unit/main.cpp
  tests/unit/model_test.cpp
  tests/unit/evaluate_test.cpp
  tests/unit/schedule_lp_test.cpp
  tests/unit/derivatives_test.cpp
  tests/unit/benchmark_test.cpp
  tests/unit/transit_test.cpp
  tests/unit/api_test.cpp
)
target_link_libraries(unit_tests PRIVATE buoyplan_api doctest::doctest PkgConfig::IPOPT)
target_compile_definitions(unit_tests PRIVATE BUOYPLAN_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
doctest_discover_tests(unit_tests)

add_test(NAME cli_end_to_end
  COMMAND ${CMAKE_COMMAND} -E env BUOYPLAN=$<TARGET_FILE:buoyplan>
          bash ${CMAKE_SOURCE_DIR}/tests/cli_test.sh ${CMAKE_SOURCE_DIR})
