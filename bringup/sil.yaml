# Software-in-the-loop twin: the MuJoCo simulator with the emulated Spinal board on a pty, and
# the Spinal bridge connected to it exactly as to the real board's /dev/ttyACM0.
# The estimator, allocators and supervisor join this file with the flight-stack issue.
deployment:
  hosts:
    onboard: {address: 127.0.0.1}
processes:
  sim:
    host: onboard
    required: true
    command: ["${bin}/delta_sim", "--link", "/tmp/delta_spinal", "--speed", "1"]
  bridge:
    host: onboard
    depends_on: [sim]
    required: true
    restart: {policy: on-failure, delay_s: 0.5, max_restarts: 3, window_s: 30}
    params: [../config/sil.yaml]
    components:
      - {type: spinal_bridge, name: spinal_bridge}
