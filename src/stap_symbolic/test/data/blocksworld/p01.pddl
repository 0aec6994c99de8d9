; Sussman's anomaly.
(define (problem bw-sussman)
  (:domain blocksworld)
  (:objects a b c)
  (:init (clear b) (clear c) (ontable a) (ontable b) (on c a) (handempty))
  (:goal (and (on a b) (on b c))))
