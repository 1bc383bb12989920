"""The robot from its stock MoveIt files (load_robot) and MoveIt's readers, as the tool reads
them: the MBM Fetch's URDF and SRDF unchanged, the whole robot checked."""
import os
import subprocess

import numpy as np
import pytest

import cyclik
from conftest import THIRD_PARTY

FETCH = os.path.join(THIRD_PARTY, "mbm_fetch")
URDF = os.path.join(FETCH, "fetch.urdf")
SRDF = os.path.join(FETCH, "fetch.srdf")
# The arm group's state that reaches through the mobile base (base_link, above the group's base).
THROUGH_THE_BASE = np.array([-0.959, 1.486, 1.623, -0.631, 0.889, -0.514, -0.745])


def test_the_arm_through_the_mobile_base_collides_with_it():
    robot = cyclik.load_robot(URDF, srdf=SRDF, group="arm")
    assert robot.group == "arm"
    assert robot.world_frame == "base_link"
    assert robot.held_values == {"torso_lift_joint": 0.0}
    assert any("87 of 162" in w for w in robot.warnings)
    pairs = cyclik.colliding_pairs(robot.model, cyclik.CollisionData(robot.model),
                                   THROUGH_THE_BASE)
    names = {tuple(sorted(p[:2])) for p in pairs if not p[2]}
    assert ("base_link", "elbow_flex_link") in names
    assert all("base_link" in n for n in names)


def test_python_and_the_tool_give_the_same_pairs():
    tool = os.environ.get("CYCLIK_TOOL")
    if tool is None:
        pytest.skip("CYCLIK_TOOL is not set (ctest sets it)")
    out = subprocess.run([tool, "check", URDF, "--srdf", SRDF, "--group", "arm", "--q"] +
                         [str(v) for v in THROUGH_THE_BASE], capture_output=True, text=True,
                         check=True).stdout
    from_tool = {tuple(sorted(line.split("in contact: ")[1].split(" / ")))
                 for line in out.splitlines() if "in contact: " in line}
    robot = cyclik.load_robot(URDF, srdf=SRDF, group="arm")
    pairs = cyclik.colliding_pairs(robot.model, cyclik.CollisionData(robot.model),
                                   THROUGH_THE_BASE)
    assert {tuple(sorted(p[:2])) for p in pairs} == from_tool
    assert len(from_tool) == 4


def test_held_values_place_the_standing_links():
    low = cyclik.load_robot(URDF, srdf=SRDF, group="arm")
    high = cyclik.load_robot(URDF, srdf=SRDF, group="arm",
                             joint_values={"torso_lift_joint": 0.3})
    lift = high.fixed_links["torso_lift_link"][2, 3] - low.fixed_links["torso_lift_link"][2, 3]
    assert lift == pytest.approx(0.3, abs=1e-12)
    held, ignored = high.held_values_of(["torso_lift_joint", "l_wheel_joint", "shoulder_pan_joint"],
                                        [0.1, 0.0, 0.5])
    assert held == {"torso_lift_joint": 0.1}
    assert ignored == ["l_wheel_joint"]
    with pytest.raises(Exception, match="no_such_link"):
        cyclik.load_robot(URDF, srdf=SRDF, group="arm", excluded_links=["no_such_link"])


def test_srdf_groups_and_a_request(tmp_path):
    assert "arm_with_torso" in cyclik.srdf_groups(SRDF)
    group = cyclik.load_srdf_group(SRDF, URDF, "arm_with_torso")
    assert group["is_chain"] and group["base_link"] == "base_link"
    assert group["variables"][0] == "torso_lift_joint"
    request = tmp_path / "request.yaml"
    names = group["variables"] + ["l_wheel_joint"]
    request.write_text(
        "group_name: arm_with_torso\n"
        "start_state: {joint_state: {name: [%s], position: [%s]}}\n"
        "goal_constraints: [{joint_constraints: [%s]}]\n" % (
            ", ".join(names), ", ".join(["0.1"] * len(names)),
            ", ".join("{joint_name: %s, position: 0.2}" % n for n in group["variables"])))
    raw = cyclik.load_motion_plan_request(str(request))
    assert raw["group_name"] == "arm_with_torso"
    assert raw["start_names"] == names
    robot = cyclik.load_robot(URDF, srdf=SRDF, group=raw["group_name"])
    read = cyclik.load_motion_plan_request(str(request), robot)
    assert np.allclose(read["start"], 0.1) and np.allclose(read["goal"], 0.2)
    with pytest.raises(Exception, match="both_arms|no group"):
        cyclik.load_srdf_group(SRDF, URDF, "both_arms")
