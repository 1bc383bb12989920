world:
  collision_objects:
    - {id: a, primitives: [{type: box, dimensions: [1, 1, 1]}], primitive_poses: [{position: [0, 0, 0]}]}
world:
  collision_objects: &objects
    - {id: b, primitives: [{type: sphere, dimensions: [1]}], primitive_poses: [{position: [0, 0, 0]}]}
---
world: {collision_objects: *objects}
