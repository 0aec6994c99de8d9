; The table domain: the four primitives over the geometric predicates of the simulated cell, for goals given
; over any scene (`stapctl solve --goal`). Types follow the reference's TAMP domains (physobj > movable >
; tool/box, unmovable) with the rack as an unmovable type of its own, so that push names it. Like the
; reference, pick does not require the workspace: STAP's Q-values decide whether a direct pick can work. Push,
; as in the dataset pipeline's template domain, needs the rack beyond the workspace.
(define (domain table)
  (:requirements :strips :typing :equality :negative-preconditions :universal-preconditions)
  (:types tool box - movable
          rack - unmovable
          movable unmovable - physobj)
  (:constants table - unmovable)
  (:predicates (inhand ?a - movable)
               (on ?a - movable ?b - physobj)
               (inworkspace ?a - physobj)
               (beyondworkspace ?a - physobj)
               (under ?a - movable ?b - rack))
  (:action pick
    :parameters (?a - movable ?b - physobj)
    :precondition (and (on ?a ?b)
                       (forall (?c - movable) (not (inhand ?c)))
                       (forall (?c - movable) (not (on ?c ?a))))
    :effect (and (inhand ?a) (not (on ?a ?b))
                 (forall (?c - rack) (not (under ?a ?c)))))
  (:action place
    :parameters (?a - movable ?b - physobj)
    :precondition (and (not (= ?a ?b)) (inhand ?a))
    :effect (and (not (inhand ?a)) (on ?a ?b)))
  (:action pull
    :parameters (?a - box ?b - tool)
    :precondition (and (inhand ?b) (on ?a table))
    :effect (and (inworkspace ?a) (not (beyondworkspace ?a))))
  (:action push
    :parameters (?a - box ?b - tool ?c - rack)
    :precondition (and (inhand ?b) (on ?a table) (beyondworkspace ?c))
    :effect (and (under ?a ?c) (not (inworkspace ?a)))))
