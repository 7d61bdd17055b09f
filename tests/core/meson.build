test_inc = include_directories('../common')

foreach t : ['test-building-blocks', 'test-tracker', 'test-filters']
  exe = executable(t, t + '.c',
    dependencies : [lspf_dep, libm],
    include_directories : test_inc)
  test(t.substring(5), exe, suite : ['core'], timeout : 120)
endforeach
