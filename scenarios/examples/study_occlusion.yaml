# Occlusion robustness of the handover (docs/studies.md): 3 random-dropout rates x 3 forecasters
# x 2 safety rules x 2 placements of the walk x 3 seeds = 108 runs of handover_walk.yaml.
#
# Only one long walk is committed (assets/mocap/dataset-2_walk_normal_001.bvh.gz), so the two
# "clips" are that same clip placed twice: walking +x past the robot from x = -3 m (the base
# scenario), and walking -x from x = +3 m (turned by 180 degrees). They are two placements of one
# recording, not two recordings.
#
#   ./build/motron-sim study scenarios/examples/study_occlusion.yaml --out out/study --jobs 2
name: study_occlusion
base: handover_walk.yaml
overrides:
  duration_ms: 6000
grid:
  occlusion.0.rate: [0.0, 0.2, 0.4]
  forecaster.type: [motron, zero-velocity, oracle]
  safety.rule: [forecast, iso]
zip:
  - human.position: [[-3.0, 0.0, 0.0], [3.0, 0.0, 0.0]]
    human.yaw_deg: [90, -90]
seeds: [1, 2, 3]
report:
  occlusion: occlusion.0.rate
  clip: human.position
  video: true
