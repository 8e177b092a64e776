# tests/two_rail_td — two rails in the time domain (src/tracktd): against the one-rail time
# domain (the symmetric family) and the two-rail frequency domain; the two-rail crosscheck per
# family (ttd_crosscheck: about 22 s of CPU on the rigid sleepers and 3 times that on the beam
# ones; under a load of 15 on the shared 2-core machine that took 8 minutes of wall time; (b)
# adds 0.8 s of CPU per speed and family on the rigid sleepers, 3 speeds there and 1 on the
# beam ones, and the one-rail crosscheck of the half-sleeper track it is compared with).
foreach t : ['single', 'freq', 'moving', 'crosscheck']
  test('ttd_' + t, executable('test_ttd_' + t, 'test_ttd_' + t + '.c',
    dependencies : floqtrack_dep, include_directories : test_common_inc),
    suite : 'two_rail_td', timeout : t == 'crosscheck' ? 1200 : 300)
endforeach
