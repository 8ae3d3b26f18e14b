# How Motron should take a joint it does not see, in the closed loop (docs/RESULTS.md): the shipped
# simulator model fed occluded joints as the identity (what node dropout trains) or as the last
# value seen, against zero velocity, under random joint dropout of 0, 25 and 50 %, on five of the
# held-out validation clips of configs/sim_bandai.yaml (four from the shared Bandai data, which
# must be at ../shared/data/bandai beside the repository); the robot is parked away and the safety
# layer is off, so only the forecast is measured. 3 x 3 x 5 x 2 = 90 runs.
#   ./build/motron-sim study scenarios/examples/study_occluded_input.yaml --out out/occluded_input --jobs 2
name: occluded_input
base: crossing_walk.yaml
overrides:
  safety.rule: none
  robot.start: [40, 40]
  robot.goal: [40, 46]
grid:
  occlusion.0.rate: [0.0, 0.25, 0.5]
zip:
  - forecaster.type: [motron, motron, zero-velocity]
    forecaster.occluded_input: [identity, last-seen, last-seen]
  - human.clip:
      - ../../assets/mocap/dataset-2_walk_normal_001.bvh.gz
      - ../../../shared/data/bandai/set2/data/dataset-2_walk_feminine_001.bvh.gz
      - ../../../shared/data/bandai/set2/data/dataset-2_wave-both-hands_normal_001.bvh.gz
      - ../../../shared/data/bandai/set2/data/dataset-2_walk-turn-left_feminine_001.bvh.gz
      - ../../../shared/data/bandai/set1/data/dataset-1_bye_active_001.bvh.gz
    duration_ms: [8900, 8100, 6500, 5100, 6000]
seeds: [1, 2]
report:
  occlusion: occlusion.0.rate
  clip: human.clip
  video: false
