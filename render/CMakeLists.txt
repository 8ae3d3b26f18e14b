# Off-screen rendering of scenes and forecast modes (OSMesa + MuJoCo), PNG, MP4 and contact sheets.
# OSMesa ONLY: never link libEGL, libGLX or libGL here (see gl_context.h).
find_library(MOTRON_OSMESA_LIBRARY NAMES OSMesa REQUIRED)
find_path(MOTRON_OSMESA_INCLUDE_DIR GL/osmesa.h REQUIRED)
# Debian's liblodepng-dev ships lodepng.h and a C++ shared library, no CMake or pkg-config file.
find_library(MOTRON_LODEPNG_LIBRARY NAMES lodepng REQUIRED)
find_path(MOTRON_LODEPNG_INCLUDE_DIR lodepng.h REQUIRED)

add_library(motron_render
  src/gl_context.cc
  src/image.cc
  src/video_writer.cc
  src/forecast_frame.cc
  src/humanoid_binding.cc
  src/renderer.cc
  src/interaction_camera.cc
  src/forecast_adapter.cc
  src/humanoid_lookup.cc
  src/render_run.cc
)
target_include_directories(motron_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${MOTRON_OSMESA_INCLUDE_DIR} ${MOTRON_LODEPNG_INCLUDE_DIR})
target_link_libraries(motron_render PUBLIC motron_sim motron_forecasting mujoco::mujoco
  PRIVATE ${MOTRON_OSMESA_LIBRARY} ${MOTRON_LODEPNG_LIBRARY})
# Where humanoid_models/ is found (humanoid_lookup.cc; overridable with $MOTRON_SOURCE_DIR).
target_compile_definitions(motron_render PRIVATE MOTRON_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
