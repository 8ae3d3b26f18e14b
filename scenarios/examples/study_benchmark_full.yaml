# The full closed-loop benchmark as one study, sized for a cluster (docs/benchmark.md): the three
# families' placements of study_crossing.yaml (32), study_handover.yaml (18) and
# study_workcell.yaml (6) as one zip group that sets each run's `name` (the family, which the
# report facets by), `human`, `robot`, `obstacles` and the family's settings, as the demo study
# does; both occlusion levels, the eight cells, and five seeds (the seed draws the occlusion and
# Motron's samples): 56 x 2 x 8 x 5 = 4480 runs, about 2 core-hours. On a Slurm
# cluster (docs/studies.md):
#   scripts/slurm_study.sh scenarios/examples/study_benchmark_full.yaml /scratch/$USER/bench 16 4
# On one machine: ./build/motron-sim study scenarios/examples/study_benchmark_full.yaml --out out/bench --jobs N
name: study_benchmark_full
base: crossing_family.yaml
grid:
  occlusion.0.rate: [0.0, 0.3]
zip:
  - name: [crossing, crossing, crossing, crossing, crossing, crossing, crossing, crossing, crossing, crossing, crossing, crossing, crossing, crossing, crossing, crossing, crossing, crossing, crossing, crossing, crossing, crossing, crossing, crossing, crossing, crossing, crossing, crossing, crossing, crossing, crossing, crossing, handover, handover, handover, handover, handover, handover, handover, handover, handover, handover, handover, handover, handover, handover, handover, handover, handover, handover, workcell, workcell, workcell, workcell, workcell, workcell]
    duration_ms: [14000, 14000, 14000, 14000, 14000, 14000, 14000, 14000, 14000, 14000, 14000, 14000, 14000, 14000, 14000, 14000, 14000, 14000, 14000, 14000, 14000, 14000, 14000, 14000, 14000, 14000, 14000, 14000, 14000, 14000, 14000, 14000, 12000, 12000, 12000, 12000, 12000, 12000, 12000, 12000, 12000, 12000, 12000, 12000, 12000, 12000, 12000, 12000, 12000, 12000, 20000, 20000, 20000, 20000, 20000, 20000]
    safety.zone: [hand, hand, hand, hand, hand, hand, hand, hand, hand, hand, hand, hand, hand, hand, hand, hand, hand, hand, hand, hand, hand, hand, hand, hand, hand, hand, hand, hand, hand, hand, hand, hand, forearm, forearm, forearm, forearm, forearm, forearm, forearm, forearm, forearm, forearm, forearm, forearm, forearm, forearm, forearm, forearm, forearm, forearm, none, none, none, none, none, none]
    safety.separation_m: [0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.25, 0.25, 0.25, 0.25, 0.25, 0.25, 0.25, 0.25, 0.25, 0.25, 0.25, 0.25, 0.25, 0.25, 0.25, 0.25, 0.25, 0.25, 0.25, 0.25, 0.25, 0.25, 0.25, 0.25]
    robot:
      - {task: crossing, start: [1.5, -4.0], goal: [1.5, 3.0], cruise_speed: 1.0}
      - {task: crossing, start: [1.5, -4.0], goal: [1.5, 3.0], cruise_speed: 1.0}
      - {task: crossing, start: [1.5, -4.0], goal: [1.5, 3.0], cruise_speed: 1.0}
      - {task: crossing, start: [1.5, -4.0], goal: [1.5, 3.0], cruise_speed: 1.0}
      - {task: crossing, start: [1.5, -4.0], goal: [1.5, 3.0], cruise_speed: 1.0}
      - {task: crossing, start: [1.5, -4.0], goal: [1.5, 3.0], cruise_speed: 1.0}
      - {task: crossing, start: [1.5, -4.0], goal: [1.5, 3.0], cruise_speed: 1.0}
      - {task: crossing, start: [1.5, -4.0], goal: [1.5, 3.0], cruise_speed: 1.0}
      - {task: crossing, start: [1.5, -4.0], goal: [1.5, 3.0], cruise_speed: 1.0}
      - {task: crossing, start: [1.5, -4.0], goal: [1.5, 3.0], cruise_speed: 1.0}
      - {task: crossing, start: [1.5, -4.0], goal: [1.5, 3.0], cruise_speed: 1.0}
      - {task: crossing, start: [1.5, -4.0], goal: [1.5, 3.0], cruise_speed: 1.0}
      - {task: crossing, start: [1.5, -4.0], goal: [1.5, 3.0], cruise_speed: 1.0}
      - {task: crossing, start: [1.5, -4.0], goal: [1.5, 3.0], cruise_speed: 1.0}
      - {task: crossing, start: [1.5, -4.0], goal: [1.5, 3.0], cruise_speed: 1.0}
      - {task: crossing, start: [1.5, -4.0], goal: [1.5, 3.0], cruise_speed: 1.0}
      - {task: crossing, start: [1.5, -4.0], goal: [1.5, 3.0], cruise_speed: 1.0}
      - {task: crossing, start: [1.5, -4.0], goal: [1.5, 3.0], cruise_speed: 1.0}
      - {task: crossing, start: [1.5, -4.0], goal: [1.5, 3.0], cruise_speed: 1.0}
      - {task: crossing, start: [1.5, -4.0], goal: [1.5, 3.0], cruise_speed: 1.0}
      - {task: crossing, start: [1.5, -4.0], goal: [1.5, 3.0], cruise_speed: 1.0}
      - {task: crossing, start: [1.5, -4.0], goal: [1.5, 3.0], cruise_speed: 1.0}
      - {task: crossing, start: [1.5, -4.0], goal: [1.5, 3.0], cruise_speed: 1.0}
      - {task: crossing, start: [1.5, -4.0], goal: [1.5, 3.0], cruise_speed: 1.0}
      - {task: crossing, start: [1.5, -4.0], goal: [1.5, 3.0], cruise_speed: 1.0}
      - {task: crossing, start: [1.5, -4.0], goal: [1.5, 3.0], cruise_speed: 1.0}
      - {task: crossing, start: [1.5, -4.0], goal: [1.5, 3.0], cruise_speed: 1.0}
      - {task: crossing, start: [1.5, -4.0], goal: [1.5, 3.0], cruise_speed: 1.0}
      - {task: crossing, start: [1.5, -4.0], goal: [1.5, 3.0], cruise_speed: 1.0}
      - {task: crossing, start: [1.5, -4.0], goal: [1.5, 3.0], cruise_speed: 1.0}
      - {task: crossing, start: [1.5, -4.0], goal: [1.5, 3.0], cruise_speed: 1.0}
      - {task: crossing, start: [1.5, -4.0], goal: [1.5, 3.0], cruise_speed: 1.0}
      - {task: handover, base_position: [0.0, 0.0, 0.8], base_yaw_deg: 0, hand: right_hand, lead_ms: 400, tolerance_m: 0.12, hold_ms: 200}
      - {task: handover, base_position: [0.0, 0.0, 0.8], base_yaw_deg: 0, hand: right_hand, lead_ms: 400, tolerance_m: 0.12, hold_ms: 200}
      - {task: handover, base_position: [0.0, 0.0, 0.8], base_yaw_deg: 0, hand: right_hand, lead_ms: 400, tolerance_m: 0.12, hold_ms: 200}
      - {task: handover, base_position: [0.0, 0.0, 0.8], base_yaw_deg: 0, hand: right_hand, lead_ms: 400, tolerance_m: 0.12, hold_ms: 200}
      - {task: handover, base_position: [0.0, 0.0, 0.8], base_yaw_deg: 0, hand: right_hand, lead_ms: 400, tolerance_m: 0.12, hold_ms: 200}
      - {task: handover, base_position: [0.0, 0.0, 0.8], base_yaw_deg: 0, hand: right_hand, lead_ms: 400, tolerance_m: 0.12, hold_ms: 200}
      - {task: handover, base_position: [0.0, 0.0, 0.8], base_yaw_deg: 0, hand: right_hand, lead_ms: 400, tolerance_m: 0.12, hold_ms: 200}
      - {task: handover, base_position: [0.0, 0.0, 0.8], base_yaw_deg: 0, hand: right_hand, lead_ms: 400, tolerance_m: 0.12, hold_ms: 200}
      - {task: handover, base_position: [0.0, 0.0, 0.8], base_yaw_deg: 0, hand: right_hand, lead_ms: 400, tolerance_m: 0.12, hold_ms: 200}
      - {task: handover, base_position: [0.0, 0.0, 0.8], base_yaw_deg: 0, hand: right_hand, lead_ms: 400, tolerance_m: 0.12, hold_ms: 200}
      - {task: handover, base_position: [0.0, 0.0, 0.8], base_yaw_deg: 0, hand: right_hand, lead_ms: 400, tolerance_m: 0.12, hold_ms: 200}
      - {task: handover, base_position: [0.0, 0.0, 0.8], base_yaw_deg: 0, hand: right_hand, lead_ms: 400, tolerance_m: 0.12, hold_ms: 200}
      - {task: handover, base_position: [0.0, 0.0, 0.8], base_yaw_deg: 0, hand: right_hand, lead_ms: 400, tolerance_m: 0.12, hold_ms: 200}
      - {task: handover, base_position: [0.0, 0.0, 0.8], base_yaw_deg: 0, hand: right_hand, lead_ms: 400, tolerance_m: 0.12, hold_ms: 200}
      - {task: handover, base_position: [0.0, 0.0, 0.8], base_yaw_deg: 0, hand: right_hand, lead_ms: 400, tolerance_m: 0.12, hold_ms: 200}
      - {task: handover, base_position: [0.0, 0.0, 0.8], base_yaw_deg: 0, hand: right_hand, lead_ms: 400, tolerance_m: 0.12, hold_ms: 200}
      - {task: handover, base_position: [0.0, 0.0, 0.8], base_yaw_deg: 0, hand: right_hand, lead_ms: 400, tolerance_m: 0.12, hold_ms: 200}
      - {task: handover, base_position: [0.0, 0.0, 0.8], base_yaw_deg: 0, hand: right_hand, lead_ms: 400, tolerance_m: 0.12, hold_ms: 200}
      - {task: workcell, base_position: [0.0, 0.0, 0.72], base_yaw_deg: 0, stations: [[0.6, -0.35, 1.25], [0.6, 0.35, 1.25]], cycles: 4, tolerance_m: 0.05, hold_ms: 300}
      - {task: workcell, base_position: [0.0, 0.0, 0.72], base_yaw_deg: 0, stations: [[0.6, -0.35, 1.25], [0.6, 0.35, 1.25]], cycles: 4, tolerance_m: 0.05, hold_ms: 300}
      - {task: workcell, base_position: [0.0, 0.0, 0.72], base_yaw_deg: 0, stations: [[0.6, -0.35, 1.25], [0.6, 0.35, 1.25]], cycles: 4, tolerance_m: 0.05, hold_ms: 300}
      - {task: workcell, base_position: [0.0, 0.0, 0.72], base_yaw_deg: 0, stations: [[0.6, -0.35, 1.25], [0.6, 0.35, 1.25]], cycles: 4, tolerance_m: 0.05, hold_ms: 300}
      - {task: workcell, base_position: [0.0, 0.0, 0.72], base_yaw_deg: 0, stations: [[0.6, -0.35, 1.25], [0.6, 0.35, 1.25]], cycles: 4, tolerance_m: 0.05, hold_ms: 300}
      - {task: workcell, base_position: [0.0, 0.0, 0.72], base_yaw_deg: 0, stations: [[0.6, -0.35, 1.25], [0.6, 0.35, 1.25]], cycles: 4, tolerance_m: 0.05, hold_ms: 300}
    obstacles:
      - []
      - []
      - []
      - []
      - []
      - []
      - []
      - []
      - []
      - []
      - []
      - []
      - []
      - []
      - []
      - []
      - []
      - []
      - []
      - []
      - []
      - []
      - []
      - []
      - []
      - []
      - []
      - []
      - []
      - []
      - []
      - []
      - [{name: pedestal, shape: box, position: [0.0, 0.0, 0.4], size: [0.2, 0.2, 0.4]}]
      - [{name: pedestal, shape: box, position: [0.0, 0.0, 0.4], size: [0.2, 0.2, 0.4]}]
      - [{name: pedestal, shape: box, position: [0.0, 0.0, 0.4], size: [0.2, 0.2, 0.4]}]
      - [{name: pedestal, shape: box, position: [0.0, 0.0, 0.4], size: [0.2, 0.2, 0.4]}]
      - [{name: pedestal, shape: box, position: [0.0, 0.0, 0.4], size: [0.2, 0.2, 0.4]}]
      - [{name: pedestal, shape: box, position: [0.0, 0.0, 0.4], size: [0.2, 0.2, 0.4]}]
      - [{name: pedestal, shape: box, position: [0.0, 0.0, 0.4], size: [0.2, 0.2, 0.4]}]
      - [{name: pedestal, shape: box, position: [0.0, 0.0, 0.4], size: [0.2, 0.2, 0.4]}]
      - [{name: pedestal, shape: box, position: [0.0, 0.0, 0.4], size: [0.2, 0.2, 0.4]}]
      - [{name: pedestal, shape: box, position: [0.0, 0.0, 0.4], size: [0.2, 0.2, 0.4]}]
      - [{name: pedestal, shape: box, position: [0.0, 0.0, 0.4], size: [0.2, 0.2, 0.4]}]
      - [{name: pedestal, shape: box, position: [0.0, 0.0, 0.4], size: [0.2, 0.2, 0.4]}]
      - [{name: pedestal, shape: box, position: [0.0, 0.0, 0.4], size: [0.2, 0.2, 0.4]}]
      - [{name: pedestal, shape: box, position: [0.0, 0.0, 0.4], size: [0.2, 0.2, 0.4]}]
      - [{name: pedestal, shape: box, position: [0.0, 0.0, 0.4], size: [0.2, 0.2, 0.4]}]
      - [{name: pedestal, shape: box, position: [0.0, 0.0, 0.4], size: [0.2, 0.2, 0.4]}]
      - [{name: pedestal, shape: box, position: [0.0, 0.0, 0.4], size: [0.2, 0.2, 0.4]}]
      - [{name: pedestal, shape: box, position: [0.0, 0.0, 0.4], size: [0.2, 0.2, 0.4]}]
      - [{name: table, shape: box, position: [0.35, 0.0, 0.36], size: [0.55, 0.6, 0.36]}]
      - [{name: table, shape: box, position: [0.35, 0.0, 0.36], size: [0.55, 0.6, 0.36]}]
      - [{name: table, shape: box, position: [0.35, 0.0, 0.36], size: [0.55, 0.6, 0.36]}]
      - [{name: table, shape: box, position: [0.35, 0.0, 0.36], size: [0.55, 0.6, 0.36]}]
      - [{name: table, shape: box, position: [0.35, 0.0, 0.36], size: [0.55, 0.6, 0.36]}]
      - [{name: table, shape: box, position: [0.35, 0.0, 0.36], size: [0.55, 0.6, 0.36]}]
    human:
      - {clip: ../../assets/mocap/dataset-2_walk_normal_001.bvh.gz, yaw_deg: 90, time_offset_ms: 0, cross_point: [1.5, 0.0], cross_time_ms: 3600}
      - {clip: ../../assets/mocap/dataset-2_walk_normal_001.bvh.gz, yaw_deg: 90, time_offset_ms: 0, cross_point: [1.5, 0.0], cross_time_ms: 4000}
      - {clip: ../../assets/mocap/dataset-2_walk_normal_001.bvh.gz, yaw_deg: 90, time_offset_ms: 0, cross_point: [1.5, 0.0], cross_time_ms: 4400}
      - {clip: ../../assets/mocap/dataset-2_walk_normal_001.bvh.gz, yaw_deg: 90, time_offset_ms: 0, cross_point: [1.5, 0.0], cross_time_ms: 4800}
      - {clip: ../../assets/mocap/benchmark/dataset-2_walk_active_001.bvh.gz, yaw_deg: 90, time_offset_ms: 0, cross_point: [1.5, 0.0], cross_time_ms: 3600}
      - {clip: ../../assets/mocap/benchmark/dataset-2_walk_active_001.bvh.gz, yaw_deg: 90, time_offset_ms: 0, cross_point: [1.5, 0.0], cross_time_ms: 4000}
      - {clip: ../../assets/mocap/benchmark/dataset-2_walk_active_001.bvh.gz, yaw_deg: 90, time_offset_ms: 0, cross_point: [1.5, 0.0], cross_time_ms: 4400}
      - {clip: ../../assets/mocap/benchmark/dataset-2_walk_active_001.bvh.gz, yaw_deg: 90, time_offset_ms: 0, cross_point: [1.5, 0.0], cross_time_ms: 4800}
      - {clip: ../../assets/mocap/benchmark/dataset-2_walk_feminine_001.bvh.gz, yaw_deg: -90, time_offset_ms: 0, cross_point: [1.5, 0.0], cross_time_ms: 3600}
      - {clip: ../../assets/mocap/benchmark/dataset-2_walk_feminine_001.bvh.gz, yaw_deg: -90, time_offset_ms: 0, cross_point: [1.5, 0.0], cross_time_ms: 4000}
      - {clip: ../../assets/mocap/benchmark/dataset-2_walk_feminine_001.bvh.gz, yaw_deg: -90, time_offset_ms: 0, cross_point: [1.5, 0.0], cross_time_ms: 4400}
      - {clip: ../../assets/mocap/benchmark/dataset-2_walk_feminine_001.bvh.gz, yaw_deg: -90, time_offset_ms: 0, cross_point: [1.5, 0.0], cross_time_ms: 4800}
      - {clip: ../../assets/mocap/benchmark/dataset-2_walk-turn-left_normal_003.bvh.gz, yaw_deg: -42, time_offset_ms: -1900, cross_point: [1.5, 0.0], cross_time_ms: 3600}
      - {clip: ../../assets/mocap/benchmark/dataset-2_walk-turn-left_normal_003.bvh.gz, yaw_deg: -42, time_offset_ms: -1900, cross_point: [1.5, 0.0], cross_time_ms: 4000}
      - {clip: ../../assets/mocap/benchmark/dataset-2_walk-turn-left_normal_003.bvh.gz, yaw_deg: -42, time_offset_ms: -1900, cross_point: [1.5, 0.0], cross_time_ms: 4400}
      - {clip: ../../assets/mocap/benchmark/dataset-2_walk-turn-left_normal_003.bvh.gz, yaw_deg: -42, time_offset_ms: -1900, cross_point: [1.5, 0.0], cross_time_ms: 4800}
      - {clip: ../../assets/mocap/benchmark/dataset-2_walk-turn-left_active_001.bvh.gz, yaw_deg: -41, time_offset_ms: -1900, cross_point: [1.5, 0.0], cross_time_ms: 3600}
      - {clip: ../../assets/mocap/benchmark/dataset-2_walk-turn-left_active_001.bvh.gz, yaw_deg: -41, time_offset_ms: -1900, cross_point: [1.5, 0.0], cross_time_ms: 4000}
      - {clip: ../../assets/mocap/benchmark/dataset-2_walk-turn-left_active_001.bvh.gz, yaw_deg: -41, time_offset_ms: -1900, cross_point: [1.5, 0.0], cross_time_ms: 4400}
      - {clip: ../../assets/mocap/benchmark/dataset-2_walk-turn-left_active_001.bvh.gz, yaw_deg: -41, time_offset_ms: -1900, cross_point: [1.5, 0.0], cross_time_ms: 4800}
      - {clip: ../../assets/mocap/benchmark/dataset-2_walk-turn-right_normal_002.bvh.gz, yaw_deg: 128, time_offset_ms: -1900, cross_point: [1.5, 0.0], cross_time_ms: 3600}
      - {clip: ../../assets/mocap/benchmark/dataset-2_walk-turn-right_normal_002.bvh.gz, yaw_deg: 128, time_offset_ms: -1900, cross_point: [1.5, 0.0], cross_time_ms: 4000}
      - {clip: ../../assets/mocap/benchmark/dataset-2_walk-turn-right_normal_002.bvh.gz, yaw_deg: 128, time_offset_ms: -1900, cross_point: [1.5, 0.0], cross_time_ms: 4400}
      - {clip: ../../assets/mocap/benchmark/dataset-2_walk-turn-right_normal_002.bvh.gz, yaw_deg: 128, time_offset_ms: -1900, cross_point: [1.5, 0.0], cross_time_ms: 4800}
      - {clip: ../../assets/mocap/benchmark/dataset-2_walk-turn-right_active_001.bvh.gz, yaw_deg: 132, time_offset_ms: -1900, cross_point: [1.5, 0.0], cross_time_ms: 3600}
      - {clip: ../../assets/mocap/benchmark/dataset-2_walk-turn-right_active_001.bvh.gz, yaw_deg: 132, time_offset_ms: -1900, cross_point: [1.5, 0.0], cross_time_ms: 4000}
      - {clip: ../../assets/mocap/benchmark/dataset-2_walk-turn-right_active_001.bvh.gz, yaw_deg: 132, time_offset_ms: -1900, cross_point: [1.5, 0.0], cross_time_ms: 4400}
      - {clip: ../../assets/mocap/benchmark/dataset-2_walk-turn-right_active_001.bvh.gz, yaw_deg: 132, time_offset_ms: -1900, cross_point: [1.5, 0.0], cross_time_ms: 4800}
      - {clip: ../../assets/mocap/benchmark/dataset-1_walk-back_active_001.bvh.gz, yaw_deg: -89, time_offset_ms: 0, cross_point: [1.5, 0.0], cross_time_ms: 3600}
      - {clip: ../../assets/mocap/benchmark/dataset-1_walk-back_active_001.bvh.gz, yaw_deg: -89, time_offset_ms: 0, cross_point: [1.5, 0.0], cross_time_ms: 4000}
      - {clip: ../../assets/mocap/benchmark/dataset-1_walk-back_active_001.bvh.gz, yaw_deg: -89, time_offset_ms: 0, cross_point: [1.5, 0.0], cross_time_ms: 4400}
      - {clip: ../../assets/mocap/benchmark/dataset-1_walk-back_active_001.bvh.gz, yaw_deg: -89, time_offset_ms: 0, cross_point: [1.5, 0.0], cross_time_ms: 4800}
      - {sequence: [{clip: ../../assets/mocap/dataset-2_walk_normal_001.bvh.gz, from_ms: 5000}, {clip: ../../assets/mocap/benchmark/dataset-1_guide_musical_001.bvh.gz}, {clip: ../../assets/mocap/benchmark/dataset-1_walk-back_active_001.bvh.gz, to_ms: 3000}], blend_ms: 600, yaw_deg: -120, cross_point: [0.823, -0.475], cross_time_ms: 6000}
      - {sequence: [{clip: ../../assets/mocap/dataset-2_walk_normal_001.bvh.gz, from_ms: 5000}, {clip: ../../assets/mocap/benchmark/dataset-1_guide_musical_001.bvh.gz}, {clip: ../../assets/mocap/benchmark/dataset-1_walk-back_active_001.bvh.gz, to_ms: 3000}], blend_ms: 600, yaw_deg: -90, cross_point: [0.950, 0.000], cross_time_ms: 6000}
      - {sequence: [{clip: ../../assets/mocap/dataset-2_walk_normal_001.bvh.gz, from_ms: 5000}, {clip: ../../assets/mocap/benchmark/dataset-1_guide_musical_001.bvh.gz}, {clip: ../../assets/mocap/benchmark/dataset-1_walk-back_active_001.bvh.gz, to_ms: 3000}], blend_ms: 600, yaw_deg: -120, cross_point: [0.953, -0.550], cross_time_ms: 6000}
      - {sequence: [{clip: ../../assets/mocap/dataset-2_walk_normal_001.bvh.gz, from_ms: 5000}, {clip: ../../assets/mocap/benchmark/dataset-1_guide_musical_001.bvh.gz}, {clip: ../../assets/mocap/benchmark/dataset-1_walk-back_active_001.bvh.gz, to_ms: 3000}], blend_ms: 600, yaw_deg: -90, cross_point: [1.100, 0.000], cross_time_ms: 6000}
      - {sequence: [{clip: ../../assets/mocap/dataset-2_walk_normal_001.bvh.gz, from_ms: 5000}, {clip: ../../assets/mocap/benchmark/dataset-1_guide_musical_001.bvh.gz}, {clip: ../../assets/mocap/benchmark/dataset-1_walk-back_active_001.bvh.gz, to_ms: 3000}], blend_ms: 600, yaw_deg: -120, cross_point: [1.083, -0.625], cross_time_ms: 6000}
      - {sequence: [{clip: ../../assets/mocap/dataset-2_walk_normal_001.bvh.gz, from_ms: 5000}, {clip: ../../assets/mocap/benchmark/dataset-1_guide_musical_001.bvh.gz}, {clip: ../../assets/mocap/benchmark/dataset-1_walk-back_active_001.bvh.gz, to_ms: 3000}], blend_ms: 600, yaw_deg: -90, cross_point: [1.250, 0.000], cross_time_ms: 6000}
      - {sequence: [{clip: ../../assets/mocap/dataset-2_walk_normal_001.bvh.gz, from_ms: 5000}, {clip: ../../assets/mocap/benchmark/dataset-1_guide_masculinity_001.bvh.gz}, {clip: ../../assets/mocap/benchmark/dataset-1_walk-back_active_001.bvh.gz, to_ms: 3000}], blend_ms: 600, yaw_deg: -120, cross_point: [0.823, -0.475], cross_time_ms: 6000}
      - {sequence: [{clip: ../../assets/mocap/dataset-2_walk_normal_001.bvh.gz, from_ms: 5000}, {clip: ../../assets/mocap/benchmark/dataset-1_guide_masculinity_001.bvh.gz}, {clip: ../../assets/mocap/benchmark/dataset-1_walk-back_active_001.bvh.gz, to_ms: 3000}], blend_ms: 600, yaw_deg: -90, cross_point: [0.950, 0.000], cross_time_ms: 6000}
      - {sequence: [{clip: ../../assets/mocap/dataset-2_walk_normal_001.bvh.gz, from_ms: 5000}, {clip: ../../assets/mocap/benchmark/dataset-1_guide_masculinity_001.bvh.gz}, {clip: ../../assets/mocap/benchmark/dataset-1_walk-back_active_001.bvh.gz, to_ms: 3000}], blend_ms: 600, yaw_deg: -120, cross_point: [0.953, -0.550], cross_time_ms: 6000}
      - {sequence: [{clip: ../../assets/mocap/dataset-2_walk_normal_001.bvh.gz, from_ms: 5000}, {clip: ../../assets/mocap/benchmark/dataset-1_guide_masculinity_001.bvh.gz}, {clip: ../../assets/mocap/benchmark/dataset-1_walk-back_active_001.bvh.gz, to_ms: 3000}], blend_ms: 600, yaw_deg: -90, cross_point: [1.100, 0.000], cross_time_ms: 6000}
      - {sequence: [{clip: ../../assets/mocap/dataset-2_walk_normal_001.bvh.gz, from_ms: 5000}, {clip: ../../assets/mocap/benchmark/dataset-1_guide_masculinity_001.bvh.gz}, {clip: ../../assets/mocap/benchmark/dataset-1_walk-back_active_001.bvh.gz, to_ms: 3000}], blend_ms: 600, yaw_deg: -120, cross_point: [1.083, -0.625], cross_time_ms: 6000}
      - {sequence: [{clip: ../../assets/mocap/dataset-2_walk_normal_001.bvh.gz, from_ms: 5000}, {clip: ../../assets/mocap/benchmark/dataset-1_guide_masculinity_001.bvh.gz}, {clip: ../../assets/mocap/benchmark/dataset-1_walk-back_active_001.bvh.gz, to_ms: 3000}], blend_ms: 600, yaw_deg: -90, cross_point: [1.250, 0.000], cross_time_ms: 6000}
      - {sequence: [{clip: ../../assets/mocap/dataset-2_walk_normal_001.bvh.gz, from_ms: 5000}, {clip: ../../assets/mocap/benchmark/dataset-1_guide_angry_001.bvh.gz}, {clip: ../../assets/mocap/benchmark/dataset-1_walk-back_active_001.bvh.gz, to_ms: 3000}], blend_ms: 600, yaw_deg: -120, cross_point: [0.823, -0.475], cross_time_ms: 6000}
      - {sequence: [{clip: ../../assets/mocap/dataset-2_walk_normal_001.bvh.gz, from_ms: 5000}, {clip: ../../assets/mocap/benchmark/dataset-1_guide_angry_001.bvh.gz}, {clip: ../../assets/mocap/benchmark/dataset-1_walk-back_active_001.bvh.gz, to_ms: 3000}], blend_ms: 600, yaw_deg: -90, cross_point: [0.950, 0.000], cross_time_ms: 6000}
      - {sequence: [{clip: ../../assets/mocap/dataset-2_walk_normal_001.bvh.gz, from_ms: 5000}, {clip: ../../assets/mocap/benchmark/dataset-1_guide_angry_001.bvh.gz}, {clip: ../../assets/mocap/benchmark/dataset-1_walk-back_active_001.bvh.gz, to_ms: 3000}], blend_ms: 600, yaw_deg: -120, cross_point: [0.953, -0.550], cross_time_ms: 6000}
      - {sequence: [{clip: ../../assets/mocap/dataset-2_walk_normal_001.bvh.gz, from_ms: 5000}, {clip: ../../assets/mocap/benchmark/dataset-1_guide_angry_001.bvh.gz}, {clip: ../../assets/mocap/benchmark/dataset-1_walk-back_active_001.bvh.gz, to_ms: 3000}], blend_ms: 600, yaw_deg: -90, cross_point: [1.100, 0.000], cross_time_ms: 6000}
      - {sequence: [{clip: ../../assets/mocap/dataset-2_walk_normal_001.bvh.gz, from_ms: 5000}, {clip: ../../assets/mocap/benchmark/dataset-1_guide_angry_001.bvh.gz}, {clip: ../../assets/mocap/benchmark/dataset-1_walk-back_active_001.bvh.gz, to_ms: 3000}], blend_ms: 600, yaw_deg: -120, cross_point: [1.083, -0.625], cross_time_ms: 6000}
      - {sequence: [{clip: ../../assets/mocap/dataset-2_walk_normal_001.bvh.gz, from_ms: 5000}, {clip: ../../assets/mocap/benchmark/dataset-1_guide_angry_001.bvh.gz}, {clip: ../../assets/mocap/benchmark/dataset-1_walk-back_active_001.bvh.gz, to_ms: 3000}], blend_ms: 600, yaw_deg: -90, cross_point: [1.250, 0.000], cross_time_ms: 6000}
      - {sequence: [{clip: ../../assets/mocap/dataset-2_walk_normal_001.bvh.gz, from_ms: 5000}, {clip: ../../assets/mocap/benchmark/dataset-1_guide_masculinity_001.bvh.gz}, {clip: ../../assets/mocap/benchmark/dataset-1_walk-back_active_001.bvh.gz, to_ms: 3000}], blend_ms: 600, yaw_deg: -90, cross_point: [0.8, -0.25], cross_time_ms: 6000}
      - {sequence: [{clip: ../../assets/mocap/dataset-2_walk_normal_001.bvh.gz, from_ms: 5000}, {clip: ../../assets/mocap/benchmark/dataset-1_guide_masculinity_001.bvh.gz}, {clip: ../../assets/mocap/benchmark/dataset-1_walk-back_active_001.bvh.gz, to_ms: 3000}], blend_ms: 600, yaw_deg: -90, cross_point: [0.9, -0.25], cross_time_ms: 6000}
      - {sequence: [{clip: ../../assets/mocap/dataset-2_walk_normal_001.bvh.gz, from_ms: 5000}, {clip: ../../assets/mocap/benchmark/dataset-1_guide_masculinity_001.bvh.gz}, {clip: ../../assets/mocap/benchmark/dataset-1_walk-back_active_001.bvh.gz, to_ms: 3000}], blend_ms: 600, yaw_deg: -90, cross_point: [0.8, -0.1], cross_time_ms: 6000}
      - {sequence: [{clip: ../../assets/mocap/dataset-2_walk_normal_001.bvh.gz, from_ms: 5000}, {clip: ../../assets/mocap/benchmark/dataset-1_guide_musical_001.bvh.gz}, {clip: ../../assets/mocap/benchmark/dataset-1_walk-back_active_001.bvh.gz, to_ms: 3000}], blend_ms: 600, yaw_deg: -90, cross_point: [0.9, 0.1], cross_time_ms: 6000}
      - {sequence: [{clip: ../../assets/mocap/dataset-2_walk_normal_001.bvh.gz, from_ms: 5000}, {clip: ../../assets/mocap/benchmark/dataset-1_guide_musical_001.bvh.gz}, {clip: ../../assets/mocap/benchmark/dataset-1_walk-back_active_001.bvh.gz, to_ms: 3000}], blend_ms: 600, yaw_deg: -90, cross_point: [0.8, -0.1], cross_time_ms: 6000}
      - {sequence: [{clip: ../../assets/mocap/dataset-2_walk_normal_001.bvh.gz, from_ms: 5000}, {clip: ../../assets/mocap/benchmark/dataset-1_guide_musical_001.bvh.gz}, {clip: ../../assets/mocap/benchmark/dataset-1_walk-back_active_001.bvh.gz, to_ms: 3000}], blend_ms: 600, yaw_deg: -90, cross_point: [0.9, -0.1], cross_time_ms: 6000}
  - safety.rule: [forecast, forecast, forecast, forecast, forecast, forecast, iso, none]
    forecaster.type: [motron, motron, zero-velocity, constant-velocity, none, oracle, zero-velocity, zero-velocity]
    forecaster.occluded_input: [identity, last-seen, last-seen, last-seen, last-seen, last-seen, last-seen, last-seen]
seeds: [1, 2, 3, 4, 5]
report:
  family: name
  occlusion: occlusion.0.rate
  video: true
