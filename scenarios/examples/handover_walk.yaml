# Handover to a walking person: a UR5e beside the path reaches for the walker's right hand,
# aiming where the forecast says the hand will be 400 ms ahead; the forecast-aware safety layer
# watches the rest of the body. Bandai dataset-2 walk (assets/mocap, CC BY-NC 4.0) and the
# shipped simulator model. Every field: docs/scenarios.md.
name: handover_walk
seed: 1
duration_ms: 6000
control_rate_hz: 25
human:
  clip: ../../assets/mocap/dataset-2_walk_normal_001.bvh.gz
  position: [-3.0, 0.0, 0.0]
  yaw_deg: 90
robot:
  task: handover
  base_position: [0.0, 0.75, 0.0]
  base_yaw_deg: -90
  hand: right_hand
  lead_ms: 400
  tolerance_m: 0.12
  hold_ms: 200
forecaster:
  type: motron
  checkpoint: ../../models/motron_sim_bandai.ckpt
  horizon_ms: 1000
safety:
  rule: forecast
  separation_m: 0.3
  samples: 32
  stop_risk: 0.2
occlusion:
  - type: random_dropout
    rate: 0.1
