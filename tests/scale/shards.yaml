# Seven warm-start chains in fifteen gaits for the shard tests: a swept walking gait (chains
# of 5 and 1), its jogging partners (5 and 1) and three gaits of their own.
library: shards
ocp: { intervals: 30 }
analysis: { resonance: { points: 0 }, floquet: false }
animation: { cycles: 0 }
gaits:
  - name: walk
    type: walking
    alpha: 0.4
    F_w: 100
    sweep: { hip_stiffness: [80, 90, 100, 110, 120, 130] }
  - { name: jog, type: jogging, alpha: 0.4, delta: 0.3, match_area: walk }
  - { name: walk_light, type: walking, alpha: 0.35, F_w: 60 }
  - { name: jog_stiff, type: jogging, alpha: 0.35, delta: 0.4, gamma: 50000 }
  - { name: swing, type: free, alpha: 0.3 }
