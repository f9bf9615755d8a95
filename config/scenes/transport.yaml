# The paper's integrated transport (section VI-C): a tool lies on the floor ahead of the robot;
# the robot rolls to it, picks it up with the magnet on its end effector, takes off, flies to a
# person on a ladder about 1.8 m up and hands it over (the twin's hand takes the tool when the
# magnet lets go within its reach). Placed relative to the robot's start pose (frame: start; x
# along the start heading, y to its left): the tool on the line the standing robot rolls along
# (the links' plane lies 0.225 m to the right of the start pose), far enough for a roll of about
# 1.5 m; the hand 3 m from the start, the ladder's column 0.3 m beyond it. Used by
# `delta scenario run transport` (delta_sim --objects config/scenes/transport.yaml). The magnet is
# the robot's (config/robot_delta.yaml: robot.magnet.link).
frame: start
props:
  - name: tool
    kind: tool
    position_m: [1.75, -0.225, 0.01]   # its centre, lying flat
    facing_rad: 0.0                    # its long side along the start heading (the links' plane)
    size_m: [0.15, 0.02, 0.02]         # a pair of scissors, closed
    mass_kg: 0.1
    friction: 0.8
    hand_m: [2.6, 1.4, 1.8]            # the person's hand, on the ladder
    hand_reach_m: 0.3
