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
if have_simd
  dsp_sources += files('lspf-dsp-simd.cpp', 'lspf-dsp-simd-hist.cpp')
  dsp_deps += opencv_dep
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
  pic : true)

lspf_dsp_dep = declare_dependency(link_with : lspf_dsp_lib,
  include_directories : include_directories('.'),
  dependencies : dsp_deps)
