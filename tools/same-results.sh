#!/usr/bin/env bash
# Whether two builds track alike: every frame's state, box, confidence,
# score, spread and contrast from the core (lspf-core-eval dump=1) on the
# 8 shipped sequences, dsp none and simd, seeds 1 and 2 (and the after
# build's seed 1 with threads=2 against its threads=1); and lspftracker's
# element messages through gst-launch-1.0 on girl (I420), crossing (BGRx)
# and david (YUY2, decoded), dsp none and simd, seeds 1 and 2.
#   tools/same-results.sh BEFORE_BUILD AFTER_BUILD [OUT_DIR]
# Exits 1 on any difference.  About 4 minutes on 2 cores.
set -u
A=$(realpath "$1"); B=$(realpath "$2"); OUT=${3:-$(mktemp -d)}
cd "$(dirname "$0")/.."
S=$(realpath ../shared/data/sequences 2>/dev/null) || { echo "no ../shared/data/sequences: nothing to compare"; exit 0; }
ALL=$(for s in bag book car crossing david girl panda pedestrian1; do echo "$S/$s"; done)
status=0
mkdir -p "$OUT"
for dsp in none simd; do for seed in 1 2; do
  for b in "$A" "$B"; do
    tag=$([ "$b" = "$A" ] && echo before || echo after)
    "$b/tools/lspf-core-eval" dump=1 dsp=$dsp seed=$seed $ALL > "$OUT/core-$tag-$dsp-$seed.txt"
  done
  if cmp -s "$OUT/core-before-$dsp-$seed.txt" "$OUT/core-after-$dsp-$seed.txt"; then
    echo "core dsp=$dsp seed=$seed: same, $(wc -l < "$OUT/core-after-$dsp-$seed.txt") frames"
  else
    echo "core dsp=$dsp seed=$seed: DIFFERENT"; status=1
  fi
done; done

# The after build with threads (the particles' batches and the filters'
# second thread) against its own single thread: the same frames.
for dsp in none simd; do
  "$B/tools/lspf-core-eval" dump=1 dsp=$dsp seed=1 threads=2 $ALL > "$OUT/core-after-$dsp-1-t2.txt"
  if cmp -s "$OUT/core-after-$dsp-1.txt" "$OUT/core-after-$dsp-1-t2.txt"; then
    echo "core dsp=$dsp seed=1 threads=2: same as threads=1"
  else
    echo "core dsp=$dsp seed=1 threads=2: DIFFERENT from threads=1"; status=1
  fi
done

# The lspftracker messages' fields, without the bus's message numbers.
messages () { # BUILD DSP SEED SOURCE FORMAT BOX
  GST_REGISTRY_1_0="$OUT/registry-$(basename "$1").bin" GST_PLUGIN_PATH="$1/gst" \
    gst-launch-1.0 -m $4 ! videoconvert ! video/x-raw,format=$5 ! \
    lspftracker dsp=$2 seed=$3 $6 ! fakesink 2>&1 | sed -n 's/.*(element): //p'
}
run () { # NAME SOURCE FORMAT BOX
  for dsp in none simd; do for seed in 1 2; do
    messages "$A" $dsp $seed "$2" $3 "$4" > "$OUT/el-before-$1-$dsp-$seed.txt"
    messages "$B" $dsp $seed "$2" $3 "$4" > "$OUT/el-after-$1-$dsp-$seed.txt"
    n=$(wc -l < "$OUT/el-after-$1-$dsp-$seed.txt")
    if [ "$n" -gt 0 ] && cmp -s "$OUT/el-before-$1-$dsp-$seed.txt" "$OUT/el-after-$1-$dsp-$seed.txt"; then
      echo "element $1 dsp=$dsp seed=$seed: same, $n messages"
    else
      echo "element $1 dsp=$dsp seed=$seed: DIFFERENT ($n messages)"; status=1
    fi
  done; done
}
box () { echo "object-initial-x=$1 object-initial-y=$2 object-initial-width=$3 object-initial-height=$4"; }
run girl "multifilesrc location=$S/girl/img/%04d.jpg start-index=1 stop-index=500 caps=image/jpeg,framerate=25/1 ! jpegdec" I420 "$(box 57 21 31 45)"
run crossing "multifilesrc location=$S/crossing/img/%04d.jpg start-index=1 stop-index=120 caps=image/jpeg,framerate=25/1 ! jpegdec" BGRx "$(box 205 151 17 50)"
run david "filesrc location=$S/david/david.mpg ! decodebin" YUY2 "$(box 165 93 51 54)"
exit $status
