# A short demonstration run (docs/augmentation.md), not a shipped model: the simulator's Motron
# (configs/sim_bandai.yaml: dataset-2 rig, dynamic root, root-position branch) trained from the
# augmented set of configs/augment_bandai.yaml, whose stored occlusion masks drive node dropout
# (stored_masks: replace; random dropout only for sequences without a mask). Make the set first:
#   ./build/motron-sim augment configs/augment_bandai.yaml --out out/augment_bandai
#   nice -n 19 ./build/motron-sim train configs/sim_bandai_augmented.yaml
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
  velocity_factor: 0

train:
  train_data: [../out/augment_bandai]
  val_data:
    - ../../shared/data/bandai/set2/data/dataset-2_walk_normal_001.bvh.gz
    - ../../shared/data/bandai/set2/data/dataset-2_wave-left-hand_normal_001.bvh.gz
  batch_size: 16
  iterations: 300
  # The set already holds mirrored and rotated copies; the loader's mirror would double it again.
  mirror: false
  yaw_augment: true
  node_dropout: 0.2
  stored_masks: replace
  seed: 52345
  threads: 1
  checkpoint_every: 300
  validate_every: 50
  val_batches: 4
  log_every: 25
  # out_dir is taken relative to the working folder (run from the repository root).
  out_dir: out/sim_bandai_augmented
