; Hook Reach TAMP domain (the reference's tamp0, written from its description): a tool can pull a box into
; the workspace. Pick does not require the workspace, so a direct pick stays a candidate for STAP to reject.
(define (domain hook_reach)
  (:requirements :strips :typing :equality :negative-preconditions :universal-preconditions)
  (:types tool box - movable
          movable unmovable - physobj)
  (:constants table - unmovable)
  (:predicates (inhand ?a - movable)
               (on ?a - movable ?b - physobj)
               (inworkspace ?a - physobj))
  (:action pick
    :parameters (?a - movable ?b - physobj)
    :precondition (and (on ?a ?b)
                       ; nothing in hand: the quantified ?b shadows the parameter ?b
                       (forall (?b - movable) (not (inhand ?b)))
                       (forall (?c - movable) (not (on ?c ?a))))
    :effect (and (inhand ?a)
                 (forall (?c - physobj) (not (on ?a ?c)))))
  (:action place
    :parameters (?a - movable ?b - physobj)
    :precondition (and (not (= ?a ?b)) (inhand ?a))
    :effect (and (not (inhand ?a)) (on ?a ?b)))
  (:action pull
    :parameters (?a - movable ?b - movable)
    :precondition (and (not (= ?a ?b)) (inhand ?b) (on ?a table))
    :effect (inworkspace ?a)))
