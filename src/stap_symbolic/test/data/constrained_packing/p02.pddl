; With a hook, so that pull grounds (and, changing nothing, never extends a loopless plan); two boxes.
(define (problem constrained_packing_hook)
  (:domain constrained_packing)
  (:objects rack - unmovable
            hook - tool
            red_box cyan_box - box)
  (:init (on hook table) (on red_box table) (on cyan_box red_box))
  (:goal (and (on red_box rack) (on cyan_box rack))))
