# The two set-up commands of anim-tools: `make demo` and `make test` (see README.md). Both install
# what is missing first, so they work on a fresh Debian machine as root.
BUILD ?= build
JOBS ?= 2
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release
PREFIX ?= /usr/local

DEB_PACKAGES := cmake g++ make libtinygltf-dev libglm-dev libcli11-dev nlohmann-json3-dev \
                libdraco-dev libgtest-dev libbenchmark-dev
# node and npm run the validator; a machine may have them from elsewhere than Debian's packages.
NODE_PACKAGES := $(if $(shell command -v node >/dev/null 2>&1 && command -v npm >/dev/null 2>&1 && echo yes),,nodejs npm)

.PHONY: all deps build test demo bench install clean

all: build

# Installs the Debian packages that are not there yet (needs root and the Debian registry).
deps:
	@missing=$$(for p in $(DEB_PACKAGES) $(NODE_PACKAGES); do dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q 'install ok installed' || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "installing: $$missing"; \
	  if [ "$$(id -u)" -ne 0 ]; then echo "error: missing packages ($$missing); run as root or install them" >&2; exit 1; fi; \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing >/dev/null; \
	fi
	@if [ ! -d tests/validator/node_modules/gltf-validator ]; then \
	  echo "installing the glTF validator (npm ci, pinned by tests/validator/package-lock.json)"; \
	  (cd tests/validator && npm ci --no-audit --no-fund --silent); \
	fi
	@if [ ! -d tests/reference/node_modules/three ]; then \
	  echo "installing three.js, the reference player (npm ci, pinned by tests/reference/package-lock.json)"; \
	  (cd tests/reference && npm ci --no-audit --no-fund --silent); \
	fi

build: deps
	@cmake -S . -B $(BUILD) $(CMAKE_FLAGS) >/dev/null
	@cmake --build $(BUILD) -j$(JOBS)

test: build
	@cd $(BUILD) && ctest --output-on-failure -j$(JOBS)

demo: build
	@sh pipelines/demo.sh $(BUILD)/bin out

# Google Benchmark kernels, then whole-process timings (needs hyperfine; see docs/performance.md).
bench: build
	@for b in $(BUILD)/bench/*_bench; do echo "== $$b"; $$b --benchmark_min_time=0.2; done
	@sh bench/tools.sh $(BUILD)

install: build
	@cmake --install $(BUILD) --prefix $(PREFIX)

clean:
	rm -rf $(BUILD) out
