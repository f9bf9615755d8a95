# DualShock 4 through ds4drv, the layout the original DELTA code indexes (jsk "PS4"): 14 axes
# (sticks, analog triggers, d-pad on 9/10, accelerometer and gyro), 14 buttons.
name: ps4_ds4drv
match_names: ["Sony Computer Entertainment Wireless Controller"]
axes_count: 14
buttons_count: 14
deadzone: 0.05
axes: {left_x: 0, left_y: 1, right_x: 2, right_y: 5, dpad_x: 9, dpad_y: 10}
buttons: {square: 0, cross: 1, circle: 2, triangle: 3, l1: 4, r1: 5, l2: 6, r2: 7, share: 8, options: 9, ps: 12}
