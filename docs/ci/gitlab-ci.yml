# stonewalk in GitLab CI: install the Debian packages, build, run a suite, compare the
# render goldens, publish junit.xml and keep the videos, reports and diffs.
# Copy to .gitlab-ci.yml to use it.
stonewalk-suite:
  image: debian:bookworm
  script:
    - bash .ci/install-deps.sh
    - cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
    - cmake --build build -j2 --target stonewalk render_fixture
    # Both checks run; the job fails afterwards if either did.
    - status=0
    - build/stonewalk suite demo --out suite --jobs 2 || status=1
    - build/tests/render/render_fixture fixture
    - build/stonewalk snapshot fixture --compare tests/golden/snapshots --out snapshot-diff || status=1
    - exit $status
  artifacts:
    when: always
    paths:
      - suite/
      - snapshot-diff/
    reports:
      junit: suite/junit.xml
