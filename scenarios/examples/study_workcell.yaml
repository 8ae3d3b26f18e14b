# The shared workcell family of the closed-loop benchmark (docs/benchmark.md): the UR5e on its
# table moves parts between two stations while a person walks up to the table's far edge,
# reaches over the stations and walks back (workcell_family.yaml). Placements: the person stops
# 0.95 or 1.1 m from the robot's base, 0.25 m to either side of the middle, with three held-out
# hand-out clips (guide: musical, masculinity, angry). Productivity is cycles per minute (4 cycles
# complete the task). Without occlusion and with 30 % random joint dropout; the cells of the
# other families: 2 x 3 x 4 x 8 = 192 runs.
#   ./build/motron-sim study scenarios/examples/study_workcell.yaml --out out/workcell --jobs 2
name: study_workcell
base: workcell_family.yaml
grid:
  occlusion.0.rate: [0.0, 0.3]
  human.sequence.1.clip:
    - ../../assets/mocap/benchmark/dataset-1_guide_musical_001.bvh.gz
    - ../../assets/mocap/benchmark/dataset-1_guide_masculinity_001.bvh.gz
    - ../../assets/mocap/benchmark/dataset-1_guide_angry_001.bvh.gz
  human.cross_point: [[0.95, -0.25], [0.95, 0.25], [1.1, -0.25], [1.1, 0.25]]
zip:
  - safety.rule: [forecast, forecast, forecast, forecast, forecast, forecast, iso, none]
    forecaster.type: [motron, motron, zero-velocity, constant-velocity, none, oracle, zero-velocity, zero-velocity]
    forecaster.occluded_input: [identity, last-seen, last-seen, last-seen, last-seen, last-seen, last-seen, last-seen]
seeds: [1]
report:
  occlusion: occlusion.0.rate
  clip: human.sequence.1.clip
  video: true
