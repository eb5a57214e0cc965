# libFuzzer targets (tests/fuzz/), configured only with -DBUOYPLAN_FUZZ=ON and clang: every
# object of the tree is built with -fsanitize=fuzzer-no-link,address,undefined (the top-level
# CMakeLists.txt), and each target links libFuzzer's main. `make fuzz` builds and runs them.
set(_fuzz ${CMAKE_SOURCE_DIR}/tests/fuzz)

# The pure parts of service/ that the request handlers use (no HTTP, logs or store): the
# admission of a scenario and POST /v1/evaluate's handler.
add_library(buoyplan_fuzz_handlers STATIC
  ${CMAKE_SOURCE_DIR}/service/jobs/admission.cpp ${CMAKE_SOURCE_DIR}/service/exec/evaluate_request.cpp
  ${CMAKE_SOURCE_DIR}/service/http/problem.cpp ${CMAKE_SOURCE_DIR}/service/jobs/job.cpp)
target_link_libraries(buoyplan_fuzz_handlers PUBLIC buoyplan_api)

foreach(name scenario plan evaluate)
  add_executable(fuzz_${name} ${_fuzz}/fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE buoyplan_fuzz_handlers)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endforeach()
