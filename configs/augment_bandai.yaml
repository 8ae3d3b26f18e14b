# A small augmented training set (docs/augmentation.md) from four Bandai dataset-2 clips (walk,
# walk-turn, two waves; 21-joint rig): per clip 2 copies x (plain, mirrored), each rotated
# about the vertical and time-scaled at random, with stored masks from random node dropout and
# from one sensor placed at random around the person with up to two boxes in between.
#   ./build/motron-sim augment configs/augment_bandai.yaml --out /tmp/aug_bandai
sources:
  - ../../shared/data/bandai/set2/data/dataset-2_walk_normal_002.bvh.gz
  - ../../shared/data/bandai/set2/data/dataset-2_walk-turn-left_normal_001.bvh.gz
  - ../../shared/data/bandai/set2/data/dataset-2_wave-left-hand_normal_002.bvh.gz
  - ../../shared/data/bandai/set2/data/dataset-2_wave-right-hand_normal_002.bvh.gz
seed: 8
copies: 2
mirror: true
yaw_deg: [-180, 180]
time_scale: [0.8, 1.25]
occlusion:
  - type: random_dropout
    rate: 0.1
    min_ms: 80
    max_ms: 800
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
