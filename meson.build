project('gst-lspf', 'c', 'cpp',
  version : '0.1.0',
  license : 'LGPL-2.1-or-later',
  meson_version : '>= 0.63',
  default_options : ['c_std=gnu11', 'cpp_std=c++17', 'warning_level=2',
                     'buildtype=debugoptimized', 'b_ndebug=if-release'])

cc = meson.get_compiler('c')
cxx = meson.get_compiler('cpp')

# Same floating-point results on every machine: no fused multiply-add
# contraction (GCC contracts by default where the CPU has FMA).
fp_args = cc.get_supported_arguments(['-ffp-contract=off'])
add_project_arguments(fp_args, language : 'c')
add_project_arguments(cxx.get_supported_arguments(['-ffp-contract=off']), language : 'cpp')
add_project_arguments(cc.get_supported_arguments([
    '-Wno-unused-parameter', '-Wno-missing-field-initializers',
    '-Wmissing-prototypes', '-Wshadow', '-Wpointer-arith',
    '-Wdeclaration-after-statement']), language : 'c')

libm = cc.find_library('m', required : false)
glib_dep = dependency('glib-2.0', version : '>= 2.62', required : false)
opencv_dep = dependency('opencv4', version : '>= 4.2', required : get_option('opencv'))

cdata = configuration_data()
cdata.set_quoted('PACKAGE', 'gst-lspf')
cdata.set_quoted('VERSION', meson.project_version())
cdata.set_quoted('PACKAGE_NAME', 'gst-lspf')
cdata.set_quoted('GST_PACKAGE_NAME', 'gst-lspf')
# As GStreamer's own modules: a distribution or the maintainers set it
# (-Dpackage-origin=URL); the default says that it is not known.
cdata.set_quoted('GST_PACKAGE_ORIGIN', get_option('package-origin'))
cdata.set_quoted('GST_LICENSE', 'LGPL')
cdata.set10('HAVE_OPENCV', opencv_dep.found())

subdir('dsp')
subdir('src')

gst_dep = dependency('gstreamer-1.0', version : '>= 1.20', required : get_option('gst'))
if gst_dep.found()
  subdir('gst')
  subdir('examples')
endif

configure_file(output : 'config.h', configuration : cdata)

subdir('tools')

if get_option('tests').allowed()
  subdir('tests')
endif
