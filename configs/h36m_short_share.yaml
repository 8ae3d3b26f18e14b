# Short-horizon share (docs/h36m_short_horizons.md section 7): the probe's short arm (T' <= 4 only)
# lowered the 80 ms ratio from 0.738 to 0.715 in 3,000 iterations and its control arm (full
# horizons) moved nothing, so the first steps are held back by the objective's weighting, not by a
# lack of training. This run keeps training every horizon but caps T' at 4 in half the batches
# (train.short_horizon_share), continuing the third warm restart's end state with a fresh
# optimiser.
#
# Run (from configs/, 2 threads; about 40 min on free cores):
#   nice -n 19 ../build/motron-sim train h36m_short_share.yaml \
#       --init-from ../runs/h36m_restart3/ckpt_061000.bin --threads 2 --out ../runs/h36m_short_share
# The validation loss in the log is taken at the full 25-step horizon.
model:
  skeleton: h36m          # 20 dynamic joints, 12 node types
  fps: 25
  history: 50             # H = 2 s
  horizon: 25             # T_max = 1 s (the network is unchanged; only T' is capped)
  latent: 5
  encoder_hidden: 96
  bottleneck: 96
  decoder_hidden: 96
  output_size: 128        # 1,651,836 trainable parameters
  position: false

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
  iterations: 70000
  learning_rate: 2.5e-4   # after a 250-step warm-up (--init-from: fresh optimiser)
  beta1: 0.9
  beta2: 0.999
  eps: 1.0e-8
  weight_decay: 0.01
  amsgrad: true
  loss_scale: 1.0e-3
  clip_norm: 1.0
  curriculum_iterations: 0        # full horizons, T' ~ U{1..25} (decision 12.3) ...
  short_horizon_share: 0.5        # ... except half the batches, T' ~ U{1..4}
  short_horizon_max: 4
  lr_decay_start: 66000
  lr_half_life: 1000      # 1.6e-5 at 70,000
  mirror: true
  yaw_augment: false
  node_dropout: 0.0
  seed: 52345
  threads: 2
  checkpoint_every: 1000
  validate_every: 500
  val_batches: 16
  log_every: 50
  out_dir: runs/h36m_short_share
