# Actuation and energy (SPEC 10.1, 10.2; docs/actuation.md): the paper's library driven by
# two leg actuators (the default) with a DC motor model behind each, beside the free gait
# driven by two leg actuators and by one hip motor, and a hip-driven walking gait.
library: hip-motor
model:   { leg_mass: 10, leg_length: 1, gravity: 9.81,
           leg_stiffness: 100, hip_stiffness: 100, damping: 0.2 }
contact: { walking_gamma: 20000 }
actuation:
  type: legs
  motor: { torque_constant: 0.1, resistance: 4, gear_ratio: 100 }
# A hip motor cannot move the legs together (B = [1, -1]): its walking gait does not
# solve (docs/actuation.md), and the budget keeps that short.
ocp:     { intervals: 100, time_budget: 10 }
gaits:
  - { name: walk_F100, type: walking, alpha: 0.4, F_w: 100 }
  - { name: jog_F100,  type: jogging, alpha: 0.4, delta: 0.3, match_area: walk_F100 }
  - { name: walk_F150, type: walking, alpha: 0.4, F_w: 150 }
  - { name: jog_F150,  type: jogging, alpha: 0.4, delta: 0.3, match_area: walk_F150 }
  - { name: free_legs, type: free, alpha: 0.4 }
  - { name: free_hip,  type: free, alpha: 0.4, actuation: hip }
  - { name: walk_F100_hip, type: walking, alpha: 0.4, F_w: 100, actuation: hip }
