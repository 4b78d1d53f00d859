# The two commands of the README. Each installs the missing Debian packages, builds,
# and then runs the demo or the tests.
BUILD ?= build
JOBS ?= 2

.PHONY: demo test build deps

# The demo's exit status 1 means its runs finished but the robot fell or missed a stone
# (every output is written; see output/index.html); only 2 and above fail `make demo`.
demo: build
	./$(BUILD)/stonewalk demo --out output || [ $$? -eq 1 ]
	@echo "demo: open output/index.html"

test: build
	cd $(BUILD) && ctest --output-on-failure -j$(JOBS)

build: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release
	cmake --build $(BUILD) -j$(JOBS)

deps:
	bash .ci/install-deps.sh
