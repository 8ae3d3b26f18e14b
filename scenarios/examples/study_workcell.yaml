# The shared workcell family of the closed-loop benchmark (docs/benchmark.md): the UR5e on its
# table moves parts between two raised stations while a person walks up to the table's far edge,
# holds the right hand out over the stations and walks back (workcell_family.yaml). Placements
# (one zip group): the person stops 0.8 or 0.9 m from the robot's base, 0.25 m or 0.1 m to the
# side of the middle, with two held-out hand-out clips (guide: masculinity, musical); in each of
# the six the arm without a safety layer touches the hand. The angry guide clip is left out: its
# hand stays over the stations so long that even the oracle cannot finish 4 cycles in 24 s.
# Productivity is cycles per minute (4 cycles within the 20 s complete the task). Without
# occlusion and with 30 % random joint dropout; the cells of the other families: 2 x 6 x 8 = 96
# runs.
#   ./build/motron-sim study scenarios/examples/study_workcell.yaml --out out/workcell --jobs 2
name: study_workcell
base: workcell_family.yaml
grid:
  occlusion.0.rate: [0.0, 0.3]
zip:
  - human.sequence.1.clip:
      - ../../assets/mocap/benchmark/dataset-1_guide_masculinity_001.bvh.gz
      - ../../assets/mocap/benchmark/dataset-1_guide_masculinity_001.bvh.gz
      - ../../assets/mocap/benchmark/dataset-1_guide_masculinity_001.bvh.gz
      - ../../assets/mocap/benchmark/dataset-1_guide_musical_001.bvh.gz
      - ../../assets/mocap/benchmark/dataset-1_guide_musical_001.bvh.gz
      - ../../assets/mocap/benchmark/dataset-1_guide_musical_001.bvh.gz
    human.cross_point: [[0.8, -0.25], [0.9, -0.25], [0.8, -0.1], [0.9, 0.1], [0.8, -0.1], [0.9, -0.1]]
  - safety.rule: [forecast, forecast, forecast, forecast, forecast, forecast, iso, none]
    forecaster.type: [motron, motron, zero-velocity, constant-velocity, none, oracle, zero-velocity, zero-velocity]
    forecaster.occluded_input: [identity, last-seen, last-seen, last-seen, last-seen, last-seen, last-seen, last-seen]
seeds: [1]
report:
  occlusion: occlusion.0.rate
  clip: human.sequence.1.clip
  video: true
