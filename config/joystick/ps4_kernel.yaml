# DualShock 4 / DualSense through the kernel's hid-playstation (or hid-sony) driver, as joydev
# numbers it: 8 axes, 13 buttons (the layout jsk's joy parser calls "BLT").
# Axis values are normalised as ROS joy does: up and left are +1, deadzone 0.05 rescaled.
name: ps4_kernel
match_names: ["Sony Interactive Entertainment Wireless Controller", "Wireless Controller", "DualSense Wireless Controller"]
axes_count: 8
buttons_count: 13
deadzone: 0.05
axes: {left_x: 0, left_y: 1, right_x: 3, right_y: 4, dpad_x: 6, dpad_y: 7}
buttons: {cross: 0, circle: 1, triangle: 2, square: 3, l1: 4, r1: 5, l2: 6, r2: 7, share: 8, options: 9, ps: 10}
