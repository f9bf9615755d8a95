# The flight stack plus the ground allocator (standing, rolling) in the SIL twin, in lockstep
# simulated time: sim.yaml with a sixth process. Used by `delta scenario run stand_up` (which adds
# itself as one more lockstep party and sets mode_supervisor.stand.profile).
deployment:
  sim_time: true
  hosts:
    onboard: {address: 127.0.0.1}
processes:
  sim:
    host: onboard
    required: true
    command: ["${bin}/delta_sim", "--link", "/tmp/delta_spinal_sim", "--speed", "0", "--lockstep", "5", "--seconds", "600"]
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
    overrides: ["mode_supervisor.stand.profile:=min_jerk"]
    components: [{type: mode_supervisor, name: mode_supervisor}]
    executors:
      supervise: {members: [mode_supervisor]}
  ground:
    host: onboard
    depends_on: [estimator]
    components: [{type: ground_allocator, name: ground_allocator}]
    executors:
      control: {members: [ground_allocator]}
