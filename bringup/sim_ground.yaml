# The flight stack plus the ground allocator (standing, rolling) in the SIL twin, in lockstep
# simulated time: sim.yaml with a sixth process. Used by `delta scenario run stand_up` (which adds
# itself as one more lockstep party and sets mode_supervisor.stand.profile).
include: sim.yaml
processes:
  supervisor:
    overrides: ["mode_supervisor.stand.profile:=min_jerk"]
  ground:
    host: onboard
    depends_on: [estimator]
    components: [{type: ground_allocator, name: ground_allocator}]
    executors:
      control: {members: [ground_allocator]}
