# The plugin found as a user finds it (suite "install"): in `meson devenv`,
# and installed into a DESTDIR with GST_PLUGIN_PATH set to the folder the
# README gives (prefix / libdir / gstreamer-1.0).
meson_prog = find_program('meson', required : false)
gst_inspect = find_program('gst-inspect-1.0', required : false)
if not meson_prog.found() or not gst_inspect.found()
  message('meson or gst-inspect-1.0 not found: install tests disabled')
  subdir_done()
endif

install_test = files('test-install.sh')
test('devenv', find_program('sh'),
  args : [install_test, 'devenv', meson_prog.full_path(),
          meson.project_build_root(), gst_inspect.full_path()],
  depends : gstlspf, suite : 'install', timeout : 60)
test('install-destdir', find_program('sh'),
  args : [install_test, 'install', meson_prog.full_path(),
          meson.project_build_root(), gst_inspect.full_path(),
          gstlspf_install_dir],
  depends : gstlspf, suite : 'install', timeout : 120,
  # meson install writes into the build folder's logs
  is_parallel : false)
