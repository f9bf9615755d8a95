# The pure libraries of the stack: functions of their inputs and a workspace, blind to the
# component runtime, to DDS and to clocks (checked by tests/lint). The components adapt them to
# ports and parameters. One namespace per folder: delta::<folder>.
add_subdirectory(core)
add_subdirectory(model)
add_subdirectory(allocation)
add_subdirectory(control)
add_subdirectory(ik)
add_subdirectory(estimation)
add_subdirectory(supervision)
add_subdirectory(spinal)
