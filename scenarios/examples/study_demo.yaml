# The main job's default study (`motron-sim demo`): the handover of handover_walk.yaml at three
# random-dropout levels, with the shipped Motron simulator model taking occluded joints as the
# identity (what node dropout trains) and as the last value seen, zero velocity and the oracle
# (the true future), under the forecast-aware safety layer and the ISO/TS 15066 worst case, two
# seeds each: 3 x 2 x 4 x 2 = 48 runs of 6 s on both cores, then report.html. docs/studies.md.
name: study_demo
base: handover_walk.yaml
grid:
  occlusion.0.rate: [0.0, 0.25, 0.5]
  safety.rule: [forecast, iso]
zip:
  - forecaster.type: [motron, motron, zero-velocity, oracle]
    forecaster.occluded_input: [identity, last-seen, last-seen, last-seen]
seeds: [1, 2]
report:
  occlusion: occlusion.0.rate
  video: true
