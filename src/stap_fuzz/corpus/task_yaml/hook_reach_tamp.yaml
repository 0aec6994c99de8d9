# Hook Reach TAMP (the reference's sim_domains/hook_reach/tamp0.yaml): the table, the hook in the workspace
# and the red box anywhere on the table. A PDDL goal instead of a skeleton: the task planner proposes the
# skeletons (pick the box directly, or fetch it with the hook) and STAP's predicted success picks one.
name: hook_reach_tamp
description: Hold the red box; when it is out of reach, fetch it with the hook first.
domain: hook_reach                 # config/pddl/hook_reach.pddl
goal: (inhand red_box)             # PDDL, over the scene's objects; the initial state is read from the scene
max_depth: 4                       # the reference's evaluation
objects: [table, hook, red_box]
initial_state:
  - free(hook)
  - free(red_box)
  - inworkspace(hook)
  - on(hook, table)
  - on(red_box, table)
