# expect: 1:1: empty study
