library: x
ga
  -  x
gaits:
  - { name: walking, alpha: 1.7, F_w: 100 }
