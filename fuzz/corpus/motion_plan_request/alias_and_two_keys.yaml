group_name: panda_arm
group_name: panda_arm
allowed_planning_time: -5
start_state:
  joint_state:
    name: &names [panda_joint1, panda_joint2, panda_joint3, panda_joint4, panda_joint5, panda_joint6, panda_joint7]
    position: [0, 0, 0, -1, 0, 1, 0]
goal_constraints:
  - joint_constraints:
      - {joint_name: panda_joint1, position: 0.1}
      - {joint_name: *names, position: 0.2}
