; Two boxes, the blue one stacked on the red one: the red box needs the blue one moved first.
(define (problem hook_reach_stacked)
  (:domain hook_reach)
  (:objects hook - tool
            red_box blue_box - box)
  (:init (on hook table) (on red_box table) (on blue_box red_box) (inworkspace hook))
  (:goal (and (inhand red_box) (inworkspace red_box))))
