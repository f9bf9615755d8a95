spinal_bridge:
  ros__parameters:
    device: /tmp/delta_spinal      # the link delta_sim creates to its pty
    baud: 921600
    reconnect_period_s: 0.2
