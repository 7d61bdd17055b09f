#!/usr/bin/env bash
# Cross-builds the project for ARM from Debian 12's packages and runs the
# core, dsp and element suites under qemu-user.
#
#   tools/check-arm.sh [arm64|armhf] [meson test options...]
#
# arm64: aarch64.  armhf: ARMv7-A with NEON, hard-float (-mfpu=neon
# -mfloat-abi=hard; Debian's armhf baseline has no NEON), tuned for the
# Cortex-A8 of the paper's BeagleBoard-xM.
#
# The host's own packages are left alone (libgstreamer-plugins-base1.0-dev
# of another architecture would replace the native one, libopencv-dev is
# not multi-arch): the target's libraries are downloaded with a private
# apt configuration (its own status file and architecture) and unpacked
# with dpkg -x into a sysroot outside the source tree,
# ${LSPF_ARM_CACHE:-/var/tmp/lspf-arm}/ARCH.  On the host it installs
# (apt) the cross compilers, qemu-user-static, meson and ninja.  Tests run
# through meson's exe_wrapper (qemu-ARCH-static -L SYSROOT): binfmt_misc is
# not needed.  The build goes to build-ARCH (BUILD=... to change).
#
# Run as root (or with sudo).  The first run downloads about 210 MB
# (0.75-0.95 GB unpacked).
set -eu
cd "$(dirname "$0")/.."
SRC=$PWD

ARCH=${1:-arm64}
[ $# -gt 0 ] && shift
case "$ARCH" in
  arm64) TRIPLE=aarch64-linux-gnu; QEMU=qemu-aarch64-static ;;
  armhf) TRIPLE=arm-linux-gnueabihf; QEMU=qemu-arm-static ;;
  *) echo "usage: $0 [arm64|armhf] [meson test options]" >&2; exit 2 ;;
esac
CACHE=${LSPF_ARM_CACHE:-/var/tmp/lspf-arm}/$ARCH
SYSROOT=$CACHE/sysroot
BUILD=${BUILD:-build-$ARCH}
SUITES=${LSPF_ARM_SUITES:-core dsp element}

SUDO=
[ "$(id -u)" -eq 0 ] || SUDO=sudo
export DEBIAN_FRONTEND=noninteractive

# -- host tools -------------------------------------------------------------
host_pkgs=(meson ninja-build pkg-config qemu-user-static binutils-$TRIPLE
  gcc-$TRIPLE g++-$TRIPLE)
missing=()
for p in "${host_pkgs[@]}"; do
  dpkg-query -W -f='${Status}\n' "$p" 2>/dev/null |
    grep -q '^install ok installed$' || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "Installing: ${missing[*]}"
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# -- the target's sysroot ----------------------------------------------------
# What building and the suites need on the target; the plugins for
# appsrc, videoconvert and videotestsrc (base), and for decoding the real
# sequences' MPEG-PS in the tests that use them (mpegpsdemux and
# mpegvparse in bad, avdec_mpeg2video in libav).
target_pkgs=(libc6-dev libstdc++-12-dev libglib2.0-dev libgstreamer1.0-dev
  libgstreamer-plugins-base1.0-dev libopencv-core-dev libopencv-imgproc-dev
  gstreamer1.0-plugins-base gstreamer1.0-plugins-bad gstreamer1.0-libav)
stamp_want="${target_pkgs[*]}"
if [ ! -f "$SYSROOT/.lspf-done" ] || [ "$(cat "$SYSROOT/.lspf-done")" != "$stamp_want" ]; then
  A=$CACHE/apt
  mkdir -p "$A/etc/apt/sources.list.d" "$A/etc/apt/apt.conf.d" \
    "$A/etc/apt/preferences.d" "$A/var/lib/apt/lists/partial" \
    "$A/var/cache/apt/archives/partial" "$A/var/lib/dpkg"
  : > "$A/var/lib/dpkg/status"
  # The host's mirrors, for the target's architecture.
  cp /etc/apt/sources.list.d/*.sources "$A/etc/apt/sources.list.d/" 2>/dev/null || true
  [ -f /etc/apt/sources.list ] && cp /etc/apt/sources.list "$A/etc/apt/"
  apt_opts=(-o "Dir=$A" -o "Dir::State::status=$A/var/lib/dpkg/status"
    -o "Dir::Etc::Parts=$A/etc/apt/apt.conf.d"
    -o "APT::Architecture=$ARCH" -o "APT::Architectures::=$ARCH"
    -o Debug::NoLocking=1 -o APT::Sandbox::User=root)
  echo "Downloading the $ARCH packages into $A"
  $SUDO apt-get "${apt_opts[@]}" update -qq
  $SUDO apt-get "${apt_opts[@]}" install -y -qq --download-only \
    --no-install-recommends "${target_pkgs[@]}" >/dev/null
  echo "Unpacking into $SYSROOT"
  $SUDO rm -rf "$SYSROOT"
  mkdir -p "$SYSROOT"
  for deb in "$A"/var/cache/apt/archives/*.deb; do
    dpkg-deb -x "$deb" "$SYSROOT"
  done
  # Absolute links point into the host: make them relative to the sysroot.
  find "$SYSROOT" -type l -lname '/*' | while read -r l; do
    t=$(readlink "$l")
    ln -sfn "$(realpath -m --relative-to="$(dirname "$l")" "$SYSROOT$t")" "$l"
  done
  # BLAS and LAPACK are found through update-alternatives links, which
  # the packages' scripts would make.
  for l in blas/libblas.so.3 lapack/liblapack.so.3; do
    [ -e "$SYSROOT/usr/lib/$TRIPLE/$l" ] &&
      ln -sfn "$l" "$SYSROOT/usr/lib/$TRIPLE/$(basename "$l")"
  done
  # opencv4.pc lives in libopencv-dev, which depends on every module (and
  # is not multi-arch): describe the two modules used, as it would.
  ocv_ver=$(sed -n 's/^Version: \([^-+]*\).*/\1/p' <(dpkg-deb -f "$A"/var/cache/apt/archives/libopencv-core-dev_*.deb))
  cat > "$SYSROOT/usr/lib/$TRIPLE/pkgconfig/opencv4.pc" <<EOF
prefix=/usr
exec_prefix=\${prefix}
libdir=\${exec_prefix}/lib/$TRIPLE
includedir=\${prefix}/include/opencv4

Name: OpenCV
Description: OpenCV core and imgproc (written by tools/check-arm.sh)
Version: $ocv_ver
Libs: -L\${libdir} -lopencv_imgproc -lopencv_core
Cflags: -I\${includedir}
EOF
  echo "$stamp_want" > "$SYSROOT/.lspf-done"
fi

# The GStreamer plugins the tests use, in a small folder of their own: a
# registry scan under qemu is slow, and a 32-bit guest cannot list a
# large ext4 folder (its 64-bit hashed offsets make readdir fail with
# EOVERFLOW under qemu-user), so the sysroot's plugin folder would look
# empty on armhf.
PLUGINS=$CACHE/gst-plugins
rm -rf "$PLUGINS"
mkdir -p "$PLUGINS"
for p in coreelements app videoconvertscale playback typefindfunctions \
    videotestsrc mpegpsdemux videoparsersbad libav; do
  ln -s "$SYSROOT/usr/lib/$TRIPLE/gstreamer-1.0/libgst$p.so" "$PLUGINS/"
done

# The sysroot's path, for the cross file (cross/ARCH.txt reads it).
cat > "$CACHE/sysroot.ini" <<EOF
[constants]
sysroot = '$SYSROOT'
EOF

# -- NEON: OpenCV's universal intrinsics must be NEON on this target ---------
flags=()
[ "$ARCH" = armhf ] && flags=(-march=armv7-a -mfpu=neon -mfloat-abi=hard)
if ! printf '#include <opencv2/core/hal/intrin.hpp>\n#if !CV_NEON || !CV_SIMD128\n#error no NEON\n#endif\nint main(void){return 0;}\n' |
    $TRIPLE-g++ --sysroot="$SYSROOT" "${flags[@]}" -I"$SYSROOT/usr/include/opencv4" \
      -x c++ -fsyntax-only - ; then
  echo "error: OpenCV's universal intrinsics are not NEON with these flags" >&2
  exit 1
fi

# -- build and test ----------------------------------------------------------
# The paths tested here are required: a missing dependency fails the setup.
setup_opts=(--cross-file "$CACHE/sysroot.ini" --cross-file "cross/$ARCH.txt"
  -Dgst=enabled -Dsimd=enabled -Dtests=enabled -Dopencl=disabled)
if [ -f "$BUILD/build.ninja" ]; then
  meson setup --reconfigure "$BUILD" "${setup_opts[@]}" >/dev/null
else
  meson setup "$BUILD" "${setup_opts[@]}" >/dev/null
fi
ninja -C "$BUILD"

# The simd path is built, and its kernels are NEON code.
simd_obj=$(find "$BUILD/dsp" -name '*lspf-dsp-simd.cpp.o' | head -n1)
if [ -z "$simd_obj" ]; then
  echo "error: the simd path was not built" >&2
  exit 1
fi
case "$ARCH" in
  # 128-bit vector registers: v0.16b (A64), q0 (A32 NEON).
  arm64) neon_re='\bv[0-9]+\.(16b|8h|4s)' ;;
  armhf) neon_re='\bq[0-9]+\b' ;;
esac
n_neon=$($TRIPLE-objdump -d "$simd_obj" | grep -cE "$neon_re" || true)
echo "simd path: $n_neon NEON instructions (128-bit) in $(basename "$simd_obj")"
[ "$n_neon" -gt 0 ] || { echo "error: no NEON code in the simd path" >&2; exit 1; }

suite_args=()
for s in $SUITES; do suite_args+=(--suite "$s"); done
# GStreamer runs its plugin scanner as a child process, which would be an
# ARM binary run without binfmt: scan in-process instead.  The registry of
# the tests that do not set their own stays in the build folder.
export GST_REGISTRY_FORK=no GST_PLUGIN_SYSTEM_PATH_1_0=$PLUGINS
export GST_REGISTRY_1_0=$PWD/$BUILD/arm.registry
# qemu runs the code 5-20x slower than the host: stretch the timeouts.
meson test -C "$BUILD" --print-errorlogs \
  --num-processes "${LSPF_ARM_JOBS:-2}" \
  --timeout-multiplier "${LSPF_ARM_TIMEOUT_MULTIPLIER:-5}" \
  "${suite_args[@]}" "$@"
