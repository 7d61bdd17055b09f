#!/usr/bin/env bash
# The instructions one frame costs, on armhf (ARMv7 + NEON, the Cortex-A8's
# ISA), arm64 and x86-64, and what they predict for a Cortex-A8 at 1 GHz
# (docs/benchmarks.md, "Per-frame cost on ARM").
#
#   tools/arm-frame-cost.sh      (after tools/check-arm.sh armhf and arm64,
#                                 and a native build in build/)
#
# david's frames (320x240, I420), the paper's 40x80 template on its first
# box, 250 particles: build*/tools/frame-cost tracks frames 1..2 and 1..22;
# the difference of the two counts over 20 is one frame, without startup or
# decoding.  ARM: tools/count-insns.sh (qemu's own block logs, exact per
# class); x86-64: valgrind (cachegrind's instruction count).  Runs are kept
# in ${LSPF_COUNT_DIR:-/var/tmp/lspf-count}; about 20 minutes the first
# time on 2 cores.
set -eu
cd "$(dirname "$0")/.."
DIR=${LSPF_COUNT_DIR:-/var/tmp/lspf-count}
SEQ=${LSPF_SEQ:-../shared/data/sequences/david}
mkdir -p "$DIR"
RAW=$DIR/david-41.i420
if [ ! -s "$RAW" ]; then
  gst-launch-1.0 -q filesrc location="$SEQ/david.mpg" ! decodebin ! \
    videoconvert ! video/x-raw,format=I420,width=320,height=240 ! \
    filesink location="$DIR/david.i420"
  head -c $((115200 * 41)) "$DIR/david.i420" > "$RAW"
fi
ARGS=(--raw "$RAW" --size 320x240 --box 170,80,40,80)

for arch in armhf arm64 x86; do
  for path in simd none; do
    for model in --paper ""; do
      for n in 2 22; do
        out=$DIR/$arch-$path-${model:-default}-$n.txt
        [ -s "$out" ] && continue
        case $arch in
          x86)
            valgrind --tool=cachegrind --cache-sim=no \
              --cachegrind-out-file=/dev/null build/tools/frame-cost \
              "${ARGS[@]}" --frames $n --path $path $model 2>&1 |
              sed -n 's/.*I *refs: *\([0-9,]*\).*/total\t\1/p' | tr -d , \
              > "$out.tmp" ;;
          *)
            bash tools/count-insns.sh $arch build-$arch/tools/frame-cost \
              "${ARGS[@]}" --frames $n --path $path $model > "$out.tmp" 2>&1 ;;
        esac
        mv "$out.tmp" "$out"
      done
    done
  done
done

/usr/bin/python3 - "$DIR" <<'PY'
import sys, os
d = sys.argv[1]

def load(arch, path, model, n):
    c = {}
    for line in open(os.path.join(d, f"{arch}-{path}-{model}-{n}.txt")):
        k, _, v = line.rstrip("\n").rpartition("\t")
        if k and v.isdigit():
            c[k] = int(v)
    return c

def per_frame(arch, path, model):
    a, b = load(arch, path, model, 2), load(arch, path, model, 22)
    return {k: (b.get(k, 0) - a.get(k, 0)) / 20 for k in set(a) | set(b)}

# Cortex-A8 cycles per instruction, low and high, per class (ARM's
# Cortex-A8 TRM, chapter 16: in-order dual issue; NEON's 64-bit datapath
# takes two cycles for most 128-bit operations; VFPLite is not pipelined,
# ~9-12 cycles an add or multiply and ~20-30 a divide or square root;
# moves from VFP/NEON to core registers stall ~20 cycles; a mispredicted
# branch costs 13 cycles, taken here as 2-10% of branches).
A8 = {
    "integer": (0.6, 1.0), "load-store": (0.6, 1.0),
    "branch": (1 + 0.02 * 13, 1 + 0.10 * 13), "multiply/divide": (1, 3),
    "neon 128-bit": (1, 2), "neon 64-bit": (0.5, 1),
    "neon/vfp load-store": (1, 2), "vfp scalar arith": (9, 12),
    "vfp div/sqrt": (20, 30), "core<->vfp/neon move": (10, 20),
}
MEM = (1.0, 1.3)  # cache misses: none to +30%

models = [("--paper", "the paper's tracker"),
          ("default", "defaults (2x2 grid, edges, both filters)")]
print("| path | model | x86-64 | arm64 | armhf | Cortex-A8 estimate, 1 GHz |")
print("|---|---|---:|---:|---:|---:|")
for path in ("none", "simd"):
    for m, label in models:
        x = per_frame("x86", path, m)["total"]
        a64 = per_frame("arm64", path, m)["total"]
        hf = per_frame("armhf", path, m)
        lo = sum(v * A8[k][0] for k, v in hf.items() if k in A8) * MEM[0]
        hi = sum(v * A8[k][1] for k, v in hf.items() if k in A8) * MEM[1]
        print(f"| {path} | {label} | {x/1e6:.2f} M | {a64/1e6:.2f} M | "
              f"{hf['total']/1e6:.2f} M | {lo/1e6:.1f}-{hi/1e6:.1f} ms |")
print()
print("armhf instructions per frame by class (millions):")
print()
keys = ["integer", "load-store", "branch", "multiply/divide", "neon 128-bit",
        "neon 64-bit", "neon/vfp load-store", "vfp scalar arith",
        "vfp div/sqrt", "core<->vfp/neon move"]
print("| path | model | " + " | ".join(keys) + " |")
print("|---|---|" + "---:|" * len(keys))
for path in ("none", "simd"):
    for m, label in models:
        hf = per_frame("armhf", path, m)
        print(f"| {path} | {label} | " +
              " | ".join(f"{hf.get(k, 0)/1e6:.3f}" for k in keys) + " |")
PY
