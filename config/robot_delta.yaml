# DELTA robot description: the single source of truth for the model, the allocators and the
# simulator. Units SI; frames: link frame {L_i} at the link origin, x along the link towards the
# next joint, z normal to the plane of the links. Values from the original platform
# (jsk_delta_robot, urdf/20240722, config/20240722; see ../shared/reference/original-platform.md).
#
# Mass reconciliation: the paper-era URDF bodies (links, gimbals, legs, flight controller) sum to
# 3.38 kg; the paper's robot weighs 3.65 kg with its battery. The URDF does not model the
# battery, so the difference (0.27 kg) is one battery body on the baselink (link2) at its
# centroid (0.2736 kg, close to the 0.2265 kg 6S module plus wiring); `total_mass_kg` is checked against the sum so that a change of any body is noticed.
robot:
  name: delta
  gravity_mps2: 9.80665
  total_mass_kg: 3.65
  baselink: 2                    # 1-based link index carrying the flight controller
  standard_joint_angles_rad: [2.0943951, 2.0943951]   # both joints 120 deg: the frames form a circle
  # `delta cmd joints NAME` (standard is the line above): the paper's aerial transformation shapes.
  named_shapes_rad:
    open: [0.0, 2.0943951]         # link 1 in line with link 2
    square: [1.5707963, 1.5707963] # both joints 90 deg
  joint:
    axis: z
    lower_rad: -3.14159265
    upper_rad: 2.0943951
    stall_torque_Nm: 6.8
    rate_limit_radps: 0.1755
  vectoring:
    lower_rad: -15.0             # multi-turn gimbals (URDF limits): the mechanical range
    upper_rad: 15.0
    # What the allocators may use, as the angle of the thrust about the link's axis modulo 2 pi
    # (the command takes the representative nearest the gimbal's measured angle): in flight the
    # thrust stays within 90 deg of the link's up axis (a flying robot never pushes itself down),
    # on the ground the whole turn (the standing robot presses and pulls along its plane).
    flight_range_rad: [-1.5707963, 1.5707963]
    ground_range_rad: [-3.1415927, 3.1415927]
    rate_limit_radps: 12.5
    stall_torque_Nm: 3.0
  # The integrated transport's end effector: a switchable (electro-permanent) magnet on link 1's
  # end effector, the far end of its guard arc (delta/magnet/command drives it).
  magnet:
    link: 1
  contact:
    friction_mu: 0.5             # assumed by the controller (the simulator uses its own)
  imu:
    link: 2
    position_m: [0.0864, -0.0012, 0.020]
    rpy_rad: [0.0, 0.0, 0.0]
  links:
    - name: link1
      length_m: 0.494            # position of the next joint (or the end) along x
      body: {mass_kg: 0.81165566, com_m: [0.27442, -0.04146, 0.00767],   # URDF link + one 10 g leg
             inertia_kgm2: [0.0039346, 0.02769902, 0.03031993, -1.765e-5, 7.282e-4, 2.5451e-4]}
      gimbal: {mass_kg: 0.30953, com_m: [0.180, 0.0, 0.0106], inertia_kgm2: [7.76e-4, 8.5e-4, 1.9e-4, 0.0, -1.6e-4, 0.0]}
      # drag_ratio_m is m_f_rate; the drag moment of rotor i is drag_ratio_m * spin_i * thrust_i along u_i.
      rotor: {x_m: 0.170, tilt_rad: -0.0727822, spin: 1, max_thrust_N: 26.5, drag_ratio_m: -0.0156}
      arc: {center_m: [0.23025, 0.15228], radius_m: 0.405, start_rad: 0.52359878, end_rad: 2.61799388, depth_m: 0.03}
    - name: link2
      length_m: 0.5275
      body: {mass_kg: 0.82525662, com_m: [0.29984, -0.04054, 0.00752],   # URDF link + one 10 g leg
             inertia_kgm2: [0.00398803, 0.02991643, 0.03256914, -3.3115e-4, 7.759e-4, 2.4828e-4]}
      gimbal: {mass_kg: 0.30813, com_m: [0.2135, 0.0, 0.0106], inertia_kgm2: [7.76e-4, 8.5e-4, 1.9e-4, 0.0, -1.6e-4, 0.0]}
      rotor: {x_m: 0.2035, tilt_rad: 0.178982, spin: -1, max_thrust_N: 26.5, drag_ratio_m: -0.0156}
      arc: {center_m: [0.26375, 0.15228], radius_m: 0.405, start_rad: 0.52359878, end_rad: 2.61799388, depth_m: 0.03}
      extra_bodies:
        - {name: flight_controller, mass_kg: 0.12308403, com_m: [0.1160, -0.0020, 0.0111],
           inertia_kgm2: [8.65e-5, 6.90e-5, 8.51e-5, 0.0, 0.0, 0.0]}
        - {name: battery, mass_kg: 0.27361477, com_m: [0.26375, 0.15228, 0.0],
           inertia_kgm2: [6.0e-5, 2.0e-4, 2.1e-4, 0.0, 0.0, 0.0]}
    - name: link3
      length_m: 0.5335
      body: {mass_kg: 0.68898892, com_m: [0.26113, -0.04940, 0.00101],   # URDF link + two 10 g legs
             inertia_kgm2: [0.00346166, 0.02400775, 0.02657264, -1.60932e-3, -1.4653e-4, 3.337e-5]}
      gimbal: {mass_kg: 0.30974, com_m: [0.2135, 0.0, 0.0106], inertia_kgm2: [7.76e-4, 8.5e-4, 1.9e-4, 0.0, -1.6e-4, 0.0]}
      rotor: {x_m: 0.2035, tilt_rad: -0.0802372, spin: 1, max_thrust_N: 26.5, drag_ratio_m: -0.0156}
      arc: {center_m: [0.26375, 0.15228], radius_m: 0.405, start_rad: 0.52359878, end_rad: 2.61799388, depth_m: 0.03}
