# The two commands of the README. Each installs what is missing, builds, then runs.
BUILD ?= build
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 30
JOBS ?= $(shell nproc)
PORT ?= 8080

.PHONY: run test build setup fuzz bench clean

setup:
	@bash scripts/setup

build: setup
	@cmake -S . -B $(BUILD) -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo > $(BUILD).configure.log 2>&1 || { cat $(BUILD).configure.log; exit 1; }
	@cmake --build $(BUILD) -j $(JOBS)

# The demo: checks each bundled scene, then serves the paper's Extended Example — Izzy tells
# Otto and Elli a joke — in real time: open the URL it prints. Ctrl-C stops it. (For the same
# scene headless, as a trace: build/improv run examples/joke.improv.)
run: build
	@for scene in examples/*.improv; do printf '%s: ' "$$scene"; $(BUILD)/improv check "$$scene" || exit 1; done
	@echo
	@$(BUILD)/improv serve examples/joke.improv --port $(PORT)

test: build fuzz
	@ctest --test-dir $(BUILD) --output-on-failure -j $(JOBS)

# The parsers and the engines under libFuzzer with AddressSanitizer and UndefinedBehaviorSanitizer,
# for a bounded time each: the front end (any bytes as a scene; whatever parses must round-trip
# through the printer) and the stage (whatever loads runs for a second, directed by the same
# bytes as directives), from the paper's examples and the bundled scenes; then the viewer
# server's HTTP requests and its clients' messages, the C client's reader of events, and a body
# node's reading of the stage's bucket, the language server's input (framing, JSON-RPC, every
# request), and the readers of motion and model files (BVH, glTF), from the seeds in fuzz/corpus/.
FUZZ_SEEDS_front_end_fuzzer = tests/lang/paper examples
FUZZ_SEEDS_stage_fuzzer = tests/lang/paper examples
FUZZ_SEEDS_http_fuzzer = fuzz/corpus/http
FUZZ_SEEDS_messages_fuzzer = fuzz/corpus/messages
FUZZ_SEEDS_client_event_fuzzer = fuzz/corpus/client_event
FUZZ_SEEDS_stage_keys_fuzzer = fuzz/corpus/stage_keys
FUZZ_SEEDS_lsp_fuzzer = fuzz/corpus/lsp
FUZZ_SEEDS_bvh_fuzzer = fuzz/corpus/bvh
FUZZ_SEEDS_gltf_fuzzer = fuzz/corpus/gltf
FUZZ_TARGETS = front_end_fuzzer stage_fuzzer http_fuzzer messages_fuzzer client_event_fuzzer \
  stage_keys_fuzzer lsp_fuzzer bvh_fuzzer gltf_fuzzer

fuzz: setup
	@CC=clang CXX=clang++ cmake -S . -B $(FUZZ_BUILD) -G Ninja -DIMPROV_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo > $(FUZZ_BUILD).configure.log 2>&1 || { cat $(FUZZ_BUILD).configure.log; exit 1; }
	@cmake --build $(FUZZ_BUILD) -j $(JOBS)
	@$(foreach target,$(FUZZ_TARGETS), \
	  mkdir -p $(FUZZ_BUILD)/corpus-$(target) && \
	  { $(FUZZ_BUILD)/fuzz/$(target) $(FUZZ_BUILD)/corpus-$(target) $(FUZZ_SEEDS_$(target)) \
	    -max_total_time=$(FUZZ_SECONDS) -max_len=4096 -timeout=10 -print_final_stats=1 \
	    -artifact_prefix=$(FUZZ_BUILD)/$(target)- > $(FUZZ_BUILD)/$(target).log 2>&1 \
	    || { tail -80 $(FUZZ_BUILD)/$(target).log; exit 1; }; } && \
	  grep -E '^stat::number_of_executed_units' $(FUZZ_BUILD)/$(target).log | sed "s/^/fuzz $(target): /" &&) true

bench: build
	@$(BUILD)/bench/improv_bench
	@node bench/page/frame_rate.mjs $(BUILD)/improv

clean:
	rm -rf $(BUILD) $(FUZZ_BUILD) $(BUILD).configure.log $(FUZZ_BUILD).configure.log
