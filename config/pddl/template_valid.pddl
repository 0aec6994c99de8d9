; The dataset pipeline's template domain of valid calls (the reference's template_valid_domain.pddl, from its
; description, stap_reference.md §4.2 and §10.1): the calls stap_data executes and labels. pick: the hand
; empty and a on b; place: a in hand, b unmovable (the table or the rack); pull: the hook in hand, the box on
; the table; push: as pull, with the rack beyond the workspace. A test checks that stap_data's valid calls
; are exactly the ones this domain admits, in every symbolic state of the pipeline.
(define (domain template_valid)
  (:requirements :strips :typing :equality :negative-preconditions :universal-preconditions)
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
    :precondition (and (on ?a ?b) (forall (?c - movable) (not (inhand ?c))))
    :effect (and (inhand ?a) (not (on ?a ?b))))
  (:action place
    :parameters (?a - movable ?b - unmovable)
    :precondition (inhand ?a)
    :effect (and (not (inhand ?a)) (on ?a ?b)))
  (:action pull
    :parameters (?a - box ?b - tool)
    :precondition (and (inhand ?b) (on ?a table))
    :effect (inworkspace ?a))
  (:action push
    :parameters (?a - box ?b - tool ?c - rack)
    :precondition (and (inhand ?b) (on ?a table) (beyondworkspace ?c))
    :effect (under ?a ?c)))
