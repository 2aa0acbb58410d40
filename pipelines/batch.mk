# Runs an anim-tools pipeline over every glTF file under a folder, one make rule per asset, so that -j runs
# them in parallel and a second run does only what changed (docs/batch.md).
#
#   make -f pipelines/batch.mk -j8 IN=assets/ OUT=build/anims/
#
# Every IN/DIR/NAME.gltf or IN/DIR/NAME.glb becomes OUT/DIR/NAME.glb: the PIPELINE's stages read the
# asset on stdin, and the rule adds `-o OUT/DIR/NAME.glb` to the last one (GLB: one self-contained file
# per asset). A stage runs
# in the asset's folder, so a .gltf's relative buffer and image URIs resolve as they would for the file.
#
# An output is rebuilt when any of these is newer than it: the asset; for a .gltf, the other files of
# its folder (its .bin and images; every non-glTF file there, to be safe); each tool binary the
# PIPELINE names; this Makefile; and OUT/.pipeline, which is rewritten only when the PIPELINE text
# changes. Those are all the inputs of a rule, and the tools write the same bytes for the same input
# and arguments, so the rules also suit a content-addressed cache or remote execution.
#
# Variables:
#   IN        folder searched (recursively) for *.gltf and *.glb (default: assets/)
#   OUT       folder the outputs go to, mirroring IN's layout (default: build/anims/)
#   BIN       folder holding the anim-tools programs (default: the repository's build/bin when it
#             holds them, else the programs on PATH)
#   FPS       keys per second of the default pipeline (default: 30)
#   PIPELINE  the stages, a shell pipe of anim-tools commands without input or -o; the last stage must
#             be a tool that writes glTF (not anim-info) (default:
#             anim-retime --fps $(FPS): every animation resampled at FPS keys per second, the
#             key density an engine expects). For example, on rigs named like samples/walker.gltf:
#               PIPELINE='anim-retime --anim Walk --scale 1.25 | anim-offset --anim Wave --offset "Hand_*=0.2"
#                         | track-mirror --anim Walk --left-right --name Walk_Mirrored'
# Targets: all (default), clean (removes the outputs this IN would make, and OUT/.pipeline).
# Limits: paths must not contain spaces (refused, naming the first such path), quotes or '%' (make's
# own limits); NAME.gltf and NAME.glb side by side would give the same output and are refused. An
# empty asset fails its rule naming it ("batch.mk: error: IN/x.glb: empty file"); the others go on
# (with -k) as make's rules do.

SHELL := /bin/bash
# pipefail: a failing stage fails the rule, whichever stage it is.
.SHELLFLAGS := -o pipefail -ec
.DELETE_ON_ERROR:
.SUFFIXES:
.SECONDEXPANSION:

IN ?= assets/
OUT ?= build/anims/
FPS ?= 30
PIPELINE ?= anim-retime --fps $(FPS)

BATCH_MK := $(abspath $(lastword $(MAKEFILE_LIST)))
REPO_BIN := $(abspath $(dir $(BATCH_MK))../build/bin)
BIN ?= $(if $(wildcard $(REPO_BIN)/anim-retime),$(REPO_BIN),)

# make splits words at spaces, so a path with one would become two: refused first, in one line.
SPACE := $(subst ,, )
ifneq ($(findstring $(SPACE),$(IN)|$(OUT)|$(BIN)|$(CURDIR)|$(BATCH_MK)),)
$(error batch.mk: paths with spaces are not supported (IN=$(IN) OUT=$(OUT) BIN=$(BIN), working folder $(CURDIR)))
endif
IN_DIR := $(patsubst %/,%,$(IN))
OUT_DIR := $(patsubst %/,%,$(OUT))
ifeq ($(wildcard $(IN_DIR)/.),)
$(error batch.mk: IN=$(IN) is not a folder)
endif
SPACED := $(shell cd '$(IN_DIR)' && find . -type f \( -name '*.gltf' -o -name '*.glb' \) -path '* *' | sed 's|^\./||' | LC_ALL=C sort | head -n 1)
ifneq ($(SPACED),)
$(error batch.mk: paths with spaces are not supported: '$(IN_DIR)/$(SPACED)')
endif

# The programs the PIPELINE runs (every anim-tools name starts with one of these), and their files.
TOOLS := $(sort $(filter anim-% track-% bake-% fk-% ik-%,$(subst |, ,$(PIPELINE))))
ifeq ($(TOOLS),)
$(error batch.mk: PIPELINE names no anim-tools program: $(PIPELINE))
endif
ifneq ($(BIN),)
BIN_DIR := $(abspath $(BIN))
TOOL_FILES := $(wildcard $(addprefix $(BIN_DIR)/,$(TOOLS)))
export PATH := $(BIN_DIR):$(PATH)
else
TOOL_FILES := $(foreach t,$(TOOLS),$(shell command -v $(t) 2>/dev/null))
endif
ifneq ($(words $(TOOL_FILES)),$(words $(TOOLS)))
$(error batch.mk: not every one of $(TOOLS) is in $(if $(BIN),BIN=$(BIN),PATH) (found: $(TOOL_FILES)))
endif

# Assets relative to IN, in a fixed order, and their outputs.
ASSETS := $(shell cd '$(IN_DIR)' && find . -type f \( -name '*.gltf' -o -name '*.glb' \) | sed 's|^\./||' | LC_ALL=C sort)
OUTPUTS := $(addprefix $(OUT_DIR)/,$(addsuffix .glb,$(basename $(ASSETS))))
ifneq ($(words $(sort $(OUTPUTS))),$(words $(ASSETS)))
$(error batch.mk: some NAME.gltf and NAME.glb in IN share a folder, and so an output name)
endif

# The pipeline text as a file whose date changes only with the text, so a new PIPELINE rebuilds all.
PIPELINE_STAMP := $(OUT_DIR)/.pipeline
ifneq ($(file <$(PIPELINE_STAMP)),$(PIPELINE))
$(shell mkdir -p '$(OUT_DIR)')
$(file >$(PIPELINE_STAMP),$(PIPELINE))
endif

DEPENDS := $(TOOL_FILES) $(BATCH_MK) $(PIPELINE_STAMP)

.PHONY: all clean
all: $(OUTPUTS)

# The rule of one asset, one shell: the pipeline in the asset's folder, its last stage writing the
# output with -o (which the tools write to a temporary file and rename into place, so an interrupted
# run leaves no partial output). A failed rule also removes the old output, which would otherwise look
# like the result of the new PIPELINE (make runs the rule again next time).
define run_pipeline
@printf '%s\n' '$@'; [ -d '$(@D)' ] || mkdir -p '$(@D)'; \
[ -s '$<' ] || { printf 'batch.mk: error: %s: empty file\n' '$<' >&2; rm -f '$(abspath $@)'; exit 1; }; \
cd '$(dir $<)' && < '$(notdir $<)' $(PIPELINE) -o '$(abspath $@)' || { rm -f '$(abspath $@)'; exit 1; }
endef

# A .gltf may read files beside it: every non-glTF file of its folder is a prerequisite too.
SIDE_FILES = $(filter-out %.gltf %.glb,$(wildcard $(dir $(IN_DIR)/$*)*.*))

$(OUT_DIR)/%.glb: $(IN_DIR)/%.gltf $$(SIDE_FILES) $(DEPENDS)
	$(run_pipeline)

$(OUT_DIR)/%.glb: $(IN_DIR)/%.glb $(DEPENDS)
	$(run_pipeline)

clean:
	rm -f $(OUTPUTS) '$(PIPELINE_STAMP)'
