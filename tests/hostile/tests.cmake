# The hostile-input suite (tests/hostile/): the real server on 127.0.0.1, one bad request per
# case, status, problem document and the server's peak RSS checked after each. The cases of
# awaiting_fix.txt are strict expected failures. Included by the top-level CMakeLists.txt.
find_program(BUOYPLAN_PYTHON3 python3 REQUIRED)
foreach(mode plain auth)
  set(_flag "")
  if(mode STREQUAL auth)
    set(_flag --auth)
  endif()
  add_test(NAME hostile_${mode}
    COMMAND ${CMAKE_COMMAND} -E env BUOYPLAN=$<TARGET_FILE:buoyplan> SOURCE_DIR=${CMAKE_SOURCE_DIR}
            ${BUOYPLAN_PYTHON3} ${CMAKE_SOURCE_DIR}/tests/hostile/run.py ${_flag})
  set_tests_properties(hostile_${mode} PROPERTIES TIMEOUT 600)
endforeach()
