name: wedge
world:
  collision_objects:
    - id: wedge
      header: {frame_id: world}
      pose: {position: {x: 0.5, y: 0, z: 0}, orientation: {x: 0, y: 0, z: 0, w: 1}}
      operation: 0
      meshes:
        - vertices: [[0, 0, 0], [0.1, 0, 0], [0, 0.1, 0], {x: 0, y: 0, z: 0.1}]
          triangles:
            - vertex_indices: [0, 2, 1]
            - vertex_indices: [0, 1, 3]
            - vertex_indices: [0, 3, 2]
            - {vertex_indices: [1, 2, 3]}
      mesh_poses: [{position: [0, 0, 0.2]}]
      primitives: [{type: cylinder, dimensions: [0.2, 0.05]}, {type: 2, dimensions: [0.1]}]
      primitive_poses: [{position: [0, 0, 0]}, {position: [0, 0, 0.4], orientation: [0, 0, 0, 1]}]
allowed_collision_matrix:
  entry_names: [wedge, panda_hand]
  entry_values: [[false, true], [true, false]]
robot_state:
  joint_state: {name: [panda_joint1], position: [0.5]}
  attached_collision_objects: []
