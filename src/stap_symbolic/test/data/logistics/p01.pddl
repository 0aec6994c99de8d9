; One package within a city.
(define (problem logistics-city)
  (:domain logistics)
  (:objects c1 - city a1 - airport l1 - location t1 - truck p1 - package)
  (:init (in-city a1 c1) (in-city l1 c1) (at t1 a1) (at p1 l1))
  (:goal (at p1 a1)))
