# Shape, not magnitude (README): walking with F_w from 30 to 165 N, and for each value a
# jogging gait with the same contact area (delta = 0.3). At equal area, the flat walking
# force lowers the natural frequency in proportion to F_w, the peaked jogging force hardly
# at all. Ten values, twenty gaits.
library: sweep-force
model:   { leg_mass: 10, leg_length: 1, gravity: 9.81,
           leg_stiffness: 100, hip_stiffness: 100, damping: 0.2 }
contact: { walking_gamma: 20000 }
ocp:     { intervals: 100 }
gaits:
  - name: walk
    type: walking
    alpha: 0.4
    F_w: 100
    sweep: { F_w: [30, 45, 60, 75, 90, 105, 120, 135, 150, 165] }
  - { name: jog, type: jogging, alpha: 0.4, delta: 0.3, match_area: walk }
