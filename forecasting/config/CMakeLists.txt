# Strict YAML reading for every configuration file: training configurations (config_yaml.h) and
# the generic field reader (yaml_fields.h) that the scenario and study files use too. A library of
# its own beside the Eigen-only core (motron_forecasting never links yaml-cpp, so it stays
# embeddable), below both training (cli's train verb) and scenarios/. No MuJoCo.
add_library(motron_config src/yaml_fields.cc src/config_yaml.cc src/split.cc)
target_include_directories(motron_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(motron_config PUBLIC motron_forecasting yaml-cpp)
