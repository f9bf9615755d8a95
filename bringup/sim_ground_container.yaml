# The flight stack plus the ground allocator in lockstep simulated time with all components inside
# the simulator's process: sim_ground.yaml's components, executors and parameters, stepped by the
# simulator itself as in sim_container.yaml (no DDS round trip or process wake-up per step). For
# fast batch runs of the ground scenarios (`delta scenario run stand_up --container`); a run gives
# the same metrics as sim_ground.yaml, which remains the one-process-per-component reference.
include: sim_container.yaml
processes:
  stack:
    overrides: ["spinal_bridge.device:=/tmp/delta_spinal_sim", "spinal_bridge.lockstep:=true", "mode_supervisor.stand.profile:=min_jerk"]
    components:
      - {type: spinal_bridge, name: spinal_bridge}
      - {type: estimator, name: estimator}
      - {type: flight_allocator, name: flight_allocator}
      - {type: mode_supervisor, name: mode_supervisor}
      - {type: ground_allocator, name: ground_allocator}
    executors:
      ground_control: {members: [ground_allocator]}
