; Constrained Packing TAMP problem (the reference's): the rack and four boxes, cyan stacked on yellow; any
; one box on the rack is enough. Solving it over a scene (constrained_packing_tamp.yaml) replaces :init by the
; scene's state.
(define (problem constrained_packing_tamp)
  (:domain constrained_packing)
  (:objects rack - unmovable
            red_box yellow_box cyan_box blue_box - box)
  (:init (on red_box table) (on yellow_box table) (on cyan_box yellow_box) (on blue_box table))
  (:goal (or (on red_box rack) (on yellow_box rack) (on cyan_box rack) (on blue_box rack))))
