"""The paper's tracker (Majumdar et al.) as lspftracker properties.

The same words as LSPF_PAPER_SETTINGS in src/lspf.h (the docs test suite
checks that the copies agree): one 8x8x8 HSV histogram of the box, no
edges, no template or scale filter, a global search thrown uniformly;
250 particles, Bhattacharyya, local search and residual resampling are
the element's defaults.
"""

PAPER_SETTINGS = ("grid-cols=1 grid-rows=1 edge-weight=0 h-bins=8 s-bins=8 "
                  "v-bins=8 s-min=26 template-weight=0 scale-rate=0 "
                  "global-places=0 sample-rows=0")

MEASURES = ('bhattacharyya', 'chi-square', 'correlation', 'intersection')


def paper_specs():
    """lspf-eval specs of the paper's Tables 2 and 3: the paper's tracker
    with each measure, without and with local search."""
    base = ','.join(PAPER_SETTINGS.split())
    return ['lspf:%s,distance=%s,local-search=%s' % (base, m, ls)
            for ls in ('false', 'true') for m in MEASURES]
