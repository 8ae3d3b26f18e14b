# Motron on AMASS (spec sections 6, 7.2): SMPL-H 22 joints, none static, 14 node types,
# sizes 128, 20 Hz, H = 40, T = 20, batch 128, seed 12345, no mirroring.
# AMASS data is NOT available on this machine: this file serves `motron-sim model-info`
# (3,192,450 trainable parameters) and shape tests only. The built-in "amass-smplh22" skeleton has
# the right names, parents and types but zero bone offsets (the SMPL-H rest joints are not in
# the repository), so it cannot be used for kinematics.
model:
  skeleton: amass-smplh22
  fps: 20
  history: 40
  horizon: 20
  latent: 5
  encoder_hidden: 128
  bottleneck: 128
  decoder_hidden: 128
  output_size: 128
  position: false

train:
  train_data: []          # would be the 16 AMASS training sets (spec 6)
  val_data: []
  batch_size: 128
  iterations: 100000
  mirror: false
  seed: 12345
  out_dir: runs/amass
