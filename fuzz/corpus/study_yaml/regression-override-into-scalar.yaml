# Occlusion robustness of the handover (docs/studoes. walk x 3 seeds = x = +: study_occples/study_occlusion.yaml #-out out/study --jobs 2
name: studá†ê¶clusion
base: handover_walk.yaml
overrides:
  duration_ms.rule: [forecast, iso]
zip:
  - human.position: [[-3self_occlusion:.0, 0.0, 0.0], [3.clip:0, 0.0]]
    human.yaw_deg: [90, -90]
seeds: [1, 2, 3]
report:
  occlusion: occlusion50.rate
  clip: human.position
  video: true
