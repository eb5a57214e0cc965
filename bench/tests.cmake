# Tests of the bench (bench/buoybench), Python 3 standard library only; no solver runs.
# Included by the top-level CMakeLists.txt.
find_program(BUOYPLAN_PYTHON3 python3 REQUIRED)

# The verdict functions, the measurements behind them, the page's number format.
add_test(NAME bench_unit
  COMMAND ${CMAKE_COMMAND} -E env PYTHONDONTWRITEBYTECODE=1
          ${BUOYPLAN_PYTHON3} -m unittest discover -s ${CMAKE_SOURCE_DIR}/bench/tests
          -t ${CMAKE_SOURCE_DIR}/bench)
set_tests_properties(bench_unit PROPERTIES TIMEOUT 60)

# docs/results.md is what the code writes from the committed raw results (bench/run.py
# --rerender, into a temporary directory).
add_test(NAME bench_page_current
  COMMAND ${CMAKE_COMMAND} -E env PYTHONDONTWRITEBYTECODE=1
          ${BUOYPLAN_PYTHON3} ${CMAKE_SOURCE_DIR}/bench/tests/page_current.py)
set_tests_properties(bench_page_current PROPERTIES TIMEOUT 120)
