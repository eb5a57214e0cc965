// Unit tests of service/exec/child_process: child processes: the address-space limit.
#include "tests/service/helpers.h"

TEST_CASE("a child's address space is limited: past it, its allocations fail") {
  ChildSpec spec;
  spec.path = "/usr/bin/python3";
  // 300 MiB in one allocation: within 256 MiB of address space it fails (MemoryError).
  spec.argv = {"python3", "-c", "print(len(bytearray(300 << 20)))"};
  spec.memory_limit_bytes = std::size_t{256} << 20;
  const ChildExit limited = run_child(spec, {});
  REQUIRE(limited.spawned);
  CHECK(limited.exit_code != 0);
  CHECK(limited.output.find("314572800") == std::string::npos);
  spec.memory_limit_bytes = 0;
  CHECK(run_child(spec, {}).output.find("314572800") != std::string::npos);
}
