# The flight stack in lockstep simulated time with all components in one process (a container):
# the same components, executors and parameters as sim.yaml, but the DDS hops between them are
# in-process (synchronous delivery), so a lockstep step costs one wake-up per executor instead of
# a loopback round trip per process. For fast batch runs (`delta scenario run NAME --lockstep
# --container`); sim.yaml remains the one-process-per-component reference.
deployment:
  sim_time: true
  hosts:
    onboard: {address: 127.0.0.1}
processes:
  sim:
    host: onboard
    required: true
    command: ["${bin}/delta_sim", "--link", "/tmp/delta_spinal_sim", "--speed", "0", "--lockstep", "4", "--seconds", "600"]
  stack:
    host: onboard
    depends_on: [sim]
    required: true
    # The simulator creates the pty link when it starts; the bridge retries until it is there.
    restart: {policy: on-failure, delay_s: 0.5, max_restarts: 10, window_s: 30}
    overrides: ["spinal_bridge.device:=/tmp/delta_spinal_sim", "spinal_bridge.lockstep:=true"]
    components:
      - {type: spinal_bridge, name: spinal_bridge}
      - {type: estimator, name: estimator}
      - {type: flight_allocator, name: flight_allocator}
      - {type: mode_supervisor, name: mode_supervisor}
    executors:
      serial: {trigger: spinal_bridge.command, rate_hz: 400, members: [spinal_bridge]}
      control: {trigger: flight_allocator.state, every: 2, rate_hz: 20, mode: chain, members: [flight_allocator]}
      supervise: {trigger: mode_supervisor.flight, period_ms: 30, members: [mode_supervisor]}
