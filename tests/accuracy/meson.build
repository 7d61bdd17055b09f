# Accuracy (suite "accuracy"): the evaluation's measures on hand-made runs,
# and the regression: lspftracker with its defaults on a few of
# ../shared/data's sequences, through tools/eval, against floors.
# The regression skips (77) when the data or Debian's Python with python3-gi
# is absent.
# It runs the installed python3-gi, so it needs Debian's /usr/bin/python3,
# not whatever python3 comes first on PATH.
debian_python = find_program('/usr/bin/python3', required : false)
if not debian_python.found()
  message('/usr/bin/python3 not found: accuracy test disabled')
  subdir_done()
endif

# The measures themselves, on hand-made runs (numpy only; no data).
test('eval-metrics', debian_python,
  args : [files('test-metrics.py'),
          '--tools', meson.project_source_root() / 'tools'],
  suite : 'accuracy',
  timeout : 60)

accuracy_env = environment()
# This build's plugin; system plugins stay on for decoders and videoconvert.
# GStreamer prefers the _1_0 names when set: set them too so that a
# caller's environment cannot point the test at another build.
foreach var : ['GST_PLUGIN_PATH', 'GST_PLUGIN_PATH_1_0']
  accuracy_env.set(var, meson.project_build_root() / 'gst')
endforeach
foreach var : ['GST_REGISTRY', 'GST_REGISTRY_1_0']
  accuracy_env.set(var, meson.current_build_dir() / 'accuracy.registry')
endforeach

test('accuracy', debian_python,
  args : [files('test-accuracy.py'),
          '--tools', meson.project_source_root() / 'tools',
          '--data', meson.project_source_root() / '..' / 'shared' / 'data' / 'sequences'],
  env : accuracy_env,
  depends : gstlspf,
  suite : 'accuracy',
  is_parallel : false,
  timeout : 240)

# tools/benchmark.py --goals runs and reports issue 14's ratios (a few
# frames; no speed is checked: that is the benchmark's job).
test('benchmark-goals', debian_python,
  args : [files('test-benchmark-goals.py'),
          '--tools', meson.project_source_root() / 'tools',
          '--build', meson.project_build_root(),
          '--seq', meson.project_source_root() / '..' / 'shared' / 'data' / 'sequences' / 'david'],
  env : accuracy_env,
  depends : gstlspf,
  suite : 'accuracy',
  is_parallel : false,
  timeout : 240)
