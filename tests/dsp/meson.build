# Kernel tests: the reference ("none") DSP path against its formulas, and,
# where OpenCV is available, against cv::cvtColor bit for bit.

# The assertion kit all the C tests share.
test_common_inc = include_directories('../common')

test_kernels = executable('test-kernels', 'test-kernels.c',
  dependencies : [lspf_dsp_dep, libm], include_directories : test_common_inc)
test('kernels', test_kernels, suite : 'dsp', timeout : 60)

test_grad = executable('test-grad', 'test-grad.c',
  dependencies : [lspf_dsp_dep, libm], include_directories : test_common_inc)
test('grad', test_grad, suite : 'dsp', timeout : 60)

test_places = executable('test-places', 'test-places.c',
  dependencies : [lspf_dsp_dep], include_directories : test_common_inc)
test('places', test_places, suite : 'dsp', timeout : 60)

if opencv_dep.found()
  test_kernels_opencv = executable('test-kernels-opencv',
    'test-kernels-opencv.cpp',
    dependencies : [lspf_dsp_dep, opencv_dep],
    include_directories : test_common_inc)
  test('kernels-opencv', test_kernels_opencv, suite : 'dsp', timeout : 120)
else
  message('OpenCV not found: test-kernels-opencv (bit-exactness against cv::cvtColor) is not built')
endif

# The simd histograms' helpers (built with the simd path only).
if have_simd
  test_simd_sort = executable('test-simd-sort', 'test-simd-sort.cpp',
    dependencies : [lspf_dsp_dep], include_directories : test_common_inc)
  test('simd-sort', test_simd_sort, suite : 'dsp', timeout : 60)
endif

# Every accelerated path against the reference: random frames, all
# colours, real frames and end-to-end boxes.  A path not built or without
# a device here is reported as skipped (exit 77).
gstapp_dep = dependency('gstreamer-app-1.0', required : false)
gstvideo_t_dep = dependency('gstreamer-video-1.0', required : false)
paths_deps = [lspf_dep, libm]
paths_args = ['-DLSPF_SOURCE_ROOT="@0@"'.format(meson.project_source_root())]
if gstapp_dep.found() and gstvideo_t_dep.found()
  paths_deps += [gstapp_dep, gstvideo_t_dep]
  paths_args += '-DHAVE_GST_DECODE'
endif
test_dsp_paths = executable('test-dsp-paths', 'test-dsp-paths.c',
  dependencies : paths_deps, c_args : paths_args,
  include_directories : [test_common_inc, include_directories('../../tools')])
foreach p : ['simd', 'opencl']
  foreach what : ['random', 'colours', 'real']
    test('@0@-@1@'.format(p, what), test_dsp_paths, args : [p, what],
      suite : 'dsp', timeout : 120)
  endforeach
endforeach
# The simd path's bin map converts to HSV through cvtColor or its own
# kernel: on ARM its 128-bit one, on x86 with AVX2 its AVX2 one
# (LSPF_SIMD_HSV overrides).  The other ways are checked too, so that
# each machine tests all it can run.
cpu = host_machine.cpu_family()
other_hsv = ['fused']
if cpu in ['arm', 'aarch64']
  other_hsv = ['opencv']
elif cpu in ['x86', 'x86_64']
  other_hsv = ['fused', 'opencv']
endif
foreach way : other_hsv
  foreach what : ['random', 'colours']
    test('simd-@0@-hsv-@1@'.format(way, what), test_dsp_paths,
      args : ['simd', what], env : ['LSPF_SIMD_HSV=' + way],
      suite : 'dsp', timeout : 120)
  endforeach
endforeach
# Its cells' gradients go 16 at a time with AVX2 and are finished 4 cells
# at a time, 8 and 2 elsewhere (LSPF_SIMD_CELLS=128): on x86 both are
# checked.
if cpu in ['x86', 'x86_64']
  test('simd-cells128-random', test_dsp_paths, args : ['simd', 'random'],
    env : ['LSPF_SIMD_CELLS=128'], suite : 'dsp', timeout : 120)
endif
