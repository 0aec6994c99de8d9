; Hook Reach TAMP domain (the reference's sim_domains/hook_reach/tamp0_domain.pddl, written from its
; description, stap_reference.md §4.2): a tool pulls a box into the workspace. Pick does not require the
; workspace, so "pick the box directly" stays a candidate that STAP's Q-values must reject when the box is
; out of reach.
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
