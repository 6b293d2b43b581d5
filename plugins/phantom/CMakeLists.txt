# Needs no OpenHaptics SDK: libHD.so is opened at run time.
tofu_add_device_plugin(phantom SOURCES phantom.cpp hdapi.cpp)
target_link_libraries(tofu_device_phantom PRIVATE nlohmann_json::nlohmann_json Threads::Threads ${CMAKE_DL_LIBS})

