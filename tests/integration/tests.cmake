# Integration tests of the HTTP service: the real `buoyplan serve` on a free loopback port,
# driven over HTTP through Stoplight Prism (validating proxy) by Python stdlib clients; and
# a lint of openapi.yaml. Included by the top-level CMakeLists.txt.

find_program(BUOYPLAN_PYTHON3 python3 REQUIRED)
set(_it ${CMAKE_SOURCE_DIR}/tests/integration)

# Installs the Node tools (top-level package-lock.json) when they are missing.
add_test(NAME integration_node_modules COMMAND bash ${CMAKE_SOURCE_DIR}/setup_node.sh)
set_tests_properties(integration_node_modules PROPERTIES
  FIXTURES_SETUP buoyplan_node_modules TIMEOUT 300)

add_test(NAME integration_openapi_lint COMMAND bash ${_it}/lint_openapi.sh)
set_tests_properties(integration_openapi_lint PROPERTIES
  FIXTURES_REQUIRED buoyplan_node_modules TIMEOUT 120)

# The typed-dashboard contract: flow.ts compiles strict from openapi.yaml's types, no cast.
add_test(NAME integration_dashboard_types COMMAND bash ${_it}/check_types.sh)
set_tests_properties(integration_dashboard_types PROPERTIES
  FIXTURES_REQUIRED buoyplan_node_modules TIMEOUT 180)

# Every test_*.py here is a test: a new file runs without an edit of this list.
file(GLOB _it_scripts CONFIGURE_DEPENDS ${_it}/test_*.py)
foreach(script ${_it_scripts})
  get_filename_component(name ${script} NAME_WE)
  string(REGEX REPLACE "^test_" "" name ${name})
  add_test(NAME integration_${name}
    COMMAND ${CMAKE_COMMAND} -E env BUOYPLAN=$<TARGET_FILE:buoyplan> SOURCE_DIR=${CMAKE_SOURCE_DIR}
            ${BUOYPLAN_PYTHON3} ${_it}/test_${name}.py
    WORKING_DIRECTORY ${_it})
  set_tests_properties(integration_${name} PROPERTIES
    FIXTURES_REQUIRED buoyplan_node_modules TIMEOUT 180)
endforeach()
# A fleet solves ten tours or more (each run of examples/fleet_two_aircraft.json ~45 s of
# solves on one core), twice in the Redis test.
set_tests_properties(integration_fleet_fanout integration_redis_fleet_fanout PROPERTIES
  TIMEOUT 480)

# The dispatcher page (its flows; its map and editor) and /docs in Debian's headless chromium
# (playwright-core), against the memory store (and a real redis-server for the flows); and that
# the committed /docs is what openapi.yaml gives.
find_program(BUOYPLAN_NODE node)
if(BUOYPLAN_NODE)
  # test_dispatcher_page.js: the page's flows; test_map_page.js: its map and scenario editor.
  foreach(page dispatcher_page map_page)
    add_test(NAME integration_${page}
      COMMAND ${CMAKE_COMMAND} -E env BUOYPLAN=$<TARGET_FILE:buoyplan>
              SOURCE_DIR=${CMAKE_SOURCE_DIR} ${BUOYPLAN_NODE} ${_it}/test_${page}.js
      WORKING_DIRECTORY ${_it})
    set_tests_properties(integration_${page} PROPERTIES
      FIXTURES_REQUIRED buoyplan_node_modules TIMEOUT 240)
  endforeach()
endif()
add_test(NAME web_docs_current COMMAND bash ${CMAKE_SOURCE_DIR}/web/build_docs.sh --check)
set_tests_properties(web_docs_current PROPERTIES
  FIXTURES_REQUIRED buoyplan_node_modules TIMEOUT 120)
# The map's coastlines: the committed web/world.json is what world-atlas gives (make world-asset).
add_test(NAME web_world_current COMMAND bash ${CMAKE_SOURCE_DIR}/web/world/build_world.sh --check)
set_tests_properties(web_world_current PROPERTIES
  FIXTURES_REQUIRED buoyplan_node_modules TIMEOUT 120)
