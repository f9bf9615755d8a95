# The flight stack in lockstep simulated time with all components inside the simulator's process:
# the same components, executors and parameters as sim.yaml, but the simulator steps each
# executor on its own thread when it has work (LockstepMaster::AddLocal): no DDS round trip and
# no process wake-up per step, and the DDS hops between components are in-process deliveries.
# For fast batch runs (`delta scenario run NAME --container`); a run gives the same metrics as
# sim.yaml, which remains the one-process-per-component reference. Only the scenario script is
# a lockstep party in another process (${lockstep_parties} is 0 here, plus the runner's 1).
deployment:
  sim_time: true
  hosts:
    onboard: {address: 127.0.0.1}
processes:
  sim:
    host: onboard
    required: true
    command: ["${bin}/delta_sim", "--link", "/tmp/delta_spinal_sim", "--speed", "0", "--lockstep", "${lockstep_parties}", "--seconds", "600",
              "--host-bringup", "${bringup}", "--host-process", "stack"]
  stack:
    host: onboard
    hosted_by: sim
    overrides: ["spinal_bridge.device:=/tmp/delta_spinal_sim", "spinal_bridge.lockstep:=true"]
    components:
      - {type: spinal_bridge, name: spinal_bridge}
      - {type: estimator, name: estimator}
      - {type: flight_allocator, name: flight_allocator}
      - {type: mode_supervisor, name: mode_supervisor}
    executors:
      serial: {members: [spinal_bridge]}
      control: {members: [flight_allocator]}
      supervise: {members: [mode_supervisor]}
