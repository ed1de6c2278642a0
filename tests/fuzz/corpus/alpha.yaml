library: x
gaits:
  - { name: w, type: walking, alpha: 1.7, F_w: 100 }
