# shakedem: the two entry points are `make run` and `make test`.
# Both install missing Debian packages (apt-get, as root), configure with the
# CMake preset `release`, and build.

JOBS ?= $(shell nproc 2>/dev/null || echo 2)
APT_PACKAGES := cmake g++ make pkg-config libgtest-dev libbenchmark-dev libcli11-dev libfmt-dev \
                libtomlplusplus-dev zlib1g-dev gnuplot-nox libxml2-utils chromium chromium-driver
OUT ?= results/paper

.PHONY: run test deps build sanitize bench clean

deps:
	@missing=""; for p in $(APT_PACKAGES); do dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then \
	  echo "shakedem: installing Debian packages:$$missing"; \
	  if [ "$$(id -u)" -ne 0 ]; then echo "shakedem: run as root, or install them:$$missing" >&2; exit 1; fi; \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $$missing; \
	fi

build: deps
	cmake --preset release
	cmake --build --preset release -j $(JOBS)

run: build
	./build/release/shakedem reproduce --out $(OUT)

test: build
	ctest --preset release -j $(JOBS)

# The test suite under AddressSanitizer + UndefinedBehaviorSanitizer.
sanitize: deps
	cmake --preset sanitize
	cmake --build --preset sanitize -j $(JOBS)
	ctest --preset sanitize -j $(JOBS) -LE slow

bench: build
	./build/release/bench/shakedem_bench

clean:
	rm -rf build
