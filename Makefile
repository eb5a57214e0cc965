# buoyplan: `make run` serves, `make test` runs every test. Both install what is missing first.
BUILD ?= build
JOBS  ?= $(shell nproc)

.PHONY: deps deps-fuzz build run test test-sanitize test-tsan fuzz bench bench-service docker-test \
        mutate mutate-sample docs-html screenshots world-asset clean

# apt-get only when a package of the list is missing (see deps.txt's header for
# `unless-command`): deps.txt for building and testing, deps-fuzz.txt for `make fuzz` alone.
define install_missing
	@missing=$$(grep -v '^\s*#' $(1) | grep -v '^\s*$$' | while read -r p cond cmd; do \
	  if [ "$$cond" = unless-command ] && command -v "$$cmd" >/dev/null 2>&1; then continue; fi; \
	  dpkg-query -W -f='$${Status}\n' "$$p" 2>/dev/null | grep -q 'install ok installed' || echo "$$p"; done); \
	if [ -n "$$missing" ]; then \
	  echo "installing:" $$missing; \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $$missing; \
	fi
endef

deps:
	$(call install_missing,deps.txt)

deps-fuzz: deps
	$(call install_missing,deps-fuzz.txt)

build: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release >/dev/null
	cmake --build $(BUILD) -j $(JOBS)

run: build
	$(BUILD)/buoyplan serve --host 127.0.0.1 --port 8080

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# Unit tests once more under AddressSanitizer + UndefinedBehaviorSanitizer, in the fuzz tree
# (clang, every object instrumented as `make fuzz` needs): CI runs both, and the second reuses
# the first's objects rather than compiling the solver and the API once more.
# The test suite "slow" (ten long solves, about 100 s together in Release, several times that
# under ASan) runs in `make test` only, to keep CI within its 40 minutes.
test-sanitize: deps-fuzz
	cmake -S . -B $(BUILD)-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
	  -DBUOYPLAN_FUZZ=ON >/dev/null
	cmake --build $(BUILD)-fuzz -j $(JOBS) --target unit_tests
	ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 $(BUILD)-fuzz/unit_tests \
	  --test-suite-exclude=slow

# The service unit tests (tests/service/) under ThreadSanitizer, in their own tree.
test-tsan: deps
	cmake -S . -B $(BUILD)-tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBUOYPLAN_TSAN=ON >/dev/null
	cmake --build $(BUILD)-tsan -j $(JOBS) --target service_tests
	TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1" $(BUILD)-tsan/service_tests

# libFuzzer (clang, ASan + UBSan) on the scenario, plan and evaluate parsers and the
# evaluator, FUZZ_SECONDS per target, in their own tree (tests/fuzz/, docs/testing.md).
FUZZ_SECONDS ?= 60
fuzz: deps-fuzz
	cmake -S . -B $(BUILD)-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
	  -DBUOYPLAN_FUZZ=ON >/dev/null
	cmake --build $(BUILD)-fuzz -j $(JOBS) --target fuzz_scenario fuzz_plan fuzz_evaluate
	bash tests/fuzz/run.sh $(BUILD)-fuzz $(FUZZ_SECONDS)

bench: build
	python3 bench/run.py --build $(BUILD)

# Service throughput with wrk on 127.0.0.1 (numbers in docs/service.md).
bench-service: build
	bash bench/service_bench.sh

# Mutation testing of the fast suites, outside CI: a build per mutant (docs/testing.md).
# MUTANTS="evaluate jobs-04" runs only the mutants whose names contain one of the words.
mutate: deps
	python3 tests/mutation/run.py --jobs $(JOBS) $(MUTANTS)

# Sampled mutation: COUNT mutants at SEED's random sites of solver/, api/ and service/,
# standard operators, each against the suites of its file; prints killed, survived and the
# surviving diffs (tests/mutation/sample.py, docs/testing.md). One mutant at a time.
SEED  ?= $(error give SEED=N, chosen before the run, e.g. SEED=20261223)
COUNT ?= 60
mutate-sample: deps
	python3 tests/mutation/sample.py --jobs $(JOBS) --seed $(SEED) --count $(COUNT) \
	  $(if $(SINCE),--changed-since $(SINCE))

# The service image (docker/Dockerfile) built and smoke-tested with a dockerd of its own.
docker-test:
	bash docker/test.sh

# The API reference served at /docs, regenerated from openapi.yaml (commit web/docs.html and
# web/redoc.standalone.js; the test web_docs_current fails until they are current).
docs-html:
	bash web/build_docs.sh

# The dispatcher page's screenshots in docs/screenshots/, written by its browser tests (commit
# them): the page as the test leaves it at each step, so they show the page as it is.
screenshots: build
	BUOYPLAN=$(BUILD)/buoyplan BUOYPLAN_SCREENSHOTS=1 node tests/integration/test_dispatcher_page.js
	BUOYPLAN=$(BUILD)/buoyplan BUOYPLAN_SCREENSHOTS=1 node tests/integration/test_map_page.js

# The map's coastlines (web/world.json) from Natural Earth via the pinned npm world-atlas,
# ahead of time (commit web/world.json; the test web_world_current fails until it is current).
world-asset:
	bash web/world/build_world.sh

clean:
	rm -rf $(BUILD) $(BUILD)-tsan $(BUILD)-fuzz
