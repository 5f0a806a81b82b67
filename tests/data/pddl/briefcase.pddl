; Briefcase world: moving the case moves what is in it (conditional effects, forall, negative
; preconditions, subtypes, a constant; written for macrogen's tests).
(define (domain briefcase)
  (:requirements :strips :typing :negative-preconditions :equality :conditional-effects)
  (:types place thing - object portable - thing)
  (:constants case - thing home - place)
  (:predicates (at ?t - thing ?p - place) (in ?x - portable) (locked))
  (:action move
    :parameters (?from ?to - place)
    :precondition (and (at case ?from) (not (= ?from ?to)))
    :effect (and (at case ?to) (not (at case ?from))
                 (forall (?x - portable)
                   (when (in ?x) (and (at ?x ?to) (not (at ?x ?from)))))))
  (:action put-in
    :parameters (?x - portable ?p - place)
    :precondition (and (at ?x ?p) (at case ?p) (not (in ?x)) (not (locked)))
    :effect (in ?x))
  (:action take-out
    :parameters (?x - portable)
    :precondition (and (in ?x) (not (locked)))
    :effect (not (in ?x)))
  (:action lock
    :parameters ()
    :precondition (and (not (locked)) (at case home))
    :effect (locked))
  (:action unlock
    :parameters ()
    :precondition (locked)
    :effect (not (locked))))
