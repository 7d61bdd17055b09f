# Each suite has its own folder: core (src/), dsp (kernels), check (element).
subdir('dsp')
subdir('core')
subdir('fuzz')
if gst_dep.found()
  subdir('check')
  subdir('accuracy')
  subdir('stress')
  # They run the host's gst-inspect-1.0, meson and Python on the plugin:
  # not in a cross build, nor with sanitizers (an instrumented plugin
  # cannot load into those uninstrumented programs; they test the build,
  # the install and the docs, not memory safety).
  if not meson.is_cross_build() and get_option('b_sanitize') == 'none'
    subdir('install')
    subdir('docs')
    subdir('examples')
  endif
endif
