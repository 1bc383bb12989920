"""Collision models, worlds, checks and distances, collision-free IK, planning and the viewer."""
import os

import numpy as np
import pytest

import cyclik
from conftest import DEMO_DATA, ROBOTS, random_configurations

START = np.array([-1.1, -1.0, 0.6, 0, 1.5, 0])


@pytest.fixture(scope="module")
def robot(kr16):
    loaded = cyclik.load_collision_model(ROBOTS["kr16"][0], kr16)
    return loaded.with_sampled_allowed_collisions(samples=500, seed=1)


def test_collision_answers(kr16, robot):
    assert robot.robot_name == "kr16" and robot.num_shapes >= kr16.nq
    q = random_configurations(kr16, 1, seed=1)[0]
    tool = cyclik.forward_kinematics(kr16, START)
    world = cyclik.CollisionWorld()
    world.add_sphere("ball", 0.05, tool)  # around the tool at START
    world.add_box("far", [0.1, 0.1, 0.1], cyclik.pose([5.0, 5.0, 5.0]))
    assert len(world) == 2 and world.names == ["ball", "far"]
    data = cyclik.CollisionData(robot, world)
    assert cyclik.is_in_collision(robot, data, START)
    pairs = cyclik.colliding_pairs(robot, data, START)
    assert pairs and all(other == "ball" and is_obstacle for _, other, is_obstacle in pairs)
    assert not cyclik.is_in_collision(robot, data, START, world=False)
    free = cyclik.CollisionData(robot)
    assert not cyclik.is_in_collision(robot, free, START)
    del q

    # Distances: the far box, with nearest points as far apart as the distance says.
    far = cyclik.CollisionWorld()
    far.add_box("far", [0.1, 0.1, 0.1], cyclik.pose([3.0, 0.0, 0.5]))
    d = cyclik.minimum_world_distance(robot, cyclik.CollisionData(robot, far), START,
                                      nearest_points=True)
    assert 1.0 < d.distance < 3.5
    assert abs(np.linalg.norm(d.p_B1 - d.p_B2) - d.distance) < 1e-6
    nearer = cyclik.CollisionWorld()
    nearer.add_box("far", [0.1, 0.1, 0.1], cyclik.pose([2.5, 0.0, 0.5]))
    assert cyclik.minimum_world_distance(robot, cyclik.CollisionData(robot, nearer),
                                         START).distance < d.distance
    assert cyclik.minimum_self_distance(robot, free, START).distance > 0


def test_allowed_collisions_file_adds_to_the_adjacent_pairs(kr16, tmp_path):
    loaded = cyclik.load_collision_model(ROBOTS["kr16"][0], kr16)
    adjacent = loaded.num_allowed_pairs
    assert adjacent == len(loaded.link_names) - 1  # a serial arm: one pair per joint
    first, last = loaded.link_names[0], loaded.link_names[-1]
    path = tmp_path / "one.acm"
    path.write_text(f"cyclik_acm 1\nallow {first} {last} user\n")
    added = loaded.with_allowed_collisions_file(str(path))
    assert added.num_allowed_pairs == adjacent + 1
    # The file's pair again, and an adjacent one it lists: nothing new.
    path.write_text(f"cyclik_acm 1\nallow {first} {last} never\n"
                    f"allow {first} {loaded.link_names[1]} adjacent\n")
    assert added.with_allowed_collisions_file(str(path)).num_allowed_pairs == adjacent + 1


def test_scene_file_and_collision_free_ik(kr16, robot, tmp_path):
    world = cyclik.load_scene(os.path.join(DEMO_DATA, "kr16_bin_scene.json"))
    assert len(world) >= 2 and world.find("post") >= 0
    cyclik.save_scene(world, str(tmp_path / "scene.json"))
    assert (tmp_path / "scene.json").read_text() == cyclik.format_scene(world)
    assert all('"%s"' % name in cyclik.format_scene(world) for name in world.names)
    data = cyclik.CollisionData(robot, world)
    goal = cyclik.pose([1.25, -0.85, 0.55], rpy=[np.pi, 0, np.radians(17)])
    result = cyclik.solve_collision_free(robot, data, goal, q_start=START)
    assert result.success
    assert not cyclik.is_in_collision(robot, data, result.q)
    assert np.allclose(cyclik.forward_kinematics(kr16, result.q), goal, atol=1e-4)
    bad = tmp_path / "bad.json"
    bad.write_text('{"cyclik_scene": 1, "obstacles": [{"name": "x", "box": {"size": [1, -1, 1]}}]}')
    with pytest.raises(cyclik.Error) as error:
        cyclik.load_scene(str(bad))
    assert "bad.json" in str(error.value) and "x" in str(error.value)


def test_plan_to_a_cartesian_goal(tmp_path):
    cyclik.set_ompl_log_level("warn")
    goal = cyclik.pose([1.25, -0.85, 0.55], rpy=[np.pi, 0, np.radians(17)])
    options = cyclik.PlanningOptions()
    options.acm_samples = 1000
    setup = cyclik.PlanningSetup(ROBOTS["kr16"][0], os.path.join(DEMO_DATA, "kr16_bin_scene.json"),
                                 goal, START, options)
    result = setup.plan(10.0)
    assert result.exact, result.message
    path = result.path
    assert path.ndim == 2 and path.shape[1] == 6 and path.shape[0] >= 2
    assert np.allclose(path[0], START)
    reached = cyclik.forward_kinematics(setup.model, path[-1])
    assert np.linalg.norm(reached[:3, 3] - goal[:3, 3]) < 1e-4
    data = cyclik.CollisionData(setup.collision_model, setup.world)
    assert not any(cyclik.is_in_collision(setup.collision_model, data, q) for q in path[::10])

    if cyclik.viewer_available():
        page = cyclik.view(setup.collision_model, path, world=setup.world, goals=[goal],
                           out=str(tmp_path / "path.html"), title="test")
        with open(page) as f:
            html = f.read()
        assert 'id="cyclik-data"' in html and '"robot":"kr16"' in html and "WebGLRenderer" in html
        assert "http://" not in html.split('id="cyclik-data"')[1].split("</script>")[0]
    else:
        assert os.environ.get("CYCLIK_VIEWER_PAGE", "0") in ("0", "FALSE", "OFF")
        with pytest.raises(RuntimeError, match="npm ci"):
            cyclik.view(setup.collision_model, path, out=str(tmp_path / "path.html"))


def test_plan_to_a_joint_goal_is_reproducible_with_a_seed():
    cyclik.set_ompl_log_level("warn")
    scene = os.path.join(DEMO_DATA, "kr16_bin_scene.json")
    options = cyclik.PlanningOptions()
    options.acm_samples = 1000
    options.planner_rng_seed = 5
    cartesian = cyclik.PlanningSetup(ROBOTS["kr16"][0], scene,
                                     cyclik.pose([1.25, -0.85, 0.55], rpy=[np.pi, 0, np.radians(17)]),
                                     START, options)
    first = cartesian.plan(10.0)
    assert first.exact, first.message
    q_goal = first.path[-1]
    goal = cyclik.JointGoal(q_goal, tolerance=1e-6)
    setup = cyclik.PlanningSetup(ROBOTS["kr16"][0], scene, goal, START, options)
    assert setup.joint_goal is not None and np.allclose(setup.joint_goal.q, q_goal)
    assert cartesian.joint_goal is None
    result = setup.plan(10.0)
    assert result.exact, result.message
    assert np.allclose(result.path[0], START)
    assert np.linalg.norm(result.path[-1] - q_goal) <= 1e-6 and result.joint_error <= 1e-6
    data = cyclik.CollisionData(setup.collision_model, setup.world)
    assert not any(cyclik.is_in_collision(setup.collision_model, data, q) for q in result.path)
    setup.clear()
    again = setup.plan(10.0)
    assert again.exact and np.array_equal(again.path, result.path)
    with pytest.raises(ValueError, match="simplification"):
        options.simplification = "fast"
    assert options.tier == "meshes"
    options.tier = "tiered"
    assert options.tier == "tiered"
    with pytest.raises(ValueError, match="tier"):
        options.tier = "fast"


def test_planning_refuses_bad_input():
    with pytest.raises(ValueError, match="start"):
        cyclik.PlanningSetup(ROBOTS["kr16"][0], "", np.eye(4), np.zeros(3))
    with pytest.raises(cyclik.Error, match="no_scene.json"):
        cyclik.PlanningSetup(ROBOTS["kr16"][0], "no_scene.json", np.eye(4), START)
