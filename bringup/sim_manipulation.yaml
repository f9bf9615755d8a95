# The ground stack plus the IK/teleop component in the SIL twin, in lockstep simulated time:
# sim_ground.yaml with a seventh process. Used by the manipulation scenarios (`delta scenario run
# ee-reach`), which send end-effector targets and read delta/ik/status.
include: sim_ground.yaml
processes:
  ik:
    host: onboard
    depends_on: [estimator]
    components: [{type: ik_teleop, name: ik_teleop}]
    executors:
      plan: {members: [ik_teleop]}
  ground:
    # The MANIPULATION gains, listed so that a task can set its own (door-open: a yaw integral).
    overrides: ["ground_allocator.gains.manipulation.attitude.i:=[0.1,0.0,0.0]"]
