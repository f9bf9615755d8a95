# The paper's door experiment (section V-C): a sliding door that opens with 7 N over 0.5 m, its
# vertical handle bar 0.05 m in front of the leaf. Placed relative to the robot's start pose
# (frame: start; x along the start heading, y to its left) where the ground-manipulation
# scenarios stand after standing up and rolling onto an end link: the door 0.55 m ahead of the
# contact, the handle 0.25 m to the left, the door opening to the robot's right. Used by
# `delta scenario run door-open` (delta_sim --objects config/scenes/door_open.yaml).
frame: start
props:
  - name: door
    kind: sliding_door
    position_m: [1.60, 0.025, 0.75]   # the handle's centre, door closed
    facing_rad: 3.14159265            # the handle side faces back along the start heading
    opens: left                       # seen from the handle side: towards the robot's right
    opening_m: 0.5
    friction_N: 7.0                   # Coulomb friction of the slide: 7 N to move it
    damping_Nspm: 1.0
    handle_protrusion_m: 0.05
    handle_friction: 1.0              # the bar against the robot's frames (MuJoCo's default; the push depends on it, README)
