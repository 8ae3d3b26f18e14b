# Control arm of the short-horizon probe (docs/h36m_short_horizons.md): h36m_probe_short.yaml
# with the full training horizon (curriculum_iterations: 0, T' ~ U{1..25}), so that the two arms
# differ only in T'. Same start, schedule, data order and seed.
#   nice -n 19 ../build/motron-sim train h36m_probe_full.yaml \
#       --init-from ../runs/h36m_restart3/ckpt_061000.bin --threads 2 --out ../runs/h36m_probe_full
# About 45 min on free cores (3,000 full-horizon iterations at 30-40 samples/s).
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
  curriculum_iterations: 0        # full horizons, T' ~ U{1..25} (decision 12.3)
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
  out_dir: runs/h36m_probe_full
