library: x
gaits:
  - { name: w, type: walking, alpha: 0.4, F_w: 100, sweep: { F_w: [1, 2], alpha: [0.1, 0.2, 0.3] } }
  - { name: j, type: jogging, alpha: 0.4, delta: 0.3, match_area: w, sweep: { alpha: [0.1] } }
