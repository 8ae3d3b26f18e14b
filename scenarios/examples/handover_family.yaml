# The reach-out handover family's base scenario (scenarios/examples/study_handover.yaml sweeps
# it): a person walks up to a UR5e standing on a pedestal, stops, holds out the right hand, then
# walks backwards away (the approach, handover and leave phases of human-robot-gym's handover).
# The story is a sequence of three held-out clips, root-aligned and cross-faded over 0.6 s
# (docs/scenarios.md, human.sequence): the last 4.1 s of a walk, a Bandai "guide" clip (the right
# hand held forward, 0.5 m from the body, for 1 to 3 s), 3 s of a backwards walk. The person's
# root stops at human.cross_point (the root passes it 6 s into the run, inside the guide clip). The arm reaches for where the forecast puts the hand 400 ms
# ahead. The hand and forearm held out are the collaborative zone (ISO/TS 15066 power and force
# limiting, safety.zone: forearm); the rest of the body, the upper arm included, keeps 0.25 m of
# separation (at 0.3 m the oracle cannot finish when the person stops 0.95 m from the robot: the
# upper arm is then inside the separation of the arm that reaches the hand).
# Clips: Bandai Namco Research Motion datasets 1 and 2, assets/mocap, CC BY-NC 4.0.
name: handover_family
seed: 1
duration_ms: 12000
control_rate_hz: 25
human:
  sequence:
    - clip: ../../assets/mocap/dataset-2_walk_normal_001.bvh.gz
      from_ms: 5000
    - clip: ../../assets/mocap/benchmark/dataset-1_guide_musical_001.bvh.gz
    - clip: ../../assets/mocap/benchmark/dataset-1_walk-back_active_001.bvh.gz
      to_ms: 3000
  blend_ms: 600
  yaw_deg: -90
  cross_point: [1.25, 0.0]
  cross_time_ms: 6000
robot:
  task: handover
  base_position: [0.0, 0.0, 0.8]
  base_yaw_deg: 0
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
  separation_m: 0.25
  samples: 32
  stop_risk: 0.2
  zone: forearm
obstacles:
  - name: pedestal
    shape: box
    position: [0.0, 0.0, 0.4]
    size: [0.2, 0.2, 0.4]
occlusion:
  - type: random_dropout
    rate: 0.0
