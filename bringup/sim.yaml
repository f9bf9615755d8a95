# The flight stack in the SIL twin in lockstep simulated time: the same five processes as
# sil_flight.yaml, but the simulator steps physics only when every executor has acknowledged the
# previous step (runtime/include/delta/runtime/lockstep.hpp), so a run is reproducible for a seed
# and runs as fast as the machine allows. The scenario runner joins as the sixth lockstep party
# (`delta scenario run NAME --lockstep`). The simulator waits for ${lockstep_parties}, which
# `delta launch` computes from the executors of the processes below (4) plus
# --extra-lockstep-parties (the scenario runner passes 1).
deployment:
  sim_time: true
  hosts:
    onboard: {address: 127.0.0.1}
processes:
  sim:
    host: onboard
    required: true
    command: ["${bin}/delta_sim", "--link", "/tmp/delta_spinal_sim", "--speed", "0", "--lockstep", "${lockstep_parties}", "--seconds", "600"]
  bridge:
    host: onboard
    depends_on: [sim]
    required: true
    # The simulator creates the pty link when it starts; the bridge retries until it is there.
    restart: {policy: on-failure, delay_s: 0.5, max_restarts: 10, window_s: 30}
    overrides: ["spinal_bridge.device:=/tmp/delta_spinal_sim", "spinal_bridge.lockstep:=true"]
    components: [{type: spinal_bridge, name: spinal_bridge}]
    executors:
      serial: {members: [spinal_bridge]}
  estimator:
    host: onboard
    depends_on: [bridge]
    components: [{type: estimator, name: estimator}]
  flight:
    host: onboard
    depends_on: [estimator]
    components: [{type: flight_allocator, name: flight_allocator}]
    executors:
      control: {members: [flight_allocator]}
  supervisor:
    host: onboard
    depends_on: [flight]
    required: true
    components: [{type: mode_supervisor, name: mode_supervisor}]
    executors:
      supervise: {members: [mode_supervisor]}
