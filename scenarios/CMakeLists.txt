# Scenario runs: a replayed human, a robot and its task in one MuJoCo scene, occlusion and
# sensor models, the forecaster in the loop, a forecast-aware safety layer, per-run outputs,
# studies over many runs, their reports, and augmented training sets. Ties sim/, forecasting/
# and render/ together; yaml-cpp (through motron_config) for scenario and study files.
#
# One folder per concern; src/ROOM/ implements include/motron/scenarios/ROOM/ (docs/architecture.md).
add_library(motron_scenarios
  # scenario/: the Scenario struct and its file reader
  src/scenario/scenario_yaml.cc
  # occlusion/: what the sensor delivers, and the models that degrade it
  src/occlusion/observation.cc
  src/occlusion/occlusion_dropout.cc
  src/occlusion/occlusion_dropped_frames.cc
  src/occlusion/occlusion_limbs.cc
  src/occlusion/occlusion_line_of_sight.cc
  src/occlusion/occlusion_rotation_noise.cc
  # scene/: the MuJoCo scene, robots and their task controllers, contacts, the collaborative zone
  src/scene/scene.cc
  src/scene/mjcf_text.cc
  src/scene/geometry.cc
  src/scene/zone.cc
  src/scene/contacts.cc
  src/scene/task_control.cc
  # safety/: the forecast-aware safety layer and the ISO figures it derives
  src/safety/iso_limits.cc
  src/safety/safety.cc
  # runner/: one run, headless or stepped, its forecaster, metrics, outputs and video
  src/runner/held_out.cc
  src/runner/forecaster_setup.cc
  src/runner/run_metrics.cc
  src/runner/runner.cc
  src/runner/runner_setup.cc
  src/runner/runner_stages.cc
  src/runner/runner_outputs.cc
  src/runner/runner_session.cc
  src/runner/run_render.cc
  # study/: study files expanded into runs, and the process-parallel driver
  src/study/study.cc
  src/study/study_driver.cc
  # report/: the study's report page and its plots
  src/report/report.cc
  src/report/report_plots.cc
  # augment/: augmented training sets with stored occlusion masks
  src/augment/augment_yaml.cc
  src/augment/augment_mask.cc
  src/augment/augment.cc
  # demo/: the shipped demo's stages: replay, forecast videos, the robot study and its report
  src/demo/demo.cc
)
target_include_directories(motron_scenarios PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(motron_scenarios PUBLIC motron_sim motron_render motron_forecasting
  mujoco::mujoco motron_config PRIVATE tinyxml2::tinyxml2)
target_compile_definitions(motron_scenarios PRIVATE MOTRON_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
