# Scenario runs: a replayed human, a robot and its task in one MuJoCo scene, occlusion and
# sensor models, the forecaster in the loop, a forecast-aware safety layer, per-run outputs.
# Ties sim/, forecasting/ and render/ together; yaml-cpp for scenario files.
# Strict YAML reading for every configuration file: training configs (config_yaml.h) and the
# scenario and study files (yaml_fields.h). No MuJoCo: the CLI's train verb needs only this.
add_library(motron_config src/yaml_fields.cc src/config_yaml.cc)
target_include_directories(motron_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(motron_config PUBLIC motron_forecasting yaml-cpp)

add_library(motron_scenarios
  src/observation.cc
  src/occlusion_dropout.cc
  src/occlusion_dropped_frames.cc
  src/occlusion_limbs.cc
  src/occlusion_line_of_sight.cc
  src/occlusion_rotation_noise.cc
  src/scenario_yaml.cc
  src/scene.cc
  src/mjcf_text.cc
  src/geometry.cc
  src/iso_limits.cc
  src/zone.cc
  src/safety.cc
  src/held_out.cc
  src/task_control.cc
  src/forecaster_setup.cc
  src/run_metrics.cc
  src/runner.cc
  src/runner_setup.cc
  src/runner_stages.cc
  src/runner_outputs.cc
  src/runner_session.cc
  src/contacts.cc
  src/run_render.cc
  src/study.cc
  src/study_driver.cc
  src/report.cc
  src/report_plots.cc
  src/augment_yaml.cc
  src/augment_mask.cc
  src/augment.cc
)
target_include_directories(motron_scenarios PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(motron_scenarios PUBLIC motron_sim motron_render motron_forecasting
  mujoco::mujoco motron_config PRIVATE tinyxml2::tinyxml2)
target_compile_definitions(motron_scenarios PRIVATE MOTRON_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
