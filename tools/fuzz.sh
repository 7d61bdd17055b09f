#!/usr/bin/env bash
# libFuzzer runs of the fuzz targets in tests/fuzz (docs/reliability.md).
#   tools/fuzz.sh [SECONDS [TARGET...]]
# Builds build-fuzz (FUZZ_BUILD) with clang, ASan, UBSan and coverage,
# then runs each target (default: fuzz-core fuzz-element) for SECONDS
# (default 60) on a scratch copy of tests/fuzz/corpus/<target>.  A crash
# leaves its input in build-fuzz/fuzz-artifacts/ and fails the script.
# With FUZZ_RUNS=N each target instead runs N inputs from a fixed seed, so
# that a run (CI's) repeats exactly rather than depending on the speed of
# the machine.
# Installs clang and libclang-rt-14-dev if missing.
set -eu
cd "$(dirname "$0")/.."
secs=${1:-60}
[ $# -gt 0 ] && shift
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(fuzz-core fuzz-element)
B=${FUZZ_BUILD:-build-fuzz}

if ! command -v clang >/dev/null || \
    ! ls /usr/lib/llvm-*/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a >/dev/null 2>&1; then
  SUDO=; [ "$(id -u)" -eq 0 ] || SUDO=sudo
  echo "Installing: clang libclang-rt-14-dev"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq \
    --no-install-recommends clang libclang-rt-14-dev >/dev/null
fi

# -fno-sanitize=function in C++, as tools/sanitize.sh says why: without it
# the C test programs that check.sh runs on this build cannot load the
# plugin.
if [ ! -f "$B/build.ninja" ]; then
  CC=clang CXX=clang++ meson setup "$B" -Dgst=enabled \
    -Db_sanitize=address,undefined -Db_lundef=false \
    -Dc_args=-fsanitize=fuzzer-no-link \
    "-Dcpp_args=-fsanitize=fuzzer-no-link -fno-sanitize=function" \
    >/dev/null
fi
ninja -C "$B" $(printf 'tests/fuzz/%s ' "${targets[@]}")

export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
mkdir -p "$B/fuzz-artifacts"
for t in "${targets[@]}"; do
  corpus=tests/fuzz/corpus/${t#fuzz-}
  work=$B/fuzz-work/$t
  mkdir -p "$work"
  if [ -n "${FUZZ_RUNS:-}" ]; then
    budget=(-runs="$FUZZ_RUNS" -seed=1)
    echo "== $t: $FUZZ_RUNS runs, seed 1"
  else
    budget=(-max_total_time="$secs")
    echo "== $t: $secs s"
  fi
  # new inputs go to the scratch dir; the repository's corpus is read only
  # a seeded run starts from the corpus alone, so it repeats exactly
  [ -n "${FUZZ_RUNS:-}" ] && rm -rf "$work" && mkdir -p "$work"
  "$B/tests/fuzz/$t" "${budget[@]}" -timeout=30 -rss_limit_mb=3072 \
    -max_len=4096 -print_final_stats=1 \
    -artifact_prefix="$B/fuzz-artifacts/$t-" "$work" "$corpus" \
    > "$B/fuzz-artifacts/$t.log" 2>&1 || {
      tail -60 "$B/fuzz-artifacts/$t.log"
      echo "$t: FAILED, input in $B/fuzz-artifacts/"
      exit 1
    }
  grep -E 'stat::number_of_executed_units|stat::new_units_added|cov:' \
    "$B/fuzz-artifacts/$t.log" | tail -3
done
