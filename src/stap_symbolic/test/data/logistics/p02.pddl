; Two cities, two packages, one airplane.
(define (problem logistics-2x2)
  (:domain logistics)
  (:objects c1 c2 - city a1 a2 - airport l1 l2 - location t1 t2 - truck plane - airplane p1 p2 - package)
  (:init (in-city a1 c1) (in-city l1 c1) (in-city a2 c2) (in-city l2 c2)
         (at t1 a1) (at t2 a2) (at plane a1) (at p1 l1) (at p2 a2))
  (:goal (and (at p1 l2) (at p2 l1))))
