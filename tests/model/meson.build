# tests/model — the track model's own laws (src/model) against closed forms.
foreach t : ['test_loss_law']
  test(t, executable(t, t + '.c', dependencies : floqtrack_dep,
    include_directories : test_common_inc), suite : 'model', timeout : 60)
endforeach
