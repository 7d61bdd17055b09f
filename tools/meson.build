# Developer tools built with the project.
# It reads the sequences with imgcodecs and videoio, which a cross
# build's sysroot may leave out (tools/check-arm.sh has core and imgproc).
if opencv_dep.found() and \
    cxx.has_header('opencv2/videoio.hpp', dependencies : opencv_dep) and \
    cxx.has_header('opencv2/imgcodecs.hpp', dependencies : opencv_dep)
  executable('lspf-core-eval', 'lspf-core-eval.cpp',
    dependencies : [lspf_dep, opencv_dep])
endif

# The core-level benchmark of the DSP paths (docs/benchmarks.md).
bench_app_dep = dependency('gstreamer-app-1.0', required : false)
bench_video_dep = dependency('gstreamer-video-1.0', required : false)
if bench_app_dep.found() and bench_video_dep.found()
  executable('benchmark-core', 'benchmark-core.c',
    dependencies : [lspf_dep, libm, bench_app_dep, bench_video_dep],
    c_args : ['-DLSPF_SOURCE_ROOT="@0@"'.format(meson.project_source_root())])
endif

# A fixed run of raw frames, for instruction counts (docs/benchmarks.md).
executable('frame-cost', 'frame-cost.c', dependencies : [lspf_dep, libm])
