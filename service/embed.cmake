# openapi.yaml is embedded in the buoyplan binary by service/openapi_spec.cpp (.incbin): the
# compiler's dependency scan cannot see that, so tell CMake, and an edit of the spec rebuilds
# the object. Include after the buoyplan target is defined.
include_guard(GLOBAL)
set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/openapi_spec.cpp PROPERTIES
  OBJECT_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/../openapi.yaml)
