#!/bin/sh
# gst-lspf: the examples as a user runs them.
#
#   test-examples.sh PROGRAM...    (each: examples/track or "python3 track.py")
#
# For each: --test-source --headless --frames 10 prints 10 boxes and exits
# 0; a file that does not exist exits 1 with the pipeline's error; a bad
# argument exits 2.  This build's plugin, system plugins for the rest
# (videotestsrc, identity, uridecodebin), a registry of its own.
#
# SPDX-License-Identifier: LGPL-2.1-or-later
set -u
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export GST_REGISTRY_1_0="$tmp/registry.bin"
fail=0

check () {
  # check NAME WANT_RC COMMAND...: runs it, compares the exit status
  name=$1 want=$2
  shift 2
  "$@" > "$tmp/out" 2> "$tmp/err"
  rc=$?
  if [ "$rc" != "$want" ]; then
    echo "FAIL: $name: exit $rc, want $want: $*"
    cat "$tmp/out" "$tmp/err"
    fail=1
    return 1
  fi
  return 0
}

for prog in "$@"; do
  # shellcheck disable=SC2086  # "python3 track.py" is two words
  if check "$prog ok" 0 $prog --test-source --headless --frames 10; then
    n=$(grep -c ' tracking$' "$tmp/out")
    if [ "$n" != 10 ]; then
      echo "FAIL: $prog --frames 10 printed $n tracked boxes, want 10"
      cat "$tmp/out"
      fail=1
    fi
  fi
  if check "$prog bad location" 1 $prog --headless "$tmp/no-such-file.mp4"; then
    grep -q 'error' "$tmp/err" ||
      { echo "FAIL: $prog: no error printed for a missing file"; fail=1; }
  fi
  check "$prog bad argument" 2 $prog --headless --frames -1 --test-source
done
[ $fail = 0 ] && echo "examples: all checks passed"
exit $fail
