# Applications using the element, as users write them.  Built, not
# installed; track.py needs no build.
track_exe = executable('track', 'track.c',
  dependencies : [gst_dep],
  install : false)
executable('detect-track', 'detect-track.c',
  dependencies : [gst_dep, gstvideo_dep],
  install : false)
