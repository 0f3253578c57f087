# Thin wrapper around Meson: `make` builds build/reconbench, `make test` runs the tests.
# Missing dependencies are installed first (as root) or named with the command to run.
BUILD ?= build
MESON_FLAGS ?= --werror

.PHONY: all test deps clean

all: $(BUILD)/build.ninja
	meson compile -C $(BUILD)

$(BUILD)/build.ninja:
	@scripts/check-deps.sh || scripts/install-deps.sh
	meson setup $(BUILD) $(MESON_FLAGS)

deps:
	@scripts/check-deps.sh || scripts/install-deps.sh

test: all
	meson test -C $(BUILD) --print-errorlogs

clean:
	rm -rf $(BUILD)
