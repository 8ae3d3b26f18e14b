# The MuJoCo-free core: SO(3) maths, skeleton, clip, kinematics, the Motron network and its metrics.
# Eigen, the standard library and POSIX file calls (atomic_file.cc: fsync and rename for writes
# that are complete or absent) only, so it can be embedded on a robot.
add_library(motron_forecasting
  src/skeleton.cc
  src/clip.cc
  src/atomic_file.cc
  src/io/binary_io.cc
  src/io/json_string.cc
  src/io/file_bytes.cc
  src/io/number_text.cc
  src/clip_ops.cc
  src/clip_sequence.cc
  src/clip_io.cc
  src/visibility_mask.cc
)
target_include_directories(motron_forecasting PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(motron_forecasting PUBLIC Eigen3::Eigen)

# The Motron network, its loss, optimiser, checkpoints and training loop (include/motron/model/).
target_sources(motron_forecasting PRIVATE
  src/model/mixture_loss.cc
  src/model/distribution.cc
  src/model/adamw.cc
  src/model/config_fields.cc
  src/model/checkpoint.cc
  src/model/checkpoint_average.cc
  src/model/model_export.cc
  src/model/train_rng.cc
  src/model/training_batch.cc
  src/model/model_setup.cc
  src/model/trainer.cc
  src/model/params.cc
  src/model/network.cc
)

# Metrics, baselines, test-window protocols and the evaluator (spec 8).
target_sources(motron_forecasting PRIVATE
  src/metrics/pose_metrics.cc
  src/metrics/sample_metrics.cc
  src/metrics/coverage.cc
  src/metrics/best_of_n.cc
  src/metrics/metric_table.cc
  src/eval/numpy_random.cc
  src/eval/windows.cc
  src/eval/forecaster.cc
  src/eval/baselines.cc
  src/eval/evaluator.cc
  src/eval/calibration.cc
  src/eval/history_occlusion.cc
  src/eval/motron_forecaster.cc
  src/eval/streaming_forecaster.cc
)
