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
  'gstlspfpreset.c',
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
gstlspf_install_dir = get_option('prefix') / get_option('libdir') / 'gstreamer-1.0'

# `meson devenv -C build` finds the uninstalled plugin.
devenv = environment()
devenv.prepend('GST_PLUGIN_PATH', gstlspf_dir)
meson.add_devenv(devenv)

# GStreamer searches its own plugin folder (and GST_PLUGIN_PATH) only.
gst_plugins_dir = gst_dep.get_variable(pkgconfig : 'pluginsdir',
  default_value : '')
if gst_plugins_dir != '' and gst_plugins_dir != gstlspf_install_dir
  message(('The plugin installs into @0@, which GStreamer does not search ' +
    '(it searches @1@): set GST_PLUGIN_PATH=@0@, or configure with ' +
    '--prefix=/usr').format(gstlspf_install_dir, gst_plugins_dir))
endif
