# The two set-up commands of anim-tools: `make demo` and `make test` (see README.md). Both install
# what is missing first, so they work on a fresh Debian machine as root. `make sanitize` runs the
# whole suite under ASan + UBSan; `make fuzz` and `make fuzz-smoke` build and run the libFuzzer
# targets of fuzz/ (docs/reliability.md). Both use one clang build (build-check): the suite and the
# fuzz targets are compiled once with the sanitizers and libFuzzer's coverage instrumentation.
# .ci/run runs format-check, tidy-changed, test, sanitize and fuzz-smoke.
BUILD ?= build
JOBS ?= 2
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release
# ON makes every compiler warning an error (.ci/run does: the build stays quiet).
WERROR ?= OFF
PREFIX ?= /usr/local
# The one checking build (clang, ASan + UBSan, libFuzzer coverage): `make sanitize` and the fuzz targets.
CHECK_BUILD ?= build-check
FUZZ_SECONDS ?= 60
FUZZ_RUNS ?= 2000
# Largest seed taken from $(ASSETS), in bytes: 350 kB keeps every rig but RecursiveSkeletons (560 kB;
# CesiumMan as its Draco GLB) and leaves out the image-heavy files, which run 10-100 times slower.
FUZZ_SEED_BYTES ?= 350000
ASSETS ?= ../shared/assets
# Extra cmake flags for the checking build (e.g. -DCMAKE_CXX_COMPILER_LAUNCHER=ccache).
CHECK_CMAKE_FLAGS ?=
# A sanitizer report exits with a code no tool uses, so a test expecting exit 1 cannot pass on one.
SANITIZER_ENV := ASAN_OPTIONS=detect_leaks=1:exitcode=86:strict_string_checks=1 \
                 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1:exitcode=86

# What building libanim and the tools needs (`make demo`), and what the tests add (`make test`).
DEB_BUILD_PACKAGES := cmake g++ make libtinygltf-dev libglm-dev libcli11-dev nlohmann-json3-dev libdraco-dev libpng-dev libjpeg62-turbo-dev libassimp-dev
DEB_TEST_PACKAGES := libgtest-dev libbenchmark-dev
# The checking build (sanitized suite and libFuzzer targets; the release build uses g++): clang, its
# runtime libraries and lld (links the ~50 instrumented executables several times faster than ld).
CHECK_DEB_PACKAGES := clang libclang-rt-14-dev lld
# The formatter and the linter of .clang-format and .clang-tidy.
LINT_DEB_PACKAGES := clang-format clang-tidy
# The C++ sources the formatter and the linter own (everything but node_modules).
CXX_SOURCES = $(shell git ls-files '*.cpp' '*.h')
# node and npm run the validator; a machine may have them from elsewhere than Debian's packages.
NODE_PACKAGES := $(if $(shell command -v node >/dev/null 2>&1 && command -v npm >/dev/null 2>&1 && echo yes),,nodejs npm)

# Installs the Debian packages of $(1) that are not there yet (needs root and the Debian registry).
define apt_install
	@missing=$$(for p in $(1); do dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q 'install ok installed' || echo $$p; done); \
	if [ -n "$$missing" ]; then \
	  echo "installing: $$missing"; \
	  if [ "$$(id -u)" -ne 0 ]; then echo "error: missing packages ($$missing); run as root or install them" >&2; exit 1; fi; \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing >/dev/null; \
	fi
endef

.PHONY: all deps build-deps check-deps lint-deps format format-check tidy-configure tidy tidy-changed configure build programs test demo bench install check-configure sanitize fuzz-build fuzz fuzz-smoke clean

all: build

build-deps:
	$(call apt_install,$(DEB_BUILD_PACKAGES))

deps: build-deps
	$(call apt_install,$(DEB_TEST_PACKAGES) $(NODE_PACKAGES))
	@if [ ! -d tests/validator/node_modules/gltf-validator ]; then \
	  echo "installing the glTF validator (npm ci, pinned by tests/validator/package-lock.json)"; \
	  (cd tests/validator && npm ci --no-audit --no-fund --silent); \
	fi
	@if [ ! -d tests/reference/node_modules/three ]; then \
	  echo "installing three.js, the reference player (npm ci, pinned by tests/reference/package-lock.json)"; \
	  (cd tests/reference && npm ci --no-audit --no-fund --silent); \
	fi

check-deps:
	$(call apt_install,$(CHECK_DEB_PACKAGES))

lint-deps:
	$(call apt_install,$(LINT_DEB_PACKAGES))

# Formats the tree with .clang-format; format-check (in .ci/run) fails on any file it would change.
format: lint-deps
	@clang-format -i $(CXX_SOURCES)

format-check: lint-deps
	@clang-format --dry-run --Werror $(CXX_SOURCES)

# clang-tidy reads its compile commands from a configure-only clang tree without precompiled headers
# (a GCC precompiled header is not one clang can read); nothing is compiled there.
TIDY_BUILD ?= build-tidy
# tidy-changed checks the files changed since TIDY_BASE: by default the last commit more than 3 hours
# older than HEAD. A session lasts at most 3 hours and ends with a CI run that checks its change, so
# that window holds the session's commits (and, at most, the tail of one already checked); the date is
# HEAD's, so the choice is the same on every machine. About 8 s of one core per file.
TIDY_BASE ?= $(shell git rev-list -1 --before="$$(date -d "$$(git log -1 --format=%cI HEAD) - 3 hours" --iso-8601=seconds)" HEAD 2>/dev/null)
TIDY_FILES = $(shell git diff --name-only --diff-filter=d $(or $(TIDY_BASE),$(shell git rev-list --max-parents=0 HEAD)) HEAD -- 'libanim/*.cpp' 'tools/*.cpp')

tidy-configure: lint-deps build-deps check-deps
	@cmake -S . -B $(TIDY_BUILD) -DCMAKE_CXX_COMPILER=clang++ -DANIM_PCH=OFF -DANIM_BUILD_TESTS=OFF \
	  -DANIM_BUILD_BENCHMARKS=OFF >/dev/null

# The .clang-tidy checks over every file of libanim and tools/ (about 10 minutes on two cores).
tidy: tidy-configure
	@git ls-files 'libanim/*.cpp' 'tools/*.cpp' | xargs -P $(JOBS) -n 4 clang-tidy -quiet -p $(TIDY_BUILD) --warnings-as-errors='*'

# The same checks over the files changed since TIDY_BASE (.ci/run); any finding fails.
tidy-changed: tidy-configure
	@files="$(TIDY_FILES)"; \
	if [ -z "$$files" ]; then echo "tidy-changed: no C++ file of libanim or tools changed"; exit 0; fi; \
	echo "tidy-changed: $$(echo $$files | wc -w) files changed since $(TIDY_BASE)"; \
	echo $$files | xargs -P $(JOBS) -n 4 clang-tidy -quiet -p $(TIDY_BUILD) --warnings-as-errors='*'

configure: deps
	@cmake -S . -B $(BUILD) $(CMAKE_FLAGS) -DANIM_WERROR=$(WERROR) -DANIM_BUILD_TESTS=ON -DANIM_BUILD_BENCHMARKS=ON >/dev/null

build: configure
	@cmake --build $(BUILD) -j$(JOBS)

# libanim, the tools and the sample generator only (what `make demo` runs): no test or benchmark is
# configured or compiled, so only the build packages are needed. (Switching one build folder between
# this and `make build` recompiles nothing that both share.)
programs: build-deps
	@cmake -S . -B $(BUILD) $(CMAKE_FLAGS) -DANIM_WERROR=$(WERROR) -DANIM_BUILD_TESTS=OFF -DANIM_BUILD_BENCHMARKS=OFF >/dev/null
	@cmake --build $(BUILD) -j$(JOBS) --target programs

test: build
	@cd $(BUILD) && ctest --output-on-failure -j$(JOBS)

demo: programs
	@sh pipelines/demo.sh $(BUILD)/bin out

# Google Benchmark kernels, then whole-process timings, then anim-compress beside its peers (needs
# hyperfine and jq; see docs/performance.md and docs/compress.md).
bench: build
	@for b in $(BUILD)/bench/*_bench; do echo "== $$b"; $$b --benchmark_min_time=0.2; done
	@sh bench/tools.sh $(BUILD)
	@sh bench/compress_peers.sh $(BUILD)

install: build
	@cmake --install $(BUILD) --prefix $(PREFIX)

# One clang build serves the sanitized suite and the fuzz targets: ASan + UBSan (float-cast-overflow
# too, every report fatal), libFuzzer's coverage instrumentation, -O1 with line tables (readable
# stacks), without the large-block operator new (tests/alloc checks that allocator directly instead).
check-configure: deps check-deps
	@cmake -S . -B $(CHECK_BUILD) -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Debug -DANIM_FUZZ=ON \
	  -DANIM_BUILD_TESTS=ON -DANIM_BUILD_BENCHMARKS=OFF -DANIM_WERROR=$(WERROR) $(CHECK_CMAKE_FLAGS) >/dev/null

# The whole CTest suite under ASan + UBSan.
sanitize: check-configure
	@cmake --build $(CHECK_BUILD) -j$(JOBS)
	@cd $(CHECK_BUILD) && $(SANITIZER_ENV) ctest --output-on-failure -j$(JOBS)

# The libFuzzer targets and their seed corpus from $(ASSETS).
fuzz-build: check-configure
	@cmake --build $(CHECK_BUILD) -j$(JOBS) --target fuzz-targets anim-retime
	@sh fuzz/make_corpus.sh $(CHECK_BUILD) $(ASSETS) $(CHECK_BUILD)/fuzz-seeds $(FUZZ_SEED_BYTES)

# Every target for FUZZ_SECONDS, growing the corpora in $(CHECK_BUILD)/fuzz-corpus.
fuzz: fuzz-build
	@FUZZ_JOBS=$(JOBS) sh fuzz/run.sh $(CHECK_BUILD) time $(FUZZ_SECONDS)

# Every target for FUZZ_RUNS executions after replaying the seed corpus, $(JOBS) targets at a time;
# fails on any finding. About 30 executions a second per core under ASan with these seeds.
fuzz-smoke: fuzz-build
	@FUZZ_JOBS=$(JOBS) sh fuzz/run.sh $(CHECK_BUILD) runs $(FUZZ_RUNS)

clean:
	rm -rf $(BUILD) out
