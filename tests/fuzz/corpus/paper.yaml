# The paper's Figure 1(c) (SPEC 8): walking with F_w = 100, 125, 150 N and, for each, a
# jogging gait with delta = 0.3 and the same contact area; alpha = 0.4 rad; nominal model.
library: paper-fig1c
model:   { leg_mass: 10, leg_length: 1, gravity: 9.81,
           leg_stiffness: 100, hip_stiffness: 100, damping: 0.2 }
contact: { walking_gamma: 20000 }
ocp:     { intervals: 100 }
gaits:
  - { name: walk_F100, type: walking, alpha: 0.4, F_w: 100 }
  - { name: jog_F100,  type: jogging, alpha: 0.4, delta: 0.3, match_area: walk_F100 }
  - { name: walk_F125, type: walking, alpha: 0.4, F_w: 125 }
  - { name: jog_F125,  type: jogging, alpha: 0.4, delta: 0.3, match_area: walk_F125 }
  - { name: walk_F150, type: walking, alpha: 0.4, F_w: 150 }
  - { name: jog_F150,  type: jogging, alpha: 0.4, delta: 0.3, match_area: walk_F150 }
