# Demo bringup (until the flight stack exists): two processes exchanging data over DDS.
# "source" publishes a pose moving on a circle at 100 Hz; "echo" republishes every pose it
# receives; `delta demo` measures the exchange from a third process (the CLI).
deployment:
  hosts:
    onboard: {address: 127.0.0.1}
    ground: {address: 127.0.0.1}
processes:
  source:
    host: onboard
    required: true
    params: [../config/demo.yaml]
    components:
      - {type: demo_pose_source, name: pose_source}
    executors:
      main: {rate_hz: 100, mode: chain, members: [pose_source]}
  echo:
    host: ground
    depends_on: [source]
    restart: {policy: on-failure, delay_s: 0.5, max_restarts: 3, window_s: 30}
    components:
      - {type: demo_pose_echo, name: pose_echo}
    executors:
      relay: {trigger: pose_echo.pose, members: [pose_echo]}
