#!/usr/bin/env bash
# Fuzzes the scenario parser (ParseScenario) and the run-directory readers (ReadCsv,
# ReadJson) with libFuzzer under ASan+UBSan, for a bounded time per target.
#
#   .ci/fuzz.sh                 # 60 s per target, build in build-fuzz/
#   FUZZ_SECONDS=600 .ci/fuzz.sh
#
# Needs clang and libFuzzer: the Debian packages clang-14 and libclang-rt-14-dev are
# installed with apt-get when missing (as root, or with sudo). Seeds are
# tests/corpus/; inputs that reach new code go to build-fuzz/fuzz-corpus/<target>/.
# A crash is written to build-fuzz/fuzz-artifacts/<target>/ and the script exits 1:
# fix it, then copy the file into tests/corpus/fuzz/<target>/ so ctest's
# fuzz_replay.<target> keeps it fixed.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
seconds=${FUZZ_SECONDS:-60}
build=${FUZZ_BUILD_DIR:-$root/build-fuzz}
targets=(scenario csv json)

missing=()
for p in clang-14 libclang-rt-14-dev; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "fuzz: installing ${missing[*]}"
  sudo=()
  if [[ $(id -u) -ne 0 ]]; then sudo=(sudo); fi
  "${sudo[@]}" apt-get update -qq
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}"
fi
launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi

mkdir -p "$build"
cmake -S "$root" -B "$build" -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSTONEWALK_SANITIZE=ON -DSTONEWALK_FUZZ=ON \
  "${launcher[@]}" >"$build/configure.log" 2>&1 || { cat "$build/configure.log" >&2; exit 3; }
cmake --build "$build" -j2 --target "${targets[@]/%/_fuzzer}"

declare -A seeds=(
  [scenario]="$root/tests/corpus/scenario $root/tests/corpus/fuzz/scenario $root/assets/scenarios"
  [csv]="$root/tests/corpus/fuzz/csv"
  [json]="$root/tests/corpus/fuzz/json"
)
declare -A dicts=([scenario]=toml.dict [csv]=csv.dict [json]=json.dict)

failed=()
for t in "${targets[@]}"; do
  work="$build/fuzz-corpus/$t"
  artifacts="$build/fuzz-artifacts/$t"
  mkdir -p "$work" "$artifacts"
  echo "fuzz: $t for ${seconds} s"
  # shellcheck disable=SC2086  # the seed list is split on purpose
  if ! "$build/tests/fuzz/${t}_fuzzer" -max_total_time="$seconds" -timeout=10 \
      -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
      -dict="$root/tests/fuzz/${dicts[$t]}" -artifact_prefix="$artifacts/" \
      "$work" ${seeds[$t]} 2>"$build/fuzz-$t.log"; then
    failed+=("$t")
    grep -E "ERROR|property violated|SUMMARY" "$build/fuzz-$t.log" | head -5 >&2 || true
  fi
  grep -E "^stat::number_of_executed_units|^#[0-9]+ *DONE" "$build/fuzz-$t.log" | tail -2 || true
done

if ((${#failed[@]})); then
  echo "fuzz: crashes in ${failed[*]}; inputs in $build/fuzz-artifacts/" >&2
  exit 1
fi
echo "fuzz: ${targets[*]}: no crash in ${seconds} s each"
