robots:
  - name: arm
    urdf: regression_arm.urdf
    pose: {quaternion: [1e308, 0, 0, 0]}
