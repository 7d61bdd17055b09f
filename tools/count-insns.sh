#!/usr/bin/env bash
# Counts the guest instructions a program executes under qemu-user, by
# class, from qemu's own logs: each translated block's instructions
# (-d in_asm) times the times it ran (-d exec, with nochain so that every
# run of a block is logged).  The counts are exact for the code qemu ran
# (the ISA and the compiler's code for it), not a timing: docs/benchmarks.md
# turns them into an estimate.
#
#   tools/count-insns.sh arm64|armhf PROGRAM [ARGS...]
#
# Uses the sysroot of tools/check-arm.sh (LSPF_ARM_CACHE, default
# /var/tmp/lspf-arm).  Prints one line "class count" per class and the
# total; the program's own output goes to stderr.
set -eu
ARCH=$1
shift
case "$ARCH" in
  arm64) QEMU=qemu-aarch64-static ;;
  armhf) QEMU=qemu-arm-static ;;
  *) echo "usage: $0 arm64|armhf PROGRAM [ARGS...]" >&2; exit 2 ;;
esac
SYSROOT=${LSPF_ARM_CACHE:-/var/tmp/lspf-arm}/$ARCH/sysroot
[ -d "$SYSROOT" ] || { echo "no sysroot at $SYSROOT: run tools/check-arm.sh $ARCH" >&2; exit 1; }

# The log goes to fd 3, a pipe into awk; the program's stdout to stderr.
{ "$QEMU" -L "$SYSROOT" -d in_asm,exec,nochain -D /dev/fd/3 "$@" 3>&1 1>&2 |
  awk -v arch="$ARCH" '
function classify(line,   n, f, i, m, ops) {
  # "0x00010340:  f04f 0b00  mov.w    fp, #0": skip the encoding
  n = split(line, f, /[ \t]+/)
  for (i = 2; i <= n && f[i] ~ /^[0-9a-f]+$/ && (length(f[i]) == 4 || length(f[i]) == 8); i++)
    ;
  m = f[i]
  ops = ""
  for (i++; i <= n; i++) ops = ops " " f[i]
  if (arch == "armhf") {
    if (m ~ /^v/) {
      if (m ~ /^v(ld|st)/ || m ~ /^vpush|^vpop/) return "neon/vfp load-store"
      if (m ~ /^vmov|^vmrs|^vmsr/ && ops ~ /(^| )r[0-9]|sp|lr|fp|ip|sl/) return "core<->vfp/neon move"
      if (ops ~ /q[0-9]/) return "neon 128-bit"
      if (m ~ /\.f(32|64)/ && ops !~ /q[0-9]/ && m !~ /^vcvt/ || m ~ /^v(div|sqrt)/) {
        if (m ~ /^v(div|sqrt)/) return "vfp div/sqrt"
        if (ops ~ /(^| )s[0-9]/ || m ~ /\.f64/) return "vfp scalar arith"
      }
      if (m ~ /^vcvt/ && ops !~ /[qd][0-9]+, [qd][0-9]+/ ) return "vfp scalar arith"
      return "neon 64-bit"
    }
  } else {
    if (ops ~ /v[0-9]+\./ || ops ~ /(^| )q[0-9]/) {
      if (m ~ /^(ld|st)/) return "neon/fp load-store"
      return "neon 128-bit"
    }
    if (m ~ /^f/ || ops ~ /(^| )[sdh][0-9]+(,|$)/) {
      if (m ~ /^(ld|st)/) return "neon/fp load-store"
      if (m ~ /^f(div|sqrt)/) return "fp div/sqrt"
      return "fp scalar"
    }
  }
  if (m ~ /^(ld|st|push|pop|tbb|tbh)/) return "load-store"
  if (m ~ /^(b|bl|blx|bx|cbz|cbnz|ret|br|blr|tbz|tbnz)(\.|$)/ || m ~ /^b(eq|ne|cs|cc|hs|lo|mi|pl|vs|vc|hi|ls|ge|lt|gt|le|al)(\.|$)/ || m ~ /^b\.[a-z]+$/) return "branch"
  if (m ~ /^(mul|mla|mls|umull|smull|umlal|smlal|madd|msub|smaddl|umaddl|umulh|smulh|sdiv|udiv)/) return "multiply/divide"
  return "integer"
}
/^IN:/ { intb = 1; pc = ""; next }
intb && /^0x[0-9a-f]+:/ {
  addr = substr($1, 1, length($1) - 1)
  if (pc == "") { pc = addr + 0 == addr ? addr : addr; key = addr; delete_key(key) }
  c = classify($0)
  size[key]++
  cls[key, c]++
  if (!((key, c) in seen)) { seen[key, c] = 1; list[key] = list[key] SUBSEP c }
  next
}
intb && !/^0x/ { intb = 0 }
/^Trace / {
  # Trace 0: 0x7f.. [cs_base/PC/flags/cflags] symbol
  split($4, b, "/")
  key = sprintf("0x%08x", 0)
  pcs = b[2]
  sub(/^0+/, "", pcs)
  key = "0x" sprintf("%08s", pcs)
  gsub(/ /, "0", key)
  runs[key]++
}
function delete_key(k,   n, parts, i) {
  if (!(k in size)) return
  # a block translated again: count the runs so far with the old one
  flush(k)
  n = split(list[k], parts, SUBSEP)
  for (i = 2; i <= n; i++) { delete cls[k, parts[i]]; delete seen[k, parts[i]] }
  delete list[k]; delete size[k]
}
function flush(k,   n, parts, i) {
  if (!(k in runs)) return
  n = split(list[k], parts, SUBSEP)
  for (i = 2; i <= n; i++) total[parts[i]] += runs[k] * cls[k, parts[i]]
  all += runs[k] * size[k]
  delete runs[k]
}
END {
  for (k in runs) {
    if (!(k in size)) { missing += runs[k]; continue }
    flush(k)
  }
  for (c in total) printf "%s\t%d\n", c, total[c]
  printf "total\t%d\n", all
  if (missing) printf "blocks-without-code\t%d\n", missing
}'; } 2>&1
