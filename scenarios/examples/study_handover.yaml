# The reach-out handover family of the closed-loop benchmark (docs/benchmark.md): the UR5e on its
# pedestal takes the right hand of a person who walks up, holds it out and walks back
# (handover_family.yaml). Placements: the person stops 0.95, 1.1 or 1.25 m from the robot, coming
# straight at it or from 30 degrees to its right (the stop point and the heading turn together, so
# the person always faces the robot), with three held-out hand-out clips (guide: musical,
# masculinity, angry; configs/sim_bandai_holdout.yaml holds them out of the shipped model's
# training). Without occlusion and with 30 % random joint dropout. Cells: every forecaster under
# the forecast rule (Motron with occluded joints as the identity and as the last value seen, zero
# and constant velocity, the worst-case reachable set, the oracle), the ISO rule and no safety
# layer. 2 x 3 x 6 x 8 = 288 runs, about 3 minutes with --jobs 2.
#   ./build/motron-sim study scenarios/examples/study_handover.yaml --out out/handover --jobs 2
name: study_handover
base: handover_family.yaml
grid:
  occlusion.0.rate: [0.0, 0.3]
  human.sequence.1.clip:
    - ../../assets/mocap/benchmark/dataset-1_guide_musical_001.bvh.gz
    - ../../assets/mocap/benchmark/dataset-1_guide_masculinity_001.bvh.gz
    - ../../assets/mocap/benchmark/dataset-1_guide_angry_001.bvh.gz
zip:
  - human.cross_point: [[0.823, -0.475], [0.950, 0.000], [0.953, -0.550], [1.100, 0.000], [1.083, -0.625], [1.250, 0.000]]
    human.yaw_deg: [-120, -90, -120, -90, -120, -90]
  - safety.rule: [forecast, forecast, forecast, forecast, forecast, forecast, iso, none]
    forecaster.type: [motron, motron, zero-velocity, constant-velocity, none, oracle, zero-velocity, zero-velocity]
    forecaster.occluded_input: [identity, last-seen, last-seen, last-seen, last-seen, last-seen, last-seen, last-seen]
seeds: [1]
report:
  occlusion: occlusion.0.rate
  clip: human.sequence.1.clip
  video: true
