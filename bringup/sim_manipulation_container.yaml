# sim_manipulation.yaml with every component inside the simulator's process (as
# sim_ground_container.yaml): the same metrics, faster.
include: sim_ground_container.yaml
processes:
  stack:
    # sim_ground_container.yaml's, and the MANIPULATION gains (sim_manipulation.yaml says why).
    overrides: ["spinal_bridge.device:=/tmp/delta_spinal_sim", "spinal_bridge.lockstep:=true", "mode_supervisor.stand.profile:=min_jerk",
                "ground_allocator.gains.manipulation.attitude.i:=[0.1,0.0,0.0]"]
    components:
      - {type: spinal_bridge, name: spinal_bridge}
      - {type: estimator, name: estimator}
      - {type: flight_allocator, name: flight_allocator}
      - {type: mode_supervisor, name: mode_supervisor}
      - {type: ground_allocator, name: ground_allocator}
      - {type: ik_teleop, name: ik_teleop}
    executors:
      plan: {members: [ik_teleop]}
