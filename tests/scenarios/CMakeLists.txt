# Scenario layer tests. Several people add targets here: append a block of your own.

# Scenario robots (scenarios/robots): UR5e DH kinematics and datasheet limits, mobile base.
motron_add_test(test_robot_models SOURCES test_robot_models.cc LIBS motron_sim)

# Occlusion and sensor models: dropout, limb groups, line of sight, rotation noise, dropped frames.
motron_add_test(test_occlusion SOURCES test_occlusion.cc LIBS motron_scenarios)
