# The paper's grasping flight (section VI-B): a person hands a 200 g box, 200 x 150 x 100 mm,
# with sponge on it, to the hovering robot, which closes its end links on it; the person lets go
# once the links squeeze it (the twin's hand: a weld that lets go when both end links press on the
# box for 0.5 s). Placed relative to the robot's start pose (frame: start; x along the start
# heading, y to its left) 1.5 m ahead, clear of the take-off, at the height where the robot hovers
# after taking off (0.8 m) and a little above, so that the box's bottom sits level with the frames'
# when the robot holds it by its lower half (and lands on its frames with it, not on the box).
# The box's y (150 mm) is the squeezed width: `delta cmd grasp 0.15 0.2`. Used by
# `delta scenario run grasp-flight` (delta_sim --objects config/scenes/grasp_flight.yaml).
frame: start
props:
  - name: box
    kind: box
    position_m: [1.50, 0.0, 0.90]   # its centre, where the hand holds it
    facing_rad: 0.0                 # its x (200 mm) along the start heading
    size_m: [0.20, 0.15, 0.10]
    mass_kg: 0.2
    friction: 1.0                   # sponge
    sponge_time_constant_s: 0.02
