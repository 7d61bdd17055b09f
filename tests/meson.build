# Each suite has its own folder: core (src/), dsp (kernels), check (element).
subdir('dsp')
subdir('core')
subdir('fuzz')
if gst_dep.found()
  subdir('check')
  subdir('accuracy')
  subdir('stress')
  # They run the host's gst-inspect-1.0 and meson on the plugin.
  if not meson.is_cross_build()
    subdir('install')
    subdir('docs')
    subdir('examples')
  endif
endif
