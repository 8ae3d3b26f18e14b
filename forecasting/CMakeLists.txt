# The MuJoCo-free core: SO(3) maths, skeleton, clip, kinematics, the forecaster and its metrics.
# Eigen and the standard library only, so it can be embedded on a robot.
add_library(motron_forecasting
  src/skeleton.cc
  src/clip.cc
  src/atomic_file.cc
  src/io/binary_io.cc
  src/clip_ops.cc
  src/clip_io.cc
  src/mixture_loss.cc
  src/distribution.cc
  src/adamw.cc
  src/config_fields.cc
  src/checkpoint.cc
  src/train_rng.cc
  src/training_batch.cc
  src/model_setup.cc
  src/trainer.cc
  src/model_params.cc
  src/network.cc
)
target_include_directories(motron_forecasting PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(motron_forecasting PUBLIC Eigen3::Eigen)

# Metrics, baselines, test-window protocols and the evaluator (spec 8).
target_sources(motron_forecasting PRIVATE
  src/metrics/pose_metrics.cc
  src/metrics/sample_metrics.cc
  src/metrics/best_of_n.cc
  src/metrics/metric_table.cc
  src/eval/numpy_random.cc
  src/eval/windows.cc
  src/eval/forecaster.cc
  src/eval/baselines.cc
  src/eval/evaluator.cc
  src/eval/motron_forecaster.cc
  src/eval/streaming_forecaster.cc
)

# Stored visibility masks of augmented training sets (docs/augmentation.md).
target_sources(motron_forecasting PRIVATE src/visibility_mask.cc)
