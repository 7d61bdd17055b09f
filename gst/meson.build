# The lspftracker element, built as the GStreamer plugin "lspf".
gstbase_dep = dependency('gstreamer-base-1.0', version : '>= 1.20')
gstvideo_dep = dependency('gstreamer-video-1.0', version : '>= 1.20')

gstlspf_sources = files(
  'gstlspf.c',
  'gstlspftracker.c',
  'gstlspftrackerprops.c',
  'gstlspfdsp.c',
  'gstlspfdraw.c',
  'gstlspftargets.c',
  'gstlspfparams.c',
  'gstlspfvideo.c',
)

gstlspf = shared_module('gstlspf', gstlspf_sources,
  c_args : ['-DHAVE_CONFIG_H'],
  # config.h is generated in the build root.
  include_directories : include_directories('..'),
  dependencies : [gst_dep, gstbase_dep, gstvideo_dep, lspf_dep],
  install : true,
  install_dir : get_option('libdir') / 'gstreamer-1.0')

gstlspf_dir = meson.current_build_dir()
