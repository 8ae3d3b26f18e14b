# A two-run study for the demo's CLI test (the full demo study takes minutes under the
# sanitizers): the handover base, zero velocity and the oracle, 2.2 s each.
name: study_tiny
base: ../../scenarios/examples/handover_walk.yaml
overrides:
  duration_ms: 2200
grid:
  forecaster.type: [zero-velocity, oracle]
seeds: [1]
report:
  video: false
