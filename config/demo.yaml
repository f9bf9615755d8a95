pose_source:
  ros__parameters:
    radius_m: 0.75          # as the paper's circle experiment
    angular_rate_radps: 0.5
    height_m: 0.8
