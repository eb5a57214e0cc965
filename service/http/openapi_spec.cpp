#include "service/http/openapi_spec.h"

// The file is assembled into .rodata at build time (GNU as .incbin), so the binary needs no
// source tree at run time (a container holds only the binary). BUOYPLAN_SOURCE_DIR is set for
// the buoyplan_service target by CMakeLists.txt, which also makes this object depend on
// openapi.yaml, so that an edit of the spec rebuilds it.
#ifndef BUOYPLAN_SOURCE_DIR
#error "BUOYPLAN_SOURCE_DIR must name the source tree"
#endif

asm(".section .rodata\n"
    ".balign 16\n"
    ".globl buoyplan_openapi_begin\n"
    ".hidden buoyplan_openapi_begin\n"
    ".globl buoyplan_openapi_end\n"
    ".hidden buoyplan_openapi_end\n"
    "buoyplan_openapi_begin:\n"
    ".incbin \"" BUOYPLAN_SOURCE_DIR
    "/openapi.yaml\"\n"
    "buoyplan_openapi_end:\n"
    ".byte 0\n"
    ".previous\n");

extern "C" const char buoyplan_openapi_begin[];
extern "C" const char buoyplan_openapi_end[];

namespace buoyplan::service {

std::string_view openapi_yaml() {
  return std::string_view(buoyplan_openapi_begin,
                          static_cast<std::size_t>(buoyplan_openapi_end - buoyplan_openapi_begin));
}

}  // namespace buoyplan::service
