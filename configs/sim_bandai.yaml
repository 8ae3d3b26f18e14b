# The simulator's forecaster for Bandai Namco Research Motion dataset-2 rigs (21 joints, the
# hierarchy of assets/mocap/dataset-2_walk_normal_001.bvh.gz): dynamic root rotation node plus the
# root-position branch (spec 13.9), 30 Hz BVH resampled to 25 Hz, 2 s history, 1 s horizon.
# Training: all of set 2 (walk, run, turns, raising and waving hands; three styles). Validation:
# set-1 walk/run/dash clips with the same 21-joint hierarchy (set 1 is a separate capture set).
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

train:
  train_data:
    - ../../shared/data/bandai/set2/data
  val_data:
    - ../../shared/data/bandai/set1/data/dataset-1_walk_active_001.bvh.gz
    - ../../shared/data/bandai/set1/data/dataset-1_run_active_001.bvh.gz
    - ../../shared/data/bandai/set1/data/dataset-1_walk-back_active_001.bvh.gz
    - ../../shared/data/bandai/set1/data/dataset-1_dash_active_001.bvh.gz
  batch_size: 32
  iterations: 20000
  mirror: true
  yaw_augment: true
  # Node dropout (decision 12.4) so that an occluded joint (identity input) raises its own
  # predicted uncertainty instead of breaking the forecast; see models/README.md.
  node_dropout: 0.2
  seed: 52345
  threads: 2
  checkpoint_every: 250
  validate_every: 250
  val_batches: 8
  log_every: 50
  out_dir: runs/sim_bandai
