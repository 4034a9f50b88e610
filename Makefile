# The two commands of the README. Each installs what is missing, builds, then runs.
BUILD ?= build
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 60
JOBS ?= $(shell nproc)

.PHONY: run test build setup fuzz bench clean

setup:
	@bash scripts/setup

build: setup
	@cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo > $(BUILD).configure.log 2>&1 || { cat $(BUILD).configure.log; exit 1; }
	@cmake --build $(BUILD) -j $(JOBS)

# The demo: checks each bundled scene, then runs the paper's Extended Example (Izzy tells Otto
# and Elli a joke) headless for 20 stage seconds and prints its trace (docs/TRACE.md).
run: build
	@for scene in examples/*.improv; do printf '%s: ' "$$scene"; $(BUILD)/improv check "$$scene" || exit 1; done
	@echo
	@$(BUILD)/improv run examples/joke.improv --seconds 20

test: build fuzz
	@ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

# The front end under libFuzzer with AddressSanitizer and UndefinedBehaviorSanitizer, for a
# bounded time, starting from the paper's examples.
fuzz: setup
	@CXX=clang++ cmake -S . -B $(FUZZ_BUILD) -G Ninja -DIMPROV_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo > $(FUZZ_BUILD).configure.log 2>&1 || { cat $(FUZZ_BUILD).configure.log; exit 1; }
	@cmake --build $(FUZZ_BUILD) -j $(JOBS)
	@mkdir -p $(FUZZ_BUILD)/corpus
	@$(FUZZ_BUILD)/fuzz/front_end_fuzzer $(FUZZ_BUILD)/corpus tests/lang/paper examples \
	  -max_total_time=$(FUZZ_SECONDS) -max_len=4096 -timeout=10 -print_final_stats=1 \
	  > $(FUZZ_BUILD)/fuzz.log 2>&1 || { tail -80 $(FUZZ_BUILD)/fuzz.log; exit 1; }
	@grep -E '^stat::number_of_executed_units' $(FUZZ_BUILD)/fuzz.log | sed 's/^/fuzz: /'

bench: build
	@$(BUILD)/bench/improv_bench

clean:
	rm -rf $(BUILD) $(FUZZ_BUILD) $(BUILD).configure.log $(FUZZ_BUILD).configure.log
