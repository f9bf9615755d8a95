# The stack on the real robot: the same components, executors and parameters as
# bringup/sil_flight.yaml, deployed on two machines. The onboard PC runs the bridge on the
# Spinal board's USB serial device, the estimator, the flight and ground allocators and the supervisor; the host PC
# runs the operator tools (`delta cmd ...`, `delta topic ...`, teleop). Motion capture arrives on
# delta/mocap/pose from the mocap bridge of your lab (not part of this stack).
#
#   onboard$ delta launch bringup/robot.yaml --host onboard
#   host$    delta dds-config bringup/robot.yaml --host host > host.xml
#   host$    delta cmd arm --dds-config host.xml
#
# Across two machines DDS leaves loopback on the interfaces named in deployment.hosts (set them
# to your robot network's): `delta launch --host NAME` generates that host's Cyclone
# configuration (that interface only, multicast off, the other host as unicast peer, SPDP 1 s /
# lease 3 s: a lost link is seen in 3 s and the peer found again within ~0.1 s of its return) and
# `delta dds-config` prints it for the operator's tools; --dds-config FILE replaces it,
# --all-local keeps the loopback default. A host whose interface does not exist is refused.
#
# The control chain's executors run SCHED_FIFO (rt_priority; the launcher must run as root or
# with CAP_SYS_NICE / an rtprio limit, otherwise the process stops with an error naming the
# executor): bridge and supervisor, the safety path, above estimator and allocators. Pin them
# with `cpus: [N]` on an onboard PC with spare cores. (In the SIL twin on a 2-vCPU VM neither
# changed the chain latency measurably, so the sim bringups leave them out.)
# Every onboard process restarts on failure (0.5 s, at most 5 times in 30 s): a restarted bridge
# resumes the supervisor's command stream once the board has announced its topics (or keeps the
# board disarmed), a restarted supervisor that finds the board armed force-lands and disarms at
# rest. Stopping the launcher (Ctrl-C, SIGTERM, --duration, a required process out of restarts)
# lands or force-lands and disarms the robot through the supervisor before any process is
# stopped (a second Ctrl-C stops at once). The SIL bringups use the same policies (a test checks).
deployment:
  hosts:
    onboard: {address: 192.168.1.10, interface: eth0}
    host: {address: 192.168.1.20, interface: eth0}
processes:
  bridge:
    host: onboard
    required: true
    restart: {policy: on-failure, delay_s: 0.5, max_restarts: 5, window_s: 30}
    params: [../config/robot.yaml]
    components: [{type: spinal_bridge, name: spinal_bridge}]
    executors:
      serial: {rt_priority: 80, members: [spinal_bridge]}
  estimator:
    host: onboard
    depends_on: [bridge]
    restart: {policy: on-failure, delay_s: 0.5, max_restarts: 5, window_s: 30}
    params: [../config/robot.yaml]
    components: [{type: estimator, name: estimator}]
    executors:
      estimate: {rt_priority: 70, members: [estimator]}
  flight:
    host: onboard
    depends_on: [estimator]
    restart: {policy: on-failure, delay_s: 0.5, max_restarts: 5, window_s: 30}
    params: [../config/robot.yaml]
    components: [{type: flight_allocator, name: flight_allocator}]
    executors:
      control: {rt_priority: 65, members: [flight_allocator]}
  supervisor:
    host: onboard
    depends_on: [flight]
    required: true
    restart: {policy: on-failure, delay_s: 0.5, max_restarts: 5, window_s: 30}
    params: [../config/robot.yaml]
    components: [{type: mode_supervisor, name: mode_supervisor}]
    executors:
      supervise: {rt_priority: 75, members: [mode_supervisor]}
  ground:
    host: onboard
    depends_on: [estimator]
    restart: {policy: on-failure, delay_s: 0.5, max_restarts: 5, window_s: 30}
    params: [../config/robot.yaml]
    components: [{type: ground_allocator, name: ground_allocator}]
    executors:
      control: {rt_priority: 65, members: [ground_allocator]}
