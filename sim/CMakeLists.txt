# Importers, MJCF generation, MuJoCo replay, occlusion and robots. Depends on MuJoCo.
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
  src/training_data.cc
  src/npz_io.cc
  src/clip_npz.cc
  src/export_bvh.cc
)
target_include_directories(motron_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(motron_sim PUBLIC motron_forecasting mujoco::mujoco
  PRIVATE assimp::assimp tinyxml2::tinyxml2 ZLIB::ZLIB PkgConfig::LIBZIP)
