# The two commands of the README. Each installs the missing Debian packages, builds,
# and then runs the demo or the tests.
BUILD ?= build
JOBS ?= 2

.PHONY: demo test build deps

demo: build
	./$(BUILD)/stonewalk demo --out output

test: build
	cd $(BUILD) && ctest --output-on-failure -j$(JOBS)

build: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release
	cmake --build $(BUILD) -j$(JOBS)

deps:
	bash .ci/install-deps.sh
