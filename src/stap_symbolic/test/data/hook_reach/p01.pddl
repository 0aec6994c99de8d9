; The reference's problem: the hook in the workspace, the red box anywhere on the table.
(define (problem hook_reach_tamp0)
  (:domain hook_reach)
  (:objects hook - tool
            red_box - box)
  (:init (on hook table) (on red_box table) (inworkspace hook))
  (:goal (inhand red_box)))
