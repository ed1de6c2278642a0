# A quick 40-gait library for the Slurm and GNU parallel tests: ten walking forces
# at two hip stiffnesses (a robot sweep), each with its equal-area jogging partner,
# on a coarse mesh and without the resonance curves, Floquet multipliers and animations.
library: sweep40
ocp: { intervals: 30 }
analysis: { resonance: { points: 0 }, floquet: false }
animation: { cycles: 0 }
gaits:
  - name: walk
    type: walking
    alpha: 0.4
    F_w: 100
    sweep: { hip_stiffness: [90, 110], F_w: [40, 50, 60, 70, 80, 90, 100, 110, 120, 130] }
  - { name: jog, type: jogging, alpha: 0.4, delta: 0.3, match_area: walk }
