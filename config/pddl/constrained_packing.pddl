; Constrained Packing TAMP domain (the reference's, written from its description, stap_reference.md §4.2):
; boxes go onto the rack. Place only onto unmovable targets; pick has no "nothing on top" check (commented
; out in the reference); pull is typed box/tool and changes nothing here. `or` and `exists` are used without
; declaring them, as the reference does.
(define (domain constrained_packing)
  (:requirements :strips :typing :equality :negative-preconditions)
  (:types tool box - movable
          movable unmovable - physobj)
  (:constants table - unmovable)
  (:predicates (inhand ?a - movable)
               (on ?a - movable ?b - physobj))
  (:action pick
    :parameters (?a - movable ?b - physobj)
    :precondition (and (on ?a ?b)
                       (not (exists (?c - movable) (inhand ?c))))
    :effect (and (inhand ?a) (not (on ?a ?b))))
  (:action place
    :parameters (?a - movable ?b - unmovable)
    :precondition (and (inhand ?a) (not (= ?a ?b)))
    :effect (and (not (inhand ?a)) (on ?a ?b)))
  (:action pull
    :parameters (?a - box ?b - tool)
    :precondition (and (inhand ?b) (on ?a table))
    :effect (and )))
