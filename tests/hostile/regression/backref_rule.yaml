robots:
  - name: arm
    urdf: regression_arm.urdf
rules:
  - {grippers: '(a+)+\1b', handles: '.*', allow: false}
