# A six-run study for the Slurm test (tests/scripts/test_slurm_study.sh): three array tasks of two
# runs each, a zero-velocity run (about 0.5 s) and then a Motron run (about 2 s, the window in
# which the test cancels one task), on the handover base.
name: study_slurm
base: ../../scenarios/examples/handover_walk.yaml
overrides:
  duration_ms: 5000
grid:
  forecaster.type: [zero-velocity, motron]
seeds: [1, 2, 3]
report:
  video: false
