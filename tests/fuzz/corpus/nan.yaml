library: x
gaits:
  - { name: w, type: walking, alpha: 0.4, F_w: .nan }
