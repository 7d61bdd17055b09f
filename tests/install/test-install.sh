#!/bin/sh
# gst-lspf: the plugin is found where the README says.
#
#   test-install.sh devenv MESON BUILD_DIR GST_INSPECT
#     `meson devenv -C BUILD_DIR gst-inspect-1.0 lspftracker` finds this
#     build's plugin (the devenv sets GST_PLUGIN_PATH).
#   test-install.sh install MESON BUILD_DIR GST_INSPECT PLUGIN_DIR
#     `meson install` into a DESTDIR puts the plugin in PLUGIN_DIR (prefix,
#     libdir, gstreamer-1.0) under it, and GST_PLUGIN_PATH=that folder
#     finds it there.
#
# Only this build's plugin is searched: no system plugins, a registry of
# its own, and no GST_PLUGIN_PATH_1_0 (which would take precedence over
# GST_PLUGIN_PATH).
#
# SPDX-License-Identifier: LGPL-2.1-or-later
set -eu
what=$1 meson=$2 build=$3 inspect=$4
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
unset GST_PLUGIN_PATH GST_PLUGIN_PATH_1_0 GST_REGISTRY
export GST_PLUGIN_SYSTEM_PATH_1_0= GST_REGISTRY_1_0="$tmp/registry.bin"

case "$what" in
  devenv)
    want="$build/gst/libgstlspf.so"
    if ! "$meson" devenv -C "$build" "$inspect" lspftracker > "$tmp/out" 2>&1; then
      cat "$tmp/out"
      echo "FAIL: meson devenv -C $build $inspect lspftracker failed"
      exit 1
    fi
    ;;
  install)
    dir="$tmp/dest$5"
    "$meson" install -C "$build" --no-rebuild --quiet --destdir "$tmp/dest" \
      > "$tmp/install.log" 2>&1 || { cat "$tmp/install.log"; exit 1; }
    want="$dir/libgstlspf.so"
    if [ ! -f "$want" ]; then
      find "$tmp/dest" -type f
      echo "FAIL: meson install did not put the plugin at $want"
      exit 1
    fi
    if ! GST_PLUGIN_PATH="$dir" "$inspect" lspftracker > "$tmp/out" 2>&1; then
      cat "$tmp/out"
      echo "FAIL: GST_PLUGIN_PATH=$dir $inspect lspftracker failed"
      exit 1
    fi
    ;;
  *)
    echo "usage: $0 devenv|install MESON BUILD_DIR GST_INSPECT [PLUGIN_DIR]"
    exit 2
    ;;
esac
# The element came from this build's (or this install's) file.
file=$(sed -n 's/^ *Filename *//p' "$tmp/out" | head -n 1)
if [ "$(realpath "$file")" != "$(realpath "$want")" ]; then
  cat "$tmp/out"
  echo "FAIL: lspftracker was loaded from '$file', not $want"
  exit 1
fi
echo "lspftracker found in $file"
