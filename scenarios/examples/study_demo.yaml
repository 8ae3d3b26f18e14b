# The main job's study (`motron-sim demo`): the small edition of the closed-loop benchmark
# (docs/benchmark.md), its three families with four placements each.
# - Crossing (crossing_family.yaml): a mobile base crosses the path of a held-out walker
#   (straight, turning left, backwards) who reaches the crossing point at 4.0 or 4.4 s.
# - Reach-out handover (handover_family.yaml): a UR5e on a pedestal takes the right hand of a
#   person who walks up, holds it out (held-out guide clips) and walks back.
# - Shared workcell (workcell_family.yaml): a UR5e on a table moves parts between two stations
#   while a person reaches over them; productivity in cycles per minute.
# Each family's placements are entries of one zip group that sets the scenario's `name` (the
# family, which the report facets by), `human`, `robot`, `obstacles` and the family's settings
# together; the base is the crossing family (paths resolve against this folder). Without
# occlusion and with 30 % random joint dropout; every forecaster under the forecast rule (Motron
# with occluded joints as the identity and as the last value seen, zero and constant velocity,
# the worst-case reachable set, the oracle = the true future), the ISO rule and no safety layer:
# 12 x 2 x 8 = 192 runs on both cores, then report.html. The full benchmark: study_handover.yaml,
# study_crossing.yaml, study_workcell.yaml (docs/benchmark.md).
name: study_demo
base: crossing_family.yaml
grid:
  occlusion.0.rate: [0.0, 0.3]
zip:
  - name: [crossing, crossing, crossing, crossing, handover, handover, handover, handover, workcell, workcell, workcell, workcell]
    duration_ms: [14000, 14000, 14000, 14000, 12000, 12000, 12000, 12000, 20000, 20000, 20000, 20000]
    safety.zone: [hand, hand, hand, hand, forearm, forearm, forearm, forearm, none, none, none, none]
    safety.separation_m: [0.3, 0.3, 0.3, 0.3, 0.25, 0.25, 0.25, 0.25, 0.25, 0.25, 0.25, 0.25]
    robot:
      - {task: crossing, start: [1.5, -4.0], goal: [1.5, 3.0], cruise_speed: 1.0}
      - {task: crossing, start: [1.5, -4.0], goal: [1.5, 3.0], cruise_speed: 1.0}
      - {task: crossing, start: [1.5, -4.0], goal: [1.5, 3.0], cruise_speed: 1.0}
      - {task: crossing, start: [1.5, -4.0], goal: [1.5, 3.0], cruise_speed: 1.0}
      - {task: handover, base_position: [0.0, 0.0, 0.8], base_yaw_deg: 0, hand: right_hand, lead_ms: 400, tolerance_m: 0.12, hold_ms: 200}
      - {task: handover, base_position: [0.0, 0.0, 0.8], base_yaw_deg: 0, hand: right_hand, lead_ms: 400, tolerance_m: 0.12, hold_ms: 200}
      - {task: handover, base_position: [0.0, 0.0, 0.8], base_yaw_deg: 0, hand: right_hand, lead_ms: 400, tolerance_m: 0.12, hold_ms: 200}
      - {task: handover, base_position: [0.0, 0.0, 0.8], base_yaw_deg: 0, hand: right_hand, lead_ms: 400, tolerance_m: 0.12, hold_ms: 200}
      - {task: workcell, base_position: [0.0, 0.0, 0.72], base_yaw_deg: 0, stations: [[0.6, -0.35, 1.25], [0.6, 0.35, 1.25]], cycles: 4, tolerance_m: 0.05, hold_ms: 300}
      - {task: workcell, base_position: [0.0, 0.0, 0.72], base_yaw_deg: 0, stations: [[0.6, -0.35, 1.25], [0.6, 0.35, 1.25]], cycles: 4, tolerance_m: 0.05, hold_ms: 300}
      - {task: workcell, base_position: [0.0, 0.0, 0.72], base_yaw_deg: 0, stations: [[0.6, -0.35, 1.25], [0.6, 0.35, 1.25]], cycles: 4, tolerance_m: 0.05, hold_ms: 300}
      - {task: workcell, base_position: [0.0, 0.0, 0.72], base_yaw_deg: 0, stations: [[0.6, -0.35, 1.25], [0.6, 0.35, 1.25]], cycles: 4, tolerance_m: 0.05, hold_ms: 300}
    obstacles:
      - []
      - []
      - []
      - []
      - [{name: pedestal, shape: box, position: [0.0, 0.0, 0.4], size: [0.2, 0.2, 0.4]}]
      - [{name: pedestal, shape: box, position: [0.0, 0.0, 0.4], size: [0.2, 0.2, 0.4]}]
      - [{name: pedestal, shape: box, position: [0.0, 0.0, 0.4], size: [0.2, 0.2, 0.4]}]
      - [{name: pedestal, shape: box, position: [0.0, 0.0, 0.4], size: [0.2, 0.2, 0.4]}]
      - [{name: table, shape: box, position: [0.35, 0.0, 0.36], size: [0.55, 0.6, 0.36]}]
      - [{name: table, shape: box, position: [0.35, 0.0, 0.36], size: [0.55, 0.6, 0.36]}]
      - [{name: table, shape: box, position: [0.35, 0.0, 0.36], size: [0.55, 0.6, 0.36]}]
      - [{name: table, shape: box, position: [0.35, 0.0, 0.36], size: [0.55, 0.6, 0.36]}]
    human:
      - {clip: ../../assets/mocap/dataset-2_walk_normal_001.bvh.gz, yaw_deg: 90, time_offset_ms: 0, cross_point: [1.5, 0.0], cross_time_ms: 4000}
      - {clip: ../../assets/mocap/dataset-2_walk_normal_001.bvh.gz, yaw_deg: 90, time_offset_ms: 0, cross_point: [1.5, 0.0], cross_time_ms: 4400}
      - {clip: ../../assets/mocap/benchmark/dataset-2_walk-turn-left_normal_003.bvh.gz, yaw_deg: -42, time_offset_ms: -1900, cross_point: [1.5, 0.0], cross_time_ms: 4000}
      - {clip: ../../assets/mocap/benchmark/dataset-1_walk-back_active_001.bvh.gz, yaw_deg: -89, time_offset_ms: 0, cross_point: [1.5, 0.0], cross_time_ms: 4400}
      - {sequence: [{clip: ../../assets/mocap/dataset-2_walk_normal_001.bvh.gz, from_ms: 5000}, {clip: ../../assets/mocap/benchmark/dataset-1_guide_musical_001.bvh.gz}, {clip: ../../assets/mocap/benchmark/dataset-1_walk-back_active_001.bvh.gz, to_ms: 3000}], blend_ms: 600, yaw_deg: -90, cross_point: [1.1, 0.0], cross_time_ms: 6000}
      - {sequence: [{clip: ../../assets/mocap/dataset-2_walk_normal_001.bvh.gz, from_ms: 5000}, {clip: ../../assets/mocap/benchmark/dataset-1_guide_musical_001.bvh.gz}, {clip: ../../assets/mocap/benchmark/dataset-1_walk-back_active_001.bvh.gz, to_ms: 3000}], blend_ms: 600, yaw_deg: -120, cross_point: [0.953, -0.55], cross_time_ms: 6000}
      - {sequence: [{clip: ../../assets/mocap/dataset-2_walk_normal_001.bvh.gz, from_ms: 5000}, {clip: ../../assets/mocap/benchmark/dataset-1_guide_angry_001.bvh.gz}, {clip: ../../assets/mocap/benchmark/dataset-1_walk-back_active_001.bvh.gz, to_ms: 3000}], blend_ms: 600, yaw_deg: -90, cross_point: [1.1, 0.0], cross_time_ms: 6000}
      - {sequence: [{clip: ../../assets/mocap/dataset-2_walk_normal_001.bvh.gz, from_ms: 5000}, {clip: ../../assets/mocap/benchmark/dataset-1_guide_angry_001.bvh.gz}, {clip: ../../assets/mocap/benchmark/dataset-1_walk-back_active_001.bvh.gz, to_ms: 3000}], blend_ms: 600, yaw_deg: -120, cross_point: [0.953, -0.55], cross_time_ms: 6000}
      - {sequence: [{clip: ../../assets/mocap/dataset-2_walk_normal_001.bvh.gz, from_ms: 5000}, {clip: ../../assets/mocap/benchmark/dataset-1_guide_masculinity_001.bvh.gz}, {clip: ../../assets/mocap/benchmark/dataset-1_walk-back_active_001.bvh.gz, to_ms: 3000}], blend_ms: 600, yaw_deg: -90, cross_point: [0.8, -0.25], cross_time_ms: 6000}
      - {sequence: [{clip: ../../assets/mocap/dataset-2_walk_normal_001.bvh.gz, from_ms: 5000}, {clip: ../../assets/mocap/benchmark/dataset-1_guide_masculinity_001.bvh.gz}, {clip: ../../assets/mocap/benchmark/dataset-1_walk-back_active_001.bvh.gz, to_ms: 3000}], blend_ms: 600, yaw_deg: -90, cross_point: [0.9, -0.25], cross_time_ms: 6000}
      - {sequence: [{clip: ../../assets/mocap/dataset-2_walk_normal_001.bvh.gz, from_ms: 5000}, {clip: ../../assets/mocap/benchmark/dataset-1_guide_musical_001.bvh.gz}, {clip: ../../assets/mocap/benchmark/dataset-1_walk-back_active_001.bvh.gz, to_ms: 3000}], blend_ms: 600, yaw_deg: -90, cross_point: [0.9, 0.1], cross_time_ms: 6000}
      - {sequence: [{clip: ../../assets/mocap/dataset-2_walk_normal_001.bvh.gz, from_ms: 5000}, {clip: ../../assets/mocap/benchmark/dataset-1_guide_musical_001.bvh.gz}, {clip: ../../assets/mocap/benchmark/dataset-1_walk-back_active_001.bvh.gz, to_ms: 3000}], blend_ms: 600, yaw_deg: -90, cross_point: [0.8, -0.1], cross_time_ms: 6000}
  - safety.rule: [forecast, forecast, forecast, forecast, forecast, forecast, iso, none]
    forecaster.type: [motron, motron, zero-velocity, constant-velocity, none, oracle, zero-velocity, zero-velocity]
    forecaster.occluded_input: [identity, last-seen, last-seen, last-seen, last-seen, last-seen, last-seen, last-seen]
seeds: [1]
report:
  family: name
  occlusion: occlusion.0.rate
  video: true
