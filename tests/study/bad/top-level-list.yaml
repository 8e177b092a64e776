# expect: 1:1: expected a mapping at the top level
- rail
- layout
