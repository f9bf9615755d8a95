# What every library shares: the configuration error, the developer invariant, YAML file loading.
add_library(delta_core INTERFACE)
target_include_directories(delta_core INTERFACE include)
target_link_libraries(delta_core INTERFACE yaml-cpp)
