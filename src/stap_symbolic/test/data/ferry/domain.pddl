; Ferry: one car at a time across a set of ports (classic untyped formulation with static type predicates).
(define (domain ferry)
  (:requirements :strips :equality :negative-preconditions)
  (:predicates (not-eq ?x ?y) (car ?c) (place ?p) (at-ferry ?p) (at ?c ?p) (empty-ferry) (on ?c))
  (:action sail
    :parameters (?from ?to)
    :precondition (and (place ?from) (place ?to) (at-ferry ?from) (not (= ?from ?to)))
    :effect (and (at-ferry ?to) (not (at-ferry ?from))))
  (:action board
    :parameters (?car ?place)
    :precondition (and (car ?car) (place ?place) (at ?car ?place) (at-ferry ?place) (empty-ferry))
    :effect (and (on ?car) (not (at ?car ?place)) (not (empty-ferry))))
  (:action debark
    :parameters (?car ?place)
    :precondition (and (car ?car) (place ?place) (on ?car) (at-ferry ?place))
    :effect (and (at ?car ?place) (empty-ferry) (not (on ?car)))))
