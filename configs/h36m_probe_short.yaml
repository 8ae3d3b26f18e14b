# Short-horizon probe (docs/h36m_short_horizons.md): does the H3.6M model get better at 40-160 ms
# when only those horizons are trained? Continues the third warm restart's end state
# (runs/h36m_restart3/ckpt_061000.bin, the best short horizons so far) for 3,000 iterations with
# the training horizon capped at T' <= 4 (160 ms). A diagnostic, not a model to ship: horizons
# beyond 160 ms are left untrained and will degrade.
#
# How the cap is made without new code: the horizon curriculum (spec 6.2, decision 12.3) draws
# T' ~ U{1..p} with p = max(round((1 - c_k) T_max), 1) and c_k = (1 + cos(pi k / K)) / 2 for
# k < K. With K = curriculum_iterations = 234,600 and the iteration continuing from 61,000,
# (1 - c_k) * 25 is 3.94 at 61,000 and 4.32 at 64,000, so p = 4 throughout.
# Control arm: h36m_probe_full.yaml (the same in every field but curriculum_iterations: 0).
#
# Run (from configs/, 2 threads; about 25 min on free cores, T' <= 4 iterations being about
# twice as fast as full-horizon ones):
#   nice -n 19 ../build/motron-sim train h36m_probe_short.yaml \
#       --init-from ../runs/h36m_restart3/ckpt_061000.bin --threads 2 --out ../runs/h36m_probe_short
# Score: evaluate --checkpoint runs/h36m_probe_short/ckpt_064000.bin --data ../shared/data/h36m/S6
#   --protocol h36m-256 (compare 40/80/160 ms with the control and with 61,000: 0.726/0.738/0.772).
# The validation loss in the log is taken at the full 25-step horizon and is not meaningful here.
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
  iterations: 64000
  learning_rate: 2.5e-4   # after a 250-step warm-up (--init-from: fresh optimiser)
  beta1: 0.9
  beta2: 0.999
  eps: 1.0e-8
  weight_decay: 0.01
  amsgrad: true
  loss_scale: 1.0e-3
  clip_norm: 1.0
  curriculum_iterations: 234600   # caps T' at 4 for iterations 61,000-64,000 (see above)
  lr_decay_start: 62500
  lr_half_life: 500       # 3.1e-5 at 64,000
  mirror: true
  yaw_augment: false
  node_dropout: 0.0
  seed: 52345
  threads: 2
  checkpoint_every: 500
  validate_every: 500
  val_batches: 16
  log_every: 50
  out_dir: runs/h36m_probe_short
