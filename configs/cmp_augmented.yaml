# Augmentation comparison (issue 17 item 4, docs/RESULTS.md "Augmentation against node dropout"),
# arm 2: the augmented set of configs/augment_bandai_train.yaml (the same training clips, plain and
# mirrored, rotated, time-scaled, with stored masks from a random line-of-sight sensor and boxes),
# whose masks replace node dropout (stored_masks: replace). Start, budget, schedule and validation
# clips as arm 1 (configs/cmp_node_dropout.yaml). Make the set, then two seeds:
#   ./build/motron-sim augment configs/augment_bandai_train.yaml --out ../runs/aug_train
#   cd configs && nice -n 19 ../build/motron-sim train cmp_augmented.yaml --seed 1 \
#     --init-from ../runs/sim_holdout/ckpt_last.bin --threads 2 --out ../runs/cmp_augmented_s1
model:
  skeleton: from-data
  fps: 25
  history: 50
  horizon: 25
  latent: 5
  encoder_hidden: 96
  bottleneck: 96
  decoder_hidden: 96
  output_size: 128
  position: true
  velocity_factor: 0      # 0 = the frame rate (decision 13.9.2)
  # Where the decoder starts a joint occluded at the present frame (docs/training.md, "Occluded
  # joints: where the decoder starts"): the encoder still sees the identity (node dropout, so the
  # model knows what it did not see), but qbar_0 = mu_0 and the first decoder input are the
  # joint's last visible value in the history, or the training set's mean rotation of that joint
  # when it was never seen in the window (computed by the trainer, stored in the checkpoint).
  # The paper's mode (identity, the default) starts it at the identity it was fed.
  occluded_start: last-visible

train:
  train_data: [../../runs/aug_train]
  # Set 1 holds 11 clips of a 26-joint rig (its "normal" style); they are left out.
  skip_other_skeletons: true
  stored_masks: replace
  val_data:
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
  batch_size: 32
  iterations: 16500
  learning_rate: 1.0e-4
  # The set holds mirrored copies already.
  mirror: false
  yaw_augment: true
  # Only for a sequence without a stored mask (none in this set).
  node_dropout: 0.2
  lr_decay_start: 15750
  lr_half_life: 375
  seed: 52345
  threads: 2
  checkpoint_every: 250
  validate_every: 250
  val_batches: 8
  log_every: 50
  out_dir: ../runs/cmp_augmented
