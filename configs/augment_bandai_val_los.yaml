# Held-out evaluation under line-of-sight occlusion (issue 17 item 4, docs/RESULTS.md
# "Augmentation against node dropout"): the 30 validation clips of the shipped simulator model
# (configs/sim_bandai_holdout.yaml val_data), untransformed, each with the stored mask of one
# sensor placed like a scenario's default line-of-sight sensor (docs/scenarios.md: 2.5 m away,
# 1.5 m high, 90 degree cone, here 2.5 to 3.5 m and 1.2 to 1.8 m, tracking the person) behind
# up to one box the size of a robot's pedestal. Scored with
#   ./build/motron-sim augment configs/augment_bandai_val_los.yaml --out ../runs/val_los
#   ./build/motron-sim evaluate --checkpoint CKPT --data ../runs/val_los --protocol stride:5 \
#     --stored-masks --out OUT
seed: 23
copies: 1
mirror: false
max_occluded_fraction: 0.6
occlusion:
  - type: line_of_sight
    sensors: random
    count: 1
    distance_m: [2.5, 3.5]
    height_m: [1.2, 1.8]
    fov_deg: 90
    range_m: 8
    obstacles:
      count: [0, 1]
      along: [0.3, 0.6]
      lateral_m: [-0.3, 0.3]
      half_width_m: [0.2, 0.4]
      half_height_m: [0.4, 0.8]
sources:
  - ../../shared/data/bandai/set2/data/dataset-2_walk-turn-left_active_001.bvh.gz
  - ../../shared/data/bandai/set2/data/dataset-2_walk-turn-left_feminine_001.bvh.gz
  - ../../shared/data/bandai/set2/data/dataset-2_walk-turn-left_normal_003.bvh.gz
  - ../../shared/data/bandai/set2/data/dataset-2_walk-turn-right_active_001.bvh.gz
  - ../../shared/data/bandai/set2/data/dataset-2_walk-turn-right_feminine_001.bvh.gz
  - ../../shared/data/bandai/set2/data/dataset-2_walk-turn-right_normal_002.bvh.gz
  - ../../shared/data/bandai/set2/data/dataset-2_walk_active_001.bvh.gz
  - ../../shared/data/bandai/set2/data/dataset-2_walk_feminine_001.bvh.gz
  - ../../shared/data/bandai/set2/data/dataset-2_walk_normal_001.bvh.gz
  - ../../shared/data/bandai/set2/data/dataset-2_wave-both-hands_active_001.bvh.gz
  - ../../shared/data/bandai/set2/data/dataset-2_wave-both-hands_feminine_001.bvh.gz
  - ../../shared/data/bandai/set2/data/dataset-2_wave-both-hands_normal_001.bvh.gz
  - ../../shared/data/bandai/set2/data/dataset-2_wave-left-hand_active_001.bvh.gz
  - ../../shared/data/bandai/set2/data/dataset-2_wave-left-hand_feminine_001.bvh.gz
  - ../../shared/data/bandai/set2/data/dataset-2_wave-left-hand_normal_001.bvh.gz
  - ../../shared/data/bandai/set2/data/dataset-2_wave-right-hand_active_001.bvh.gz
  - ../../shared/data/bandai/set2/data/dataset-2_wave-right-hand_feminine_001.bvh.gz
  - ../../shared/data/bandai/set2/data/dataset-2_wave-right-hand_normal_001.bvh.gz
  - ../../shared/data/bandai/set1/data/dataset-1_bow_active_001.bvh.gz
  - ../../shared/data/bandai/set1/data/dataset-1_bye_active_001.bvh.gz
  - ../../shared/data/bandai/set1/data/dataset-1_byebye_active_001.bvh.gz
  - ../../shared/data/bandai/set1/data/dataset-1_guide_active_001.bvh.gz
  - ../../shared/data/bandai/set1/data/dataset-1_guide_angry_001.bvh.gz
  - ../../shared/data/bandai/set1/data/dataset-1_guide_giant_001.bvh.gz
  - ../../shared/data/bandai/set1/data/dataset-1_guide_masculinity_001.bvh.gz
  - ../../shared/data/bandai/set1/data/dataset-1_guide_musical_001.bvh.gz
  - ../../shared/data/bandai/set1/data/dataset-1_walk-back_active_001.bvh.gz
  - ../../shared/data/bandai/set1/data/dataset-1_walk-left_active_001.bvh.gz
  - ../../shared/data/bandai/set1/data/dataset-1_walk-right_active_001.bvh.gz
  - ../../shared/data/bandai/set1/data/dataset-1_walk_active_001.bvh.gz
