; Hook Reach TAMP problem (the reference's tamp0_problem.pddl): the hook in the workspace, the red box
; anywhere on the table. Solving it over a scene (hook_reach_tamp.yaml) replaces :init by the scene's state.
(define (problem hook_reach_tamp)
  (:domain hook_reach)
  (:objects hook - tool
            red_box - box)
  (:init (on hook table) (on red_box table) (inworkspace hook))
  (:goal (inhand red_box)))
