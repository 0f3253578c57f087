# Thin wrapper around Meson: `make` builds build/reconbench, `make test` runs the tests,
# `make bench` runs the study into results/, `make bench-quick` a reduced one.
# Missing dependencies are installed first (as root) or named with the command to run.
BUILD ?= build
MESON_FLAGS ?= --werror

VENV = $(BUILD)/venv
PYTHON ?= python3

.PHONY: all test test-other-cpu test-sanitize test-fp32 test-oclgrind test-strict test-slurm fuzz deps clean bench bench-quick

all: $(BUILD)/build.ninja
	meson compile -C $(BUILD)

$(BUILD)/build.ninja:
	@scripts/check-deps.sh || scripts/install-deps.sh
	meson setup $(BUILD) $(MESON_FLAGS)

deps:
	@scripts/check-deps.sh || scripts/install-deps.sh

test: all $(VENV)/.installed
	meson test -C $(BUILD) --print-errorlogs

# make test and make bench-quick as a machine with an older CPU runs them (scripts/other-cpu.sh:
# numpy's dispatch, OpenBLAS and PoCL's kernels one instruction set below this CPU's), so that
# results committed on one CPU are seen to pass on another before they land. TESTS names some
# tests of tests/meson.build: those alone, without bench-quick (default: every test, then it).
OTHER_CPU = $(shell sh scripts/other-cpu.sh)
TESTS ?=
test-other-cpu: all $(VENV)/.installed
	@echo "make test-other-cpu: $(if $(OTHER_CPU),$(OTHER_CPU),no older CPU to act: this CPU's own)"
	env $(OTHER_CPU) meson test -C $(BUILD) --print-errorlogs $(TESTS)
	$(if $(TESTS),,env $(OTHER_CPU) $(MAKE) bench-quick)

# The same tests built with AddressSanitizer and UndefinedBehaviorSanitizer, in
# $(BUILD)/sanitize: any report (a leak included) fails the test that made it.
test-sanitize: deps $(VENV)/.installed
	[ -f $(BUILD)/sanitize/build.ninja ] || meson setup $(BUILD)/sanitize $(MESON_FLAGS) \
		-Db_sanitize=address,undefined -Dc_args=-fno-sanitize-recover=all
	ASAN_OPTIONS=detect_leaks=1 meson test -C $(BUILD)/sanitize --print-errorlogs

# The tests as on a device without cl_khr_fp64: every kernel in float (RECONBENCH_NO_FP64=1).
test-fp32: all $(VENV)/.installed
	RECONBENCH_NO_FP64=1 meson test -C $(BUILD) --print-errorlogs

# Every kernel, at small sizes, through Oclgrind's simulator with its memory, data-race and API
# checks (package oclgrind, installed as for make test): any report fails (tests/check_kernels.py).
test-oclgrind: all
	@scripts/check-deps.sh oclgrind || scripts/install-deps.sh oclgrind
	$(PYTHON) tests/check_kernels.py oclgrind $(BUILD)/reconbench $(BUILD)

# Every program the same runs build, compiled offline by clang's OpenCL front end with
# -Werror -Wall -Wextra: as OpenCL C 1.2, and as 3.0 without fp64 and images (package clang).
test-strict: all
	@scripts/check-deps.sh strict || scripts/install-deps.sh strict
	$(PYTHON) tests/check_kernels.py strict $(BUILD)/reconbench

# The libFuzzer targets of tests/fuzz (clang, with ASan and UBSan), each run for
# FUZZ_SECONDS over its seed corpus; new inputs go to $(BUILD)/fuzz/corpus-NAME, not the tree.
# Needs clang, its sanitizer runtime (libclang-rt-N-dev) and libomp-dev, installed as for make test.
FUZZ_SECONDS ?= 30
FUZZ_TARGETS = spec points study raw nrrd
fuzz: deps
	@scripts/check-deps.sh fuzz || scripts/install-deps.sh fuzz
	[ -f $(BUILD)/fuzz/build.ninja ] || CC=clang meson setup $(BUILD)/fuzz $(MESON_FLAGS) \
		-Dfuzz=true -Db_sanitize=address,undefined -Db_lundef=false \
		-Dc_args=-fno-sanitize-recover=all
	meson compile -C $(BUILD)/fuzz
	for t in $(FUZZ_TARGETS); do \
		log=$(BUILD)/fuzz/fuzz_$$t.log; mkdir -p $(BUILD)/fuzz/corpus-$$t; \
		if ! $(BUILD)/fuzz/tests/fuzz/fuzz_$$t -max_total_time=$(FUZZ_SECONDS) -max_len=4096 \
			-print_final_stats=1 -artifact_prefix=$(BUILD)/fuzz/ \
			$(BUILD)/fuzz/corpus-$$t tests/fuzz/corpus/$$t > $$log 2>&1; then \
			cat $$log; echo "fuzz_$$t: failed, input saved in $(BUILD)/fuzz/ (log above)"; exit 1; \
		fi; \
		echo "fuzz_$$t: $$(grep -h -E 'stat::number_of_executed_units' $$log) in $(FUZZ_SECONDS) s"; \
	done

# The plots' and the scipy baseline's Python packages, pinned, in a virtual environment under build/.
$(VENV)/.installed: bench/requirements.txt
	$(PYTHON) -m venv $(VENV)
	$(VENV)/bin/pip install -q -r bench/requirements.txt
	touch $@

# The whole study into results/ (commit it), then the performance run, summary, plots and README.
# The performance run (perf-timings.csv, then perf.csv): the probe kernels of a filter of every
# separable family, their bound kernels, the machine's peaks and the baselines (bench/baseline_omp.c,
# bench/baseline_scipy.py), every entry in the same interleaved rounds, at 2^18 points as the
# study's probe line (at 2^20 ten filters' 9 rounds would be four times the budget: the double
# `openmp` loop is most of a round).
PERF_FILTERS = --filter tent --filter catmull-rom --filter gauss --filter cosbell --filter wsinc:r=4 \
	--filter passband:n=5,fm=0.3 --filter bspline --filter omoms --filter lanczos3 --filter spline36
PERF_JOBS = --job probe --job probe-value --job probe-loads --job probe-value-loads --job probe-arith \
	--job probe-value-arith --job peak-flops --job peak-gather --job peak-load-cached --job peak-bandwidth
BASELINES = --baseline $(BUILD)/bench/baseline-omp \
	--baseline "$(VENV)/bin/python bench/baseline_scipy.py $(BUILD)/reconbench"

# make bench keeps within BENCH_BUDGET_S seconds (13.5 min: room below 15 for the rounds a slower
# machine runs past its time lines' budgets, at least 3 a line, and its slower other lines): the
# performance run gets PERF_BUDGET_S, the report about REPORT_S, and the study the rest, which its
# time lines share (reconbench bench --budget-s) once its other lines are done.
BENCH_BUDGET_S ?= 810
PERF_BUDGET_S ?= 100
REPORT_S = 30
STUDY_BUDGET_S = $(shell expr $(BENCH_BUDGET_S) - $(PERF_BUDGET_S) - $(REPORT_S))

bench: all $(VENV)/.installed
	@echo "make bench: expected at most about $(BENCH_BUDGET_S) s: the study $(STUDY_BUDGET_S) s" \
		"(bench/study.txt, its estimate below), the performance run $(PERF_BUDGET_S) s, the report" \
		"about $(REPORT_S) s"
	$(BUILD)/reconbench bench bench/study.txt -o results --budget-s $(STUDY_BUDGET_S)
	@echo "make bench: the study done at $$(( $$(date +%s) - $(shell date +%s) )) s; the performance" \
		"run, about $(PERF_BUDGET_S) s, and the report, about $(REPORT_S) s, left"
	$(BUILD)/reconbench time $(PERF_JOBS) $(PERF_FILTERS) $(BASELINES) --points 262144 --runs 9 \
		--budget-s $(PERF_BUDGET_S) -o results/perf-timings.csv
	$(VENV)/bin/python bench/report.py results --reconbench $(BUILD)/reconbench --readme README.md
	@echo "make bench: $$(( $$(date +%s) - $(shell date +%s) )) s in all (budget $(BENCH_BUDGET_S) s)"

# The Slurm example of docs/checks.md on a one-node Slurm started here (root; packages slurmctld
# slurmd slurm-client munge, installed as for make test): the quick study as a two-share job
# array, then the merge job, against a plain run (tests/check_slurm.py).
test-slurm: all $(VENV)/.installed
	@scripts/check-deps.sh slurm || scripts/install-deps.sh slurm
	python3 tests/check_slurm.py $(BUILD)/reconbench

# A reduced study in under a minute, into build/results-quick/; results/ stays as it is.
bench-quick: all $(VENV)/.installed
	rm -rf $(BUILD)/results-quick
	$(BUILD)/reconbench bench bench/study-quick.txt -o $(BUILD)/results-quick
	$(BUILD)/reconbench time $(PERF_JOBS) $(PERF_FILTERS) $(BASELINES) --points 65536 --runs 3 \
		--budget-s 5 -o $(BUILD)/results-quick/perf-timings.csv
	$(VENV)/bin/python bench/report.py $(BUILD)/results-quick --reconbench $(BUILD)/reconbench

clean:
	rm -rf $(BUILD)
