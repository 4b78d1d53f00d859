# stonewalk in GitHub Actions: install the Debian packages, build, run a suite, compare
# the render goldens, publish junit.xml and keep the videos, reports and diffs.
# Copy to .github/workflows/stonewalk.yml to use it.
name: stonewalk suite
on: [push, pull_request]
permissions:
  contents: read
  checks: write   # the junit.xml report

jobs:
  suite:
    runs-on: ubuntu-latest
    container: debian:bookworm
    steps:
      - uses: actions/checkout@v4
      - name: Install
        run: bash .ci/install-deps.sh
      - name: Build
        run: |
          cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
          cmake --build build -j2 --target stonewalk render_fixture
      - name: Suite
        # Exit 1 when a run failed: the job fails, and the steps below still run.
        run: build/stonewalk suite demo --out suite --jobs 2
      - name: Snapshots against the goldens
        if: success() || failure()
        run: |
          build/tests/render/render_fixture fixture
          build/stonewalk snapshot fixture --compare tests/golden/snapshots --out snapshot-diff
      - name: Publish junit.xml
        if: success() || failure()
        uses: mikepenz/action-junit-report@v4
        with:
          report_paths: suite/junit.xml
      - name: Upload videos, reports and diffs
        if: success() || failure()
        uses: actions/upload-artifact@v4
        with:
          name: stonewalk-suite
          path: |
            suite/
            snapshot-diff/
