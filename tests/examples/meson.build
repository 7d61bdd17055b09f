# The examples as users run them (suite "examples"): exit 0 with one box
# per frame on videotestsrc with --frames, 1 on a pipeline error (a missing
# file), 2 on a bad argument.  System plugins for the sources and sinks.
examples_env = environment()
foreach var : ['GST_PLUGIN_PATH', 'GST_PLUGIN_PATH_1_0']
  examples_env.set(var, gstlspf_dir)
endforeach
examples_args = [files('test-examples.sh'), track_exe.full_path()]
examples_python = find_program('/usr/bin/python3', required : false)
if examples_python.found()
  examples_args += examples_python.full_path() + ' ' + \
    (meson.project_source_root() / 'examples' / 'track.py')
endif
test('examples', find_program('sh'), args : examples_args,
  env : examples_env, depends : [gstlspf, track_exe],
  suite : 'examples', timeout : 120)
