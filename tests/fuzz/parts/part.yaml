library: fuzzpart
ocp: { intervals: 20 }
analysis: { resonance: { points: 0 }, floquet: false }
animation: { cycles: 0 }
gaits:
  - { name: w, type: walking, alpha: 0.4, F_w: 100 }
  - { name: f, type: free, alpha: 0.4 }
