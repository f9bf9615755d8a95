# The flight stack in the SIL twin in real time with the control chain co-located: estimator,
# flight allocator and supervisor share one process (in-process DDS delivery is synchronous, no
# loopback round trip), the bridge and the simulator stay apart. Same components, parameters and
# executors as sil_flight.yaml; for a low IMU-to-command latency on a machine where every
# process hop costs a context switch pair (measure with `delta scenario run hover` and compare
# chain_latency_p99_us).
deployment:
  hosts:
    onboard: {address: 127.0.0.1}
processes:
  sim:
    host: onboard
    required: true
    command: ["${bin}/delta_sim", "--link", "/tmp/delta_spinal_flight", "--speed", "1"]
  bridge:
    host: onboard
    depends_on: [sim]
    required: true
    restart: {policy: on-failure, delay_s: 0.5, max_restarts: 5, window_s: 30}
    overrides: ["spinal_bridge.device:=/tmp/delta_spinal_flight"]
    components: [{type: spinal_bridge, name: spinal_bridge}]
    executors:
      serial: {members: [spinal_bridge]}
  control:
    host: onboard
    depends_on: [bridge]
    required: true
    restart: {policy: on-failure, delay_s: 0.5, max_restarts: 5, window_s: 30}
    components:
      - {type: estimator, name: estimator}
      - {type: flight_allocator, name: flight_allocator}
      - {type: mode_supervisor, name: mode_supervisor}
    executors:
      estimate: {members: [estimator]}
      control: {members: [flight_allocator]}
      supervise: {members: [mode_supervisor]}
