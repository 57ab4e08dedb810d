# Thirty Qballs encircle a stationary target on a 6 m circle (FL + LMPC, w_D 0.05 rad/s), evenly
# spaced from the start: neighbours 1.25 m apart (chord of 2 pi / 30 on R = 6 m), well above the
# 0.9 m safety radius. Without the safety layer no pair ever comes within it; the layer must then
# leave the ring (almost) untouched (src/safety/README.md, Do no harm).
# The uneven start of the tests and tools/safety_harm.sh moves these start points along the circle.
name: dense_ring30
world: worlds/field.xml
duration_s: 150
seed: 33
flight: {altitude_m: 0.6, takeoff_s: 5, climb_rate_mps: 0.5}
target: {motion: stationary, position_m: [0, 0, 0]}
vehicle_defaults:
  tactic:
    type: encircle_fl
    params: {radius_m: 6.0, omega_radps: 0.05, gamma_per_s: 0.3}
vehicles:
  - {name: uav1, position_m: [6.0000, 0.0000, 0]}
  - {name: uav2, position_m: [5.8689, 1.2475, 0]}
  - {name: uav3, position_m: [5.4813, 2.4404, 0]}
  - {name: uav4, position_m: [4.8541, 3.5267, 0]}
  - {name: uav5, position_m: [4.0148, 4.4589, 0]}
  - {name: uav6, position_m: [3.0000, 5.1962, 0]}
  - {name: uav7, position_m: [1.8541, 5.7063, 0]}
  - {name: uav8, position_m: [0.6272, 5.9671, 0]}
  - {name: uav9, position_m: [-0.6272, 5.9671, 0]}
  - {name: uav10, position_m: [-1.8541, 5.7063, 0]}
  - {name: uav11, position_m: [-3.0000, 5.1962, 0]}
  - {name: uav12, position_m: [-4.0148, 4.4589, 0]}
  - {name: uav13, position_m: [-4.8541, 3.5267, 0]}
  - {name: uav14, position_m: [-5.4813, 2.4404, 0]}
  - {name: uav15, position_m: [-5.8689, 1.2475, 0]}
  - {name: uav16, position_m: [-6.0000, 0.0000, 0]}
  - {name: uav17, position_m: [-5.8689, -1.2475, 0]}
  - {name: uav18, position_m: [-5.4813, -2.4404, 0]}
  - {name: uav19, position_m: [-4.8541, -3.5267, 0]}
  - {name: uav20, position_m: [-4.0148, -4.4589, 0]}
  - {name: uav21, position_m: [-3.0000, -5.1962, 0]}
  - {name: uav22, position_m: [-1.8541, -5.7063, 0]}
  - {name: uav23, position_m: [-0.6272, -5.9671, 0]}
  - {name: uav24, position_m: [0.6272, -5.9671, 0]}
  - {name: uav25, position_m: [1.8541, -5.7063, 0]}
  - {name: uav26, position_m: [3.0000, -5.1962, 0]}
  - {name: uav27, position_m: [4.0148, -4.4589, 0]}
  - {name: uav28, position_m: [4.8541, -3.5267, 0]}
  - {name: uav29, position_m: [5.4813, -2.4404, 0]}
  - {name: uav30, position_m: [5.8689, -1.2475, 0]}
