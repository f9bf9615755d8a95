# sim_manipulation.yaml with every component inside the simulator's process (as
# sim_ground_container.yaml): the same metrics, faster.
include: sim_ground_container.yaml
processes:
  stack:
    components:
      - {type: spinal_bridge, name: spinal_bridge}
      - {type: estimator, name: estimator}
      - {type: flight_allocator, name: flight_allocator}
      - {type: mode_supervisor, name: mode_supervisor}
      - {type: ground_allocator, name: ground_allocator}
      - {type: ik_teleop, name: ik_teleop}
    executors:
      plan: {members: [ik_teleop]}
