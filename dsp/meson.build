dsp_sources = files('lspf-dsp-pixel.c', 'lspf-dsp-measure.c', 'lspf-dsp-grad.c',
  'lspf-dsp-cells.c', 'lspf-dsp-places.c', 'lspf-dsp-ref.c',
  'lspf-dsp-select.c')
dsp_deps = [libm]
dsp_c_args = ['-DLSPF_COMPILATION']

# The accelerated paths; each can be left out (-Dsimd=disabled,
# -Dopencl=disabled), the selector then falls back at run time.
simd_opt = get_option('simd')
if simd_opt.enabled() and not opencv_dep.found()
  error('simd needs OpenCV (opencv4)')
endif
have_simd = simd_opt.allowed() and opencv_dep.found()
dsp_link = []
# On x86 the simd path's bin map and the places' block sums have AVX2
# forms, used where the CPU has AVX2: their files alone are compiled for
# AVX2 (lspf-dsp-*-avx2.c).
have_avx2 = have_simd and host_machine.cpu_family() in ['x86', 'x86_64'] \
  and cc.has_argument('-mavx2')
if have_simd
  dsp_sources += files('lspf-dsp-simd.cpp', 'lspf-dsp-simd-hist.cpp')
  dsp_deps += opencv_dep
endif
if have_avx2
  dsp_link += static_library('lspf-dsp-avx2',
    ['lspf-dsp-hsv-avx2.c', 'lspf-dsp-places-avx2.c',
      'lspf-dsp-cells-avx2.c'],
    c_args : dsp_c_args + ['-mavx2'], pic : true)
endif
dsp_c_args += '-DLSPF_HAVE_SIMD=@0@'.format(have_simd ? 1 : 0)

opencl_dep = dependency('OpenCL', required : get_option('opencl'))
have_opencl = opencl_dep.found() and cc.has_header('CL/cl.h')
if have_opencl
  dsp_sources += files('lspf-dsp-opencl.c')
  dsp_deps += opencl_dep
endif
dsp_c_args += '-DLSPF_HAVE_OPENCL=@0@'.format(have_opencl ? 1 : 0)

lspf_dsp_lib = static_library('lspf-dsp', dsp_sources,
  dependencies : dsp_deps,
  c_args : dsp_c_args,
  cpp_args : '-DLSPF_HAVE_AVX2=@0@'.format(have_avx2 ? 1 : 0),
  link_whole : dsp_link,
  pic : true)

lspf_dsp_dep = declare_dependency(link_with : lspf_dsp_lib,
  include_directories : include_directories('.'),
  dependencies : dsp_deps)
