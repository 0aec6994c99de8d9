; Three places; everything ends at school and nothing stays in the briefcase.
(define (problem briefcase-3)
  (:domain briefcase)
  (:objects home office school - location paycheck dictionary - portable)
  (:init (at briefcase home) (at paycheck office) (at dictionary home))
  (:goal (and (at paycheck school) (at dictionary school)
              (forall (?p - portable) (not (in ?p))))))
