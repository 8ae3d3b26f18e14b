# The augmented training set of the augmentation comparison (issue 17 item 4, docs/RESULTS.md
# "Augmentation against node dropout"): every training clip of the shipped simulator model
# (configs/sim_bandai_holdout.yaml: Bandai sets 1 and 2 without its 30 validation clips, listed
# under exclude), once plain and once mirrored, each rotated about the vertical and time-scaled
# at random, with stored masks from one random line-of-sight sensor around the person and up to
# two boxes in between. A draw that hides more than 60 % of the joint-frames is drawn again.
#   ./build/motron-sim augment configs/augment_bandai_train.yaml --out /work/runs/aug_train
# (about 470 MB, a few minutes; the data's licence forbids committing it).
sources:
  - ../../shared/data/bandai/set2/data
  - ../../shared/data/bandai/set1/data
seed: 17
copies: 1
mirror: true
yaw_deg: [-180, 180]
time_scale: [0.8, 1.25]
max_occluded_fraction: 0.6
occlusion:
  - type: line_of_sight
    sensors: random
    count: 1
    distance_m: [2.5, 5]
    height_m: [0.8, 2.2]
    fov_deg: 90
    range_m: 8
    obstacles:
      count: [0, 2]
      along: [0.3, 0.7]
      lateral_m: [-0.4, 0.4]
      half_width_m: [0.15, 0.4]
      half_height_m: [0.4, 1.0]
exclude:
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
