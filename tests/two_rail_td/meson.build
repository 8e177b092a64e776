# tests/two_rail_td — two rails in the time domain (src/tracktd): against the one-rail time
# domain (the symmetric family) and the two-rail frequency domain.
foreach t : ['single', 'freq', 'moving']
  test('ttd_' + t, executable('test_ttd_' + t, 'test_ttd_' + t + '.c',
    dependencies : floqtrack_dep, include_directories : test_common_inc),
    suite : 'two_rail_td', timeout : 300)
endforeach
