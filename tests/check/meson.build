# Element tests (suite "element"): gst-check and GstHarness, each test with
# its own registry and only this build's plugin, except the real pipeline.
gstcheck_dep = dependency('gstreamer-check-1.0', version : '>= 1.22',
  required : false)
if not gstcheck_dep.found()
  message('gstreamer-check-1.0 >= 1.22 not found: element tests disabled')
  subdir_done()
endif

check_deps = [gst_dep, gstbase_dep, gstvideo_dep, gstcheck_dep, libm]
data_dir = meson.project_source_root() / '..' / 'shared' / 'data'

element_tests = [
  # name, needs system plugins, timeout (s)
  ['lspftracker', false, 120],
  ['lspftracker-targets', false, 120],
  ['lspftracker-sequence', true, 300],
]

foreach t : element_tests
  name = t[0]
  exe = executable('test-' + name, 'elements' / name + '.c',
    dependencies : check_deps,
    include_directories : include_directories('../common'))

  env = environment()
  env.set('GST_REGISTRY_1_0', meson.current_build_dir() / name + '.registry')
  env.set('CK_DEFAULT_TIMEOUT', t[2].to_string())
  env.set('LSPF_DATA_DIR', data_dir)
  if t[1]
    # decodebin, videoconvert and friends come from the system.
    env.set('GST_PLUGIN_PATH_1_0', gstlspf_dir)
  else
    env.set('GST_PLUGIN_PATH', gstlspf_dir)
    env.set('GST_PLUGIN_SYSTEM_PATH_1_0', '')
  endif

  test(name, exe,
    env : env,
    depends : gstlspf,
    suite : 'element',
    timeout : t[2] + 30)
endforeach

# The properties against the core's parameter table and docs/element.md.
props_env = environment()
props_env.set('GST_REGISTRY_1_0', meson.current_build_dir() / 'lspftracker-properties.registry')
props_env.set('GST_PLUGIN_PATH', gstlspf_dir)
props_env.set('GST_PLUGIN_SYSTEM_PATH_1_0', '')
props_env.set('LSPF_SOURCE_ROOT', meson.project_source_root())
test('lspftracker-properties',
  executable('test-lspftracker-properties',
    'elements' / 'lspftracker-properties.c',
    dependencies : check_deps + [lspf_dep]),
  env : props_env,
  depends : gstlspf,
  suite : 'element',
  timeout : 60)
