# The element's reference page (suite "docs"): regenerated from the built
# element into the build folder and compared with docs/element-reference.md;
# fails with the diff and the command that regenerates the page.  Needs
# Debian's /usr/bin/python3 (python3-gi), not whatever python3 is on PATH.
doc_python = find_program('/usr/bin/python3', required : false)
if not doc_python.found()
  message('/usr/bin/python3 not found: element-reference test disabled')
  subdir_done()
endif
test('element-reference', doc_python,
  args : [meson.project_source_root() / 'tools' / 'gen-element-doc.py',
          '--build', meson.project_build_root(),
          '--output', meson.current_build_dir() / 'element-reference.md',
          '--check', meson.project_source_root() / 'docs' / 'element-reference.md'],
  depends : gstlspf, suite : 'docs', timeout : 60)
test('paper-settings', doc_python,
  args : [meson.current_source_dir() / 'check-paper-settings.py',
          meson.project_source_root()],
  suite : 'docs', timeout : 30)
