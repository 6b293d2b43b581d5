tofu_add_device_plugin(simulated SOURCES simulated.cpp trajectory.cpp replay_csv.cpp coupled_hand.cpp)
target_link_libraries(tofu_device_simulated PRIVATE nlohmann_json::nlohmann_json)
