; The dataset pipeline's template domain of invalid calls (the reference's template_invalid_domain.pddl):
; every type-correct call that template_valid.pddl does not admit, for the invalid set (uniform actions,
; never simulated, reward 0; evaluation plots only). Each precondition is the negation of the valid one.
(define (domain template_invalid)
  (:requirements :strips :typing :equality :negative-preconditions :universal-preconditions
                 :existential-preconditions :disjunctive-preconditions)
  (:types tool box - movable
          rack - unmovable
          movable unmovable - physobj)
  (:constants table - unmovable)
  (:predicates (inhand ?a - movable)
               (on ?a - movable ?b - physobj)
               (under ?a - movable ?b - rack)
               (inworkspace ?a - physobj)
               (beyondworkspace ?a - physobj)
               (aligned ?a - physobj)
               (poslimit ?a - rack))
  (:action pick
    :parameters (?a - movable ?b - physobj)
    :precondition (not (and (on ?a ?b) (forall (?c - movable) (not (inhand ?c)))))
    :effect (and ))
  (:action place
    :parameters (?a - movable ?b - unmovable)
    :precondition (not (inhand ?a))
    :effect (and ))
  (:action pull
    :parameters (?a - box ?b - tool)
    :precondition (not (and (inhand ?b) (on ?a table)))
    :effect (and ))
  (:action push
    :parameters (?a - box ?b - tool ?c - rack)
    :precondition (not (and (inhand ?b) (on ?a table) (beyondworkspace ?c)))
    :effect (and )))
