; Two short towers swap their tops.
(define (problem bw-swap)
  (:domain blocksworld)
  (:objects a b c d)
  (:init (clear a) (clear c) (on a b) (on c d) (ontable b) (ontable d) (handempty))
  (:goal (and (on a d) (on c b))))
