library: gait-design
gaits:
  - { name: w, type: walking, alpha: 0.4, F_w: 100,
      design: { period: 0.62, free: { hip_stiffness: [20, 300], F_w: [50, 200] } },
      sweep: { design_period: [0.62, 0.63] } }
  - { name: j, type: jogging, alpha: 0.4, delta: 0.3, gamma: 70000,
      design: { omega: 9.5, free: { gamma: [10000, 200000], delta: [0.2, 0.5] } } }
