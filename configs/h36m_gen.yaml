# Probabilistic Motron on Human3.6M (spec section 6, "H3.6M probabilistic"): 50 Hz, short
# history, 2 s horizon, dynamic root (joint 0 is a node of its own type, spec 7.1/13.7),
# cosine horizon curriculum over the first 10,000 iterations.
# The reference trains on S1, S5, S6, S7, S8 and validates on S9, S11. S5 is not available here.
model:
  skeleton: h36m-dynamic-root   # 21 nodes, 13 types
  fps: 50
  history: 25             # 0.5 s
  horizon: 100            # 2 s
  latent: 5
  encoder_hidden: 96
  bottleneck: 96
  decoder_hidden: 96
  output_size: 128        # 1,789,558 trainable parameters
  position: false

train:
  train_data:
    - ../../shared/data/h36m/S1
    - ../../shared/data/h36m/S6
    - ../../shared/data/h36m/S7
    - ../../shared/data/h36m/S8
  val_data:
    - ../../shared/data/h36m/S9
    - ../../shared/data/h36m/S11
  batch_size: 32
  # 10 epochs as in the reference: 461,628 windows of 125 frames (mirrored) -> 144,259 batches.
  iterations: 144300
  curriculum_iterations: 10000
  mirror: true
  seed: 52345
  threads: 2
  checkpoint_every: 1000
  validate_every: 1000
  val_batches: 16
  log_every: 50
  out_dir: runs/h36m_gen
