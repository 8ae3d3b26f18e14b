# The motron-sim program: one verb per file, each registering its subcommand.
add_executable(motron-sim
  main.cc
  verb_render.cc
  verb_evaluate.cc
  verb_forecast.cc
  replay_common.cc
  verb_humanoid.cc
  verb_replay.cc
  verb_demo.cc
  verb_export_model.cc
  verb_train.cc
  verb_model_info.cc
  verb_info.cc
  verb_convert.cc
  verb_run.cc
  verb_study.cc
  verb_augment.cc
  verb_calibrate.cc
)
target_link_libraries(motron-sim PRIVATE motron_sim motron_forecasting CLI11::CLI11)
# Off-screen rendering for `motron-sim render` (OSMesa only; see render/CMakeLists.txt).
target_link_libraries(motron-sim PRIVATE motron_render)
# The runs of train, evaluate, forecast, calibrate and model-info (sim/: motron_sim_runs).
target_link_libraries(motron-sim PRIVATE motron_sim_runs)
# Closed-loop scenarios (`motron-sim run`, `scenario-check`).
target_link_libraries(motron-sim PRIVATE motron_scenarios)
# ./build/motron-sim, where the README says it is.
set_target_properties(motron-sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
# Where humanoid_models/ and assets/ are found (overridable with $MOTRON_SOURCE_DIR).
target_compile_definitions(motron-sim PRIVATE MOTRON_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
