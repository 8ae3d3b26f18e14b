# The shared workcell family's base scenario (scenarios/examples/study_workcell.yaml sweeps it):
# a UR5e on a table moves parts between two stations on a raised fixture (0.53 m above the table,
# 0.7 m apart; pick and place, 0.3 s at each; the fixture itself is not modelled) while a person
# walks up to the table's far edge, holds the right hand out over the stations (a held-out Bandai
# "guide" clip), and walks back; the same three-clip story as the handover family
# (handover_family.yaml), placed at the table. Productivity is cycles per minute (a cycle: one
# visit to each station); the task is done after 4 cycles within the 20 s. No collaborative
# zone: the whole body keeps the separation.
# Why these numbers (docs/benchmark.md): with the stations at the table's height the held-out
# hand passed above the tool and no run without a safety layer touched the person, and 4 cycles
# in 14 s were out of reach even for the oracle, so neither success nor contacts could tell the
# cells apart. Here the arm without a safety layer strikes the hand, and the oracle finishes.
# Clips: Bandai Namco Research Motion datasets 1 and 2, assets/mocap, CC BY-NC 4.0.
name: workcell_family
seed: 1
duration_ms: 20000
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
  cross_point: [0.9, 0.1]
  cross_time_ms: 6000
robot:
  task: workcell
  base_position: [0.0, 0.0, 0.72]
  base_yaw_deg: 0
  stations: [[0.6, -0.35, 1.25], [0.6, 0.35, 1.25]]
  cycles: 4
  tolerance_m: 0.05
  hold_ms: 300
forecaster:
  type: motron
  checkpoint: ../../models/motron_sim_bandai.ckpt
  horizon_ms: 1000
safety:
  rule: forecast
  separation_m: 0.25
  samples: 32
  stop_risk: 0.2
  zone: none
obstacles:
  - name: table
    shape: box
    position: [0.35, 0.0, 0.36]
    size: [0.55, 0.6, 0.36]
occlusion:
  - type: random_dropout
    rate: 0.0
