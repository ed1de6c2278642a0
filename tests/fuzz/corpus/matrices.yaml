library: m
model: { J: [3.3, 0.1, 0.1, 3.3], K: [150, -50, -50, 150], G: [49, 0, 0, 49], leg_length: 1, damping: 0.2 }
ocp: { intervals: 40, method: trapezoidal, hessian: limited-memory, smoothing: [{sigma_v: 0.1, sigma_f: 2}] }
actuation: { u_max: 200 }
control: { kp: 300, kd: 30, k_phase: 6, k_freq: 6 }
gaits:
  - { name: free, type: free, alpha: 0.3 }
  - { name: jog, type: jogging, alpha: 0.4, delta: 0.3, gamma: 60000, max_iter: 50 }
