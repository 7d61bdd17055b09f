#!/usr/bin/env bash
# Sanitizer runs (docs/reliability.md).
#   tools/sanitize.sh asan   the whole test suite built with clang and
#                            AddressSanitizer + UndefinedBehaviorSanitizer
#                            (build-asan; SAN_BUILD to use another dir)
#   tools/sanitize.sh tsan   the concurrency tests under ThreadSanitizer
#                            (build-tsan): the element's, and the core's
#                            tracker test (its threads parameter)
#   tools/sanitize.sh leaks  the element and stress tests under GStreamer's
#                            leaks tracer, then valgrind memcheck (build)
# Extra arguments go to meson test.  Installs clang if missing.
set -eu
cd "$(dirname "$0")/.."
mode=${1:-asan}
[ $# -gt 0 ] && shift

need_clang () {
  if ! command -v clang >/dev/null || \
      ! ls /usr/lib/llvm-*/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a >/dev/null 2>&1; then
    SUDO=; [ "$(id -u)" -eq 0 ] || SUDO=sudo
    echo "Installing: clang libclang-rt-14-dev"
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends clang libclang-rt-14-dev >/dev/null
  fi
}

# GLib and GStreamer keep some allocations for the life of the process on
# purpose: leaks are checked by the leaks tracer and valgrind instead.
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# Scan the plugin in this process: the scanner helper is not instrumented.
export GST_REGISTRY_FORK=no

case "$mode" in
  asan)
    need_clang
    B=${SAN_BUILD:-build-asan}
    if [ ! -f "$B/build.ninja" ]; then
      # -fno-sanitize=function in C++: clang 14 makes the simd kernels call
      # __ubsan_handle_function_type_mismatch_v1, which only the C++ UBSan
      # runtime has; the C test programs link the C one, and could not
      # load the plugin.
      CC=clang CXX=clang++ meson setup "$B" -Dgst=enabled \
        -Db_sanitize=address,undefined -Db_lundef=false \
        -Dcpp_args=-fno-sanitize=function >/dev/null
    fi
    ninja -C "$B"
    # accuracy measures the tracker, not memory safety: too slow here
    meson test -C "$B" --no-rebuild --print-errorlogs --num-processes 2 \
      --no-suite accuracy --timeout-multiplier 3 "$@"
    # The GStreamer-free core keeps nothing for the life of the process:
    # its tests and its fuzz corpus again, with leak detection.
    if [ $# -eq 0 ]; then
      ASAN_OPTIONS=${ASAN_OPTIONS/detect_leaks=0/detect_leaks=1} \
        meson test -C "$B" --no-rebuild --print-errorlogs --num-processes 2 \
        --suite core --timeout-multiplier 3
      ASAN_OPTIONS=${ASAN_OPTIONS/detect_leaks=0/detect_leaks=1} \
        meson test -C "$B" --no-rebuild --print-errorlogs \
        --timeout-multiplier 3 fuzz-core-corpus
    fi
    ;;
  tsan)
    need_clang
    B=${SAN_BUILD:-build-tsan}
    if [ ! -f "$B/build.ninja" ]; then
      CC=clang CXX=clang++ meson setup "$B" -Dgst=enabled \
        -Db_sanitize=thread -Db_lundef=false >/dev/null
    fi
    ninja -C "$B" tests/stress/test-stress tests/core/test-tracker \
      gst/libgstlspf.so
    unset ASAN_OPTIONS
    # lock-order reports come from GStreamer's own (uninstrumented) locks
    export TSAN_OPTIONS="halt_on_error=1 detect_deadlocks=0 report_signal_unsafe=0 suppressions=$PWD/tests/stress/tsan.supp"
    export G_SLICE=always-malloc
    # gst-check forks each test: keep it in one process for TSan
    GST_CHECKS=test_concurrency,test_concurrency_targets,test_parallel_instances CK_FORK=no \
      meson test -C "$B" --no-rebuild --print-errorlogs --timeout-multiplier 3 stress tracker "$@"
    ;;
  leaks)
    B=${SAN_BUILD:-build}
    BUILD=$B bash tools/build.sh >/dev/null
    unset ASAN_OPTIONS UBSAN_OPTIONS
    logs=$PWD/$B/meson-logs/leaks
    rm -rf "$logs" && mkdir -p "$logs/tracers"
    # the tests run without system plugins: give them the tracers alone
    coretracers=$(pkg-config --variable=pluginsdir gstreamer-1.0)/libgstcoretracers.so
    ln -sf "$coretracers" "$logs/tracers/"
    # gst-check calls gst_deinit() at exit, where the tracer reports (and
    # warns, which gst-check makes fatal); CK_FORK=no: one process.
    GST_PLUGIN_PATH_1_0="$PWD/$B/gst:$logs/tracers" \
      GST_TRACERS=leaks GST_DEBUG=GST_TRACER:7 GST_DEBUG_NO_COLOR=1 \
      GST_DEBUG_FILE="$logs/%p.log" CK_FORK=no \
      meson test -C "$B" --no-rebuild --print-errorlogs lspftracker lspftracker-targets stress \
      "$@"
    n=$(cat "$logs"/*.log | grep -c 'object-alive, type-name=(string)[A-Za-z]' || true)
    t=$(cat "$logs"/*.log | grep -c 'GST_TRACER' || true)
    echo "leaks tracer: $n objects alive at exit ($t tracer lines in $logs)"
    [ "$t" -gt 0 ] && [ "$n" -eq 0 ]
    if command -v valgrind >/dev/null; then
      # valgrind: definite leaks only (uninitialised reads: the valgrind
      # mode); GLib's slice allocator off
      G_SLICE=always-malloc G_DEBUG=gc-friendly CK_FORK=no \
        meson test -C "$B" --no-rebuild --print-errorlogs \
        --wrapper "valgrind --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite --show-leak-kinds=definite --undef-value-errors=no --suppressions=$PWD/tests/stress/gst.supp -q" \
        --timeout-multiplier 10 lspftracker lspftracker-targets stress
    fi
    ;;
  *)
    echo "usage: $0 asan|tsan|leaks [meson test arguments]" >&2
    exit 2
    ;;
esac
