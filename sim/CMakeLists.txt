# Importers and writers of mocap (BVH, H3.6M text, .npz), MJCF humanoid generation, MuJoCo replay
# and training-data loading (motron_sim); the runs behind the data verbs (motron_sim_runs). MuJoCo.
# libzip (Debian libzip-dev, through pkg-config) writes and reads .npz archives (npz_io.h).
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET GLOBAL libzip)
add_library(motron_sim
  src/mujoco_util.cc
  src/file_reader.cc
  src/file_list.cc
  src/import_bvh.cc
  src/import_h36m.cc
  src/import_clip.cc
  src/mjcf_humanoid.cc
  src/replay.cc
  src/replay_summary.cc
  src/training_data.cc
  src/npz_io.cc
  src/clip_npz.cc
  src/export_bvh.cc
)
target_include_directories(motron_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(motron_sim PUBLIC motron_forecasting mujoco::mujoco
  PRIVATE assimp::assimp tinyxml2::tinyxml2 ZLIB::ZLIB PkgConfig::LIBZIP)

# The runs behind motron-sim's train, evaluate, forecast, calibrate, model-info and convert verbs
# as library functions (the verbs only register their options), so that tests call them without
# spawning the program. Above motron_sim: they load data with its importers.
add_library(motron_sim_runs
  src/training_run.cc
  src/eval_data.cc
  src/evaluation_run.cc
  src/evaluation_tables.cc
  src/forecast_run.cc
  src/calibration_run.cc
  src/model_info.cc
  src/convert_run.cc
)
target_link_libraries(motron_sim_runs PUBLIC motron_sim motron_config Threads::Threads)
