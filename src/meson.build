lspf_sources = files('lspf-tracker.c', 'lspf-score.c',
  'lspf-distractor.c', 'lspf-rng.c', 'lspf-resample.c',
  'lspf-local-search.c', 'lspf-config.c', 'lspf-params.c',
  'lspf-filters.c', 'lspf-patch.c', 'lspf-scale.c', 'lspf-template.c',
  'lspf-workers.c')

lspf_lib = static_library('lspf', lspf_sources,
  dependencies : [lspf_dsp_dep, libm, dependency('threads')],
  pic : true)

lspf_dep = declare_dependency(link_with : lspf_lib,
  include_directories : include_directories('.'),
  dependencies : [lspf_dsp_dep, dependency('threads')])
