# Co-design (SPEC 9.1): the springs that make the paper's walking gait and its jogging
# partner cheapest together, demanded as a walk at 1.4 Hz and a jog at 1.6 Hz.
library: codesign
gaits:
  - { name: walk_F100, type: walking, alpha: 0.4, F_w: 100 }
  - { name: jog_F100,  type: jogging, alpha: 0.4, delta: 0.3, match_area: walk_F100 }
design:
  free: { leg_stiffness: [20, 400], hip_stiffness: [0, 400] }
  gaits:
    - { gait: walk_F100, period: 0.714 }
    - { gait: jog_F100, period: 0.625 }
