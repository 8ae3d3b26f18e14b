# Scenario layer tests. Several people add targets here: append a block of your own.

# Scenario robots (scenarios/robots): UR5e DH kinematics and datasheet limits, mobile base.
motron_add_test(test_robot_models SOURCES test_robot_models.cc LIBS motron_sim)

# Occlusion and sensor models: dropout, limb groups, line of sight, rotation noise, dropped frames.
motron_add_test(test_occlusion SOURCES test_occlusion.cc LIBS motron_scenarios)

# Studies (docs/studies.md): expansion and refusals; the study/merge/report CLI (shards + merge
# byte-identical to one unsharded run, SIGKILL mid-study then rerun, a failing run recorded).
motron_add_test(test_study SOURCES test_study.cc LIBS motron_scenarios)
target_include_directories(test_study PRIVATE ${CMAKE_SOURCE_DIR}/scenarios/src)

# Scenario files (fields, units, errors naming file/line/field, --set) and closed-loop runs
# (reproducibility, oracle, safety stop / no stop, line of sight, outputs).
motron_add_test(test_scenario_file SOURCES test_scenario_file.cc LIBS motron_scenarios)
target_include_directories(test_scenario_file PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
motron_add_test(test_scenario_run SOURCES test_scenario_run.cc LIBS motron_scenarios)
target_include_directories(test_scenario_run PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
motron_add_test(test_scenario_cli SOURCES test_scenario_cli.cc LIBS motron_scenarios)
target_include_directories(test_scenario_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
add_dependencies(test_scenario_cli motron-sim)
motron_add_test(test_study_cli SOURCES test_study_cli.cc)
add_dependencies(test_study_cli motron-sim)

# `motron-sim augment` (docs/augmentation.md): spec parsing, transforms, line-of-sight masks,
# byte-identical output per seed, the atomic folder, a short training run from the set.
motron_add_test(test_augment SOURCES test_augment.cc LIBS motron_scenarios motron_sim_runs)
target_include_directories(test_augment PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
# Random sensors that must see the person (max_occluded_fraction) and held-out clips (exclude).
motron_add_test(test_augment_redraw SOURCES test_augment_redraw.cc LIBS motron_scenarios)
target_include_directories(test_augment_redraw PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)

# Training configuration files (motron_config, forecasting/config/src/config_yaml.cc): the shipped configs
# and every kind of error, with file and line.
motron_add_test(test_training_config_yaml SOURCES test_config_yaml.cc LIBS motron_config)

# Point-geom distances for the safety rules (scenarios/src/scene/geometry.cc): primitives in closed
# form, lower bounds, mesh geoms as their vertex box, unsupported types refused.
motron_add_test(test_geometry SOURCES test_geometry.cc LIBS motron_scenarios)
target_include_directories(test_geometry PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)

# ISO figures (scenarios/src/safety/iso_limits.cc): ISO 13855's C, ISO/TS 15066's transient speed for
# the hand and the effective robot mass, hand-computed values and the shipped UR5e's figures.
motron_add_test(test_iso_limits SOURCES test_iso_limits.cc LIBS motron_scenarios)
target_include_directories(test_iso_limits PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)

# The collaborative zone per extent (scenarios/src/scene/zone.cc) on the Bandai and H3.6M skeletons.
motron_add_test(test_zone SOURCES test_zone.cc LIBS motron_scenarios)
target_include_directories(test_zone PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)

# Human–robot contacts (contacts.h): who caused them (robot-caused / human-caused), events,
# zone contacts and the separation time, on hand-made data, two-body models and closed-loop
# runs; a walker passing through a free-standing base does not push it.
motron_add_test(test_contacts SOURCES test_contacts.cc LIBS motron_scenarios)
target_include_directories(test_contacts PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..
  ${CMAKE_SOURCE_DIR}/scenarios/src)

# The safety layer (docs/scenarios.md, "Safety rules"): union risk, check instants, slowing
# lowers the risk, rollout against the flown trajectory, occlusion bounds, observation latency,
# the reachable-set fallback, the committed crossing with the oracle.
motron_add_test(test_safety SOURCES test_safety.cc LIBS motron_scenarios)
target_include_directories(test_safety PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/.. ${CMAKE_SOURCE_DIR}/scenarios/src)

# The benchmark's scenario pieces: crossing by design, the held-out check, every committed
# example and study run through the scenario check.
motron_add_test(test_benchmark_scenarios SOURCES test_benchmark_scenarios.cc LIBS motron_scenarios)
target_include_directories(test_benchmark_scenarios PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..
  ${CMAKE_SOURCE_DIR}/scenarios/src)

# The study report's words and its split of crowded plots (at most six series), and the
# scenario video's drawing: contact markers by class, the interaction camera on a run's scene.
motron_add_test(test_report SOURCES test_report.cc LIBS motron_scenarios)
target_include_directories(test_report PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..
  ${CMAKE_SOURCE_DIR}/scenarios/src)

# human.sequence in scenario files (segments, units, errors, the held-out check over every
# segment), the workcell task (cycles, cycles per minute with and without a person over the
# stations, file errors) and the forecast rule's retreat, end to end.
motron_add_test(test_sequence_workcell SOURCES test_sequence_workcell.cc LIBS motron_scenarios)
target_include_directories(test_sequence_workcell PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..
  ${CMAKE_SOURCE_DIR}/scenarios/src)

# augment --format mclip|npz|bvh: the same clips and masks in every format, the manifest.
motron_add_test(test_augment_formats SOURCES test_augment_formats.cc LIBS motron_scenarios)
target_include_directories(test_augment_formats PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)

# The step-wise run (session.h, behind the Python module's Scenario): run_scenario's files byte
# for byte with the layer's decisions, a replaced speed scale, the end on success.
motron_add_test(test_scenario_session SOURCES test_scenario_session.cc LIBS motron_scenarios)
target_include_directories(test_scenario_session PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)

# Every committed configuration (configs/*.yaml: training configs and augment specs) loads, and
# every scenario and study file of scenarios/examples/ passes the scenario check; the folders are
# iterated, so a new file is covered.
motron_add_test(test_committed_files SOURCES test_committed_files.cc LIBS motron_scenarios)
