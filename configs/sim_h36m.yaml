# The simulator's forecaster (spec 13.9): H3.6M with a dynamic root rotation node carrying the
# global root orientation, the root-position branch (metres, world frame, velocity factor = fps)
# and a random rotation about the vertical per training window. 25 Hz, both phases kept.
model:
  skeleton: h36m-dynamic-root
  fps: 25
  history: 50
  horizon: 25
  latent: 5
  encoder_hidden: 96
  bottleneck: 96
  decoder_hidden: 96
  output_size: 128
  position: true          # one more node and type: 1,927,298 trainable parameters
  velocity_factor: 0      # 0 = the frame rate (decision 13.9.2)

train:
  train_data:
    - ../../shared/data/h36m/S1
    - ../../shared/data/h36m/S7
    - ../../shared/data/h36m/S8
    - ../../shared/data/h36m/S9
    - ../../shared/data/h36m/S11
  val_data:
    - ../../shared/data/h36m/S6
  batch_size: 32
  iterations: 69500       # 4 epochs of the 555,780 windows, as configs/h36m.yaml
  mirror: true
  yaw_augment: true
  seed: 52345
  threads: 2
  checkpoint_every: 1000
  validate_every: 1000
  val_batches: 16
  log_every: 50
  out_dir: runs/sim_h36m
