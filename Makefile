# buoyplan: `make run` serves, `make test` runs every test. Both install what is missing first.
BUILD ?= build
JOBS  ?= $(shell nproc)

.PHONY: deps build run test test-sanitize bench bench-service docker-test mutate docs-html clean

# apt-get only when a package of deps.txt is missing (see its header for `unless-command`).
deps:
	@missing=$$(grep -v '^\s*#' deps.txt | grep -v '^\s*$$' | while read -r p cond cmd; do \
	  if [ "$$cond" = unless-command ] && command -v "$$cmd" >/dev/null 2>&1; then continue; fi; \
	  dpkg-query -W -f='$${Status}\n' "$$p" 2>/dev/null | grep -q 'install ok installed' || echo "$$p"; done); \
	if [ -n "$$missing" ]; then \
	  echo "installing:" $$missing; \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $$missing; \
	fi

build: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release >/dev/null
	cmake --build $(BUILD) -j $(JOBS)

run: build
	$(BUILD)/buoyplan serve --host 127.0.0.1 --port 8080

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# Unit tests once more under AddressSanitizer + UndefinedBehaviorSanitizer, in their own tree.
test-sanitize: deps
	cmake -S . -B $(BUILD)-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBUOYPLAN_SANITIZE=ON >/dev/null
	cmake --build $(BUILD)-asan -j $(JOBS) --target unit_tests
	ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 $(BUILD)-asan/unit_tests

bench: build
	python3 bench/run.py --build $(BUILD)

# Service throughput with wrk on 127.0.0.1 (numbers in docs/service.md).
bench-service: build
	bash bench/service_bench.sh

# Mutation testing of the fast suites, outside CI: a build per mutant (docs/testing.md).
# MUTANTS="evaluate jobs-04" runs only the mutants whose names contain one of the words.
mutate: deps
	python3 tests/mutation/run.py --jobs $(JOBS) $(MUTANTS)

# The service image (docker/Dockerfile) built and smoke-tested with a dockerd of its own.
docker-test:
	bash docker/test.sh

# The API reference served at /docs, regenerated from openapi.yaml (commit web/docs.html and
# web/redoc.standalone.js; the test web_docs_current fails until they are current).
docs-html:
	bash web/build_docs.sh

clean:
	rm -rf $(BUILD) $(BUILD)-asan
