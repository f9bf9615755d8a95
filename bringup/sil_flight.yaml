# The stack in the SIL twin in real time: simulator + bridge + estimator + flight allocator + mode
# supervisor + ground allocator, each its own process. Fly it with `delta cmd arm`, `delta cmd
# takeoff`, `delta cmd land`; on the ground `delta cmd arm`, `stand`, `roll 0.6 [0.3]`, `down`, `fly`.
# The control chain is event-driven: IMU (200 Hz, bridge) -> estimator -> every 2nd state ->
# flight allocator (100 Hz) -> supervisor -> bridge, each triggered by its upstream sample, with a
# watchdog that keeps failsafes running when the upstream stops. The components declare that
# activation; an executor here groups members and sets threads, and may override it by name
# (trigger, every, watchdog_ms; period_ms or rate_hz for a periodic executor).
deployment:
  hosts:
    onboard: {address: 127.0.0.1}
    ground: {address: 127.0.0.1}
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
  estimator:
    host: onboard
    depends_on: [bridge]
    restart: {policy: on-failure, delay_s: 0.5, max_restarts: 5, window_s: 30}
    components: [{type: estimator, name: estimator}]
  flight:
    host: onboard
    depends_on: [estimator]
    restart: {policy: on-failure, delay_s: 0.5, max_restarts: 5, window_s: 30}
    components: [{type: flight_allocator, name: flight_allocator}]
    executors:
      control: {members: [flight_allocator]}
  supervisor:
    host: onboard
    depends_on: [flight]
    required: true
    restart: {policy: on-failure, delay_s: 0.5, max_restarts: 5, window_s: 30}
    components: [{type: mode_supervisor, name: mode_supervisor}]
    executors:
      supervise: {members: [mode_supervisor]}
  ground:
    host: onboard
    depends_on: [estimator]
    restart: {policy: on-failure, delay_s: 0.5, max_restarts: 5, window_s: 30}
    components: [{type: ground_allocator, name: ground_allocator}]
    executors:
      control: {members: [ground_allocator]}
