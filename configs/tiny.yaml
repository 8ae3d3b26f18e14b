# A very small Motron for tests and CI smoke training on the shipped demo clips (assets/mocap,
# Bandai-Namco Research Motiondataset, see assets/mocap/README.md).
# Seconds per iteration on one core; not a useful forecaster.
model:
  skeleton: from-data     # the hierarchy of the first training clip
  fps: 25
  history: 8
  horizon: 4
  latent: 2
  encoder_hidden: 8
  bottleneck: 8
  decoder_hidden: 8
  output_size: 8
  position: true

train:
  # Bandai set 1 clips only: the set-2 walk clip has another hierarchy (21 joints, not 26).
  train_data:
    - ../assets/mocap/dataset-1_bow_normal_001.bvh.gz
    - ../assets/mocap/dataset-1_bye_normal_001.bvh.gz
  val_data: [../assets/mocap/dataset-1_bye_normal_001.bvh.gz]
  batch_size: 8
  iterations: 30
  learning_rate: 1.0e-2
  mirror: true
  yaw_augment: true
  seed: 7
  threads: 2
  checkpoint_every: 10
  validate_every: 10
  val_batches: 2
  log_every: 5
  out_dir: runs/tiny
