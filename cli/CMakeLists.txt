# YAML model/training configuration (yaml-cpp stays out of motron_forecasting); a library so
# that tests can link it.
add_library(motron_cli_config config_yaml.cc)
target_include_directories(motron_cli_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(motron_cli_config PUBLIC motron_forecasting PRIVATE yaml-cpp)

# The motron-sim program: one verb per file, each registering its subcommand.
add_executable(motron-sim
  main.cc
)
target_link_libraries(motron-sim PRIVATE motron_sim motron_forecasting CLI11::CLI11)
# ./build/motron-sim, where the README says it is.
set_target_properties(motron-sim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
