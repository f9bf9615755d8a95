# The paper's button experiment (section V-C): a push button 50 mm across, its centre 0.78 m
# above the floor, on a wall in front of the robot. Placed relative to the robot's start pose
# (frame: start; x along the start heading, y to its left), where the ground-manipulation
# scenarios find it after standing up and rolling onto an end link. Used by
# `delta scenario run button-push` (delta_sim --objects config/scenes/button_push.yaml).
frame: start
props:
  - name: button
    kind: button
    position_m: [1.60, -0.225, 0.78]   # centre of its face
    facing_rad: 3.14159265             # it faces back along the start heading, at the robot
    diameter_m: 0.05
    travel_m: 0.006                    # spring-loaded slide into the wall, with a stop
    pressed_at_m: 0.003                # pressed once pushed in this far (half its travel)
    stiffness_Npm: 500                 # 1.5 N at the press point
    damping_Nspm: 2
