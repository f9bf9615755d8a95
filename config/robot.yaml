# Parameters of the real robot (bringup/robot.yaml). Everything not set here keeps the
# component's default (see `delta param describe`), which are the original platform's values.
spinal_bridge:
  ros__parameters:
    device: /dev/ttyACM0           # the Spinal board's USB CDC device
    baud: 921600
estimator:
  ros__parameters:
    mocap_latency_s: 0.010         # measure it on your motion-capture system
mode_supervisor:
  ros__parameters:
    takeoff_height_m: 0.8
    battery.low_voltage_V: 21.0    # 6S pack, 3.5 V per cell under load
