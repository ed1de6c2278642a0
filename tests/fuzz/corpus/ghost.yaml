library: x
gaits:
  - { name: j, type: jogging, alpha: 0.4, delta: 0.3, match_area: ghost }
