include(GoogleTest)

# motron_add_test(NAME SOURCES... [LIBS ...]): one GoogleTest binary, discovered by CTest.
function(motron_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    MOTRON_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    MOTRON_SHARED_DATA="${MOTRON_SHARED_DATA}"
    MOTRON_BINARY_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endfunction()

# The folders mirror the source folders: forecasting/ (model/, eval/, metrics/, io/ as in
# forecasting/src/), sim/, render/, scenarios/ (its own CMakeLists.txt), cli/.

# forecasting/: SO(3) maths, skeleton, clips, atomic writes.
motron_add_test(test_forecasting_core
  SOURCES forecasting/test_quat.cc forecasting/test_skeleton.cc
  LIBS motron_forecasting)

motron_add_test(test_clip_ops_io
  SOURCES forecasting/test_clip_ops.cc forecasting/test_clip_io.cc
    forecasting/test_clip_sequence.cc
  LIBS motron_forecasting)

# Atomic file writers, whole-file and streaming (the video writer's).
motron_add_test(test_atomic_file
  SOURCES forecasting/test_atomic_file.cc
  LIBS motron_forecasting)

# forecasting/io/: the shared little-endian layer; links zlib only to prove the hand-written
# CRC-32 equals it.
motron_add_test(test_binary_io
  SOURCES forecasting/io/test_binary_io.cc
  LIBS motron_forecasting ZLIB::ZLIB)
# The one JSON string escaper every JSON writer uses (RFC 8259 escapes, UTF-8 untouched).
motron_add_test(test_json_string SOURCES forecasting/io/test_json_string.cc LIBS motron_forecasting)

# forecasting/model/: Motron network: layer reductions, parameter counts, float/double, forecast
# API, results independent of buffer addresses; gradient checks.
motron_add_test(test_network
  SOURCES forecasting/model/test_network.cc forecasting/model/test_network_alignment.cc
  LIBS motron_forecasting)
motron_add_test(test_network_grad
  SOURCES forecasting/model/test_network_grad.cc
  LIBS motron_forecasting)

motron_add_test(test_mixture_loss
  SOURCES forecasting/model/test_mixture_loss.cc
  LIBS motron_forecasting)

motron_add_test(test_distribution
  SOURCES forecasting/model/test_distribution.cc
  LIBS motron_forecasting)

motron_add_test(test_training_adamw
  SOURCES forecasting/model/test_adamw.cc
  LIBS motron_forecasting)

motron_add_test(test_training_checkpoint
  SOURCES forecasting/model/test_checkpoint.cc forecasting/model/test_checkpoint_compat.cc
    forecasting/model/test_checkpoint_average.cc
  LIBS motron_forecasting)

motron_add_test(test_training_batch
  SOURCES forecasting/model/test_training_batch.cc
  LIBS motron_forecasting)

# Decision 12.2 on training/validation batches (synthetic and a real H3.6M clip, loaded by sim/).
motron_add_test(test_window_signs SOURCES forecasting/model/test_window_signs.cc LIBS motron_sim)

# forecasting/metrics/ and forecasting/eval/: pose and sample metrics; test-window protocols, the
# evaluator and its Motron adapter.
motron_add_test(test_metrics
  SOURCES forecasting/metrics/test_pose_metrics.cc forecasting/metrics/test_sample_metrics.cc
    forecasting/metrics/test_coverage.cc
  LIBS motron_forecasting)
motron_add_test(test_eval
  SOURCES forecasting/eval/test_windows.cc forecasting/eval/test_evaluator.cc
    forecasting/eval/test_motron_forecaster.cc forecasting/eval/test_history_occlusion.cc
    forecasting/eval/test_evaluator_coverage.cc forecasting/eval/test_calibration.cc
  LIBS motron_forecasting)

# The control-loop forecaster; its own binary because it replaces operator new to count
# allocations.
motron_add_test(test_streaming_forecaster SOURCES forecasting/eval/test_streaming_forecaster.cc
  LIBS motron_forecasting)

# sim/: importers, humanoid generation, replay, training-data loading.
motron_add_test(test_sim_humanoid
  SOURCES sim/test_mjcf_humanoid.cc sim/test_replay.cc
  LIBS motron_sim)

motron_add_test(test_sim_import_bvh
  SOURCES sim/test_import_bvh.cc
  LIBS motron_sim)

motron_add_test(test_sim_import_h36m
  SOURCES sim/test_import_h36m.cc
  LIBS motron_sim)

motron_add_test(test_sim_clip_mirror
  SOURCES sim/test_clip_mirror.cc
  LIBS motron_sim)

motron_add_test(test_sim_import_malformed
  SOURCES sim/test_import_malformed.cc
  LIBS motron_sim ZLIB::ZLIB)

# Imports every file of ../shared/data (about a minute): not under the sanitizers.
add_executable(test_sim_import_all sim/test_import_all.cc)
target_link_libraries(test_sim_import_all PRIVATE motron_sim GTest::gtest_main)
target_compile_definitions(test_sim_import_all PRIVATE
  MOTRON_SOURCE_DIR="${CMAKE_SOURCE_DIR}" MOTRON_SHARED_DATA="${MOTRON_SHARED_DATA}"
  MOTRON_BINARY_DIR="${CMAKE_BINARY_DIR}")
gtest_discover_tests(test_sim_import_all DISCOVERY_TIMEOUT 60
  PROPERTIES TIMEOUT 900 LABELS no_sanitize)

motron_add_test(test_training_data
  SOURCES sim/test_training_data.cc
  LIBS motron_sim)

# Listing a folder's files by name ending (sim/file_list.h): order, endings, missing folders.
motron_add_test(test_sim_file_list SOURCES sim/test_file_list.cc LIBS motron_sim)

# Stored visibility masks (augmented sets, docs/augmentation.md): the mask file, the loader, the
# sampler (bit-identical batches without masks).
motron_add_test(test_training_masks
  SOURCES sim/test_training_masks.cc
  LIBS motron_sim)

# Augmented sets in open formats: .npy/.npz to NumPy's specification (numpy itself loads the
# files, with /usr/bin/python3), the clip layout, malformed archives; the BVH writer re-imported.
motron_add_test(test_sim_npz SOURCES sim/test_npz_io.cc LIBS motron_sim PkgConfig::LIBZIP)
motron_add_test(test_sim_export_bvh SOURCES sim/test_export_bvh.cc LIBS motron_sim)

# The training run (sim/training_run.h, motron_sim_runs): training, resuming, stop requests, the
# learning-rate schedule and warm starts.
motron_add_test(test_training_run
  SOURCES sim/test_train_run.cc sim/test_lr_schedule.cc
  LIBS motron_sim_runs)
add_dependencies(test_training_run motron-sim)  # TrainRun.Sigterm..., ModelInfo.Program...

# render/: off-screen rendering (OSMesa/llvmpipe). The test sources set LP_NUM_THREADS=1 (one
# llvmpipe thread, so the suite does not oversubscribe the 2 cores); motron_render carries
# LeakSanitizer suppressions for Mesa and LLVM only (render/src/gl_context.cc). They pass under
# ASan+UBSan with leak detection, so they are labelled `render`, not no_sanitize.
foreach(render_test test_render_io test_render_scene)
  add_executable(${render_test} render/${render_test}.cc)
  target_include_directories(${render_test} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${render_test} PRIVATE motron_render GTest::gtest_main)
  target_compile_definitions(${render_test} PRIVATE
    MOTRON_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    MOTRON_SHARED_DATA="${MOTRON_SHARED_DATA}"
    MOTRON_BINARY_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(${render_test} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 LABELS render)
endforeach()
# Runs build-*/motron-sim render on a demo clip.
add_executable(test_render_cli render/test_render_cli.cc)
target_include_directories(test_render_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(test_render_cli PRIVATE motron_render GTest::gtest_main)
target_compile_definitions(test_render_cli PRIVATE MOTRON_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  MOTRON_SHARED_DATA="${MOTRON_SHARED_DATA}" MOTRON_BINARY_DIR="${CMAKE_BINARY_DIR}")
add_dependencies(test_render_cli motron-sim)
gtest_discover_tests(test_render_cli DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 LABELS render)

# cli/: the motron-sim program itself.
# Runs motron-sim export-model and model-info on checkpoints of both format versions.
motron_add_test(test_cli_export_model SOURCES cli/test_cli_export_model.cc LIBS motron_forecasting)
add_dependencies(test_cli_export_model motron-sim)

# Runs build-*/motron-sim evaluate and forecast.
motron_add_test(test_cli_evaluate SOURCES cli/test_cli_evaluate.cc LIBS motron_sim)
add_dependencies(test_cli_evaluate motron-sim)

# Runs build-*/motron-sim itself (and decodes a frame of the demo video with ffmpeg).
motron_add_test(test_cli_replay SOURCES cli/test_cli_replay.cc LIBS motron_render)
target_include_directories(test_cli_replay PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(test_cli_replay motron-sim)

motron_add_test(test_cli_import SOURCES cli/test_cli_import.cc LIBS motron_forecasting)
add_dependencies(test_cli_import motron-sim)

# convert to .npz/.bvh, augment --format npz read by examples/python/read_augmented_npz.py.
motron_add_test(test_cli_convert SOURCES cli/test_cli_convert.cc LIBS motron_sim)
add_dependencies(test_cli_convert motron-sim)

# scenarios/: configuration files, occlusion, robots, scenario runs, studies, augmentation.
add_subdirectory(scenarios)

# scripts/slurm_study.sh on a real Slurm cluster (the one-node cluster of `bash
# scripts/slurm_local.sh start`, or SLURM_CONF): array job + merge byte-identical to the
# unsharded study, and a cancelled task resubmitted. Skips without a cluster, fails under CI.
# It tests the script, not the code: not under the sanitizers (no_sanitize). Its jobs use both
# cores of the one node (PROCESSORS 2).
add_test(NAME slurm_study
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_slurm_study.sh ${CMAKE_SOURCE_DIR}
    ${CMAKE_BINARY_DIR})
set_tests_properties(slurm_study PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900 PROCESSORS 2
  LABELS "slurm;no_sanitize")
