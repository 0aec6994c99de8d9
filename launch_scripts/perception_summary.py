#!/usr/bin/env python3
"""Prints what perception_demo.sh shows of a solve_v2 reply (stapctl call YAML): the initial scene as perceived
against the true one (a sim/reset reply of the same task and seed), the executed steps and the outcome.

    perception_summary.py PERCEIVED_REPLY.yaml TRUE_RESET.yaml [FROM_TRUTH_REPLY.yaml]
"""
import math
import sys

import yaml


def load(path):
    with open(path) as f:
        return yaml.safe_load(f)


def objects(snapshot):
    return {o["name"]: o for o in snapshot["state"]["objects"]}


def outcome(reply, label):
    print(f"{label}: solve status {reply['solve_status']}, status {reply['status']['code']}"
          + (f" ({reply['status']['message']})" if reply["status"]["message"] else ""))
    for i, step in enumerate(reply.get("steps") or [], 1):
        call = step["call"]
        result = "success" if step["reward"] == 1 else f"FAILED {step['failure_reason']}"
        print(f"  {i}. {call['skill']}({', '.join(call['arguments'])})  predicted Q={step['predicted_q']:.3f}  "
              f"actual: {result}")
    print(f"  task success: {'yes' if reply['success'] else 'no'} (sub-goal completion "
          f"{reply['subgoal_completion']:.2f}), predicted success {reply['predicted_success']:.3f}, "
          f"{reply['total_time_s']:.1f} s")


def main():
    if len(sys.argv) not in (3, 4):
        sys.exit(__doc__)
    perceived = load(sys.argv[1])
    truth = objects(load(sys.argv[2])["snapshot"])
    seen = objects(perceived["initial_snapshot"])
    print("initial scene, perceived against true (position error, yaw error):")
    for name, true in truth.items():
        if name not in seen:
            print(f"  {name:<11} not seen")
            continue
        p, t = seen[name]["position"], true["position"]
        error = math.dist([p["x"], p["y"], p["z"]], [t["x"], t["y"], t["z"]])
        # The yaw error as the planner meets it: the robot executes in its own frame of the object, so a box
        # perceived a quarter turn off (which the camera cannot tell for a square footprint) is an error here.
        delta = seen[name]["axis_angle"]["z"] - true["axis_angle"]["z"]
        yaw = abs((delta + math.pi) % (2 * math.pi) - math.pi)
        print(f"  {name:<11} ({p['x']:.4f}, {p['y']:.4f}, {p['z']:.4f})  error {1000 * error:5.1f} mm"
              f"  yaw {math.degrees(yaw):5.1f} deg")
    outcome(perceived, "from perception")
    if len(sys.argv) == 4:
        outcome(load(sys.argv[3]), "from the true state")


if __name__ == "__main__":
    main()
