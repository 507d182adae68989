(define (domain Mini)
  (:requirements :strips :typing)
  (:types rover waypoint - object camera)
  (:constants base - waypoint)
  (:predicates (at ?r - rover ?w - waypoint) (link ?a ?b - waypoint) (ready))
  (:action move
    :parameters (?r - rover ?from ?to - waypoint)
    :precondition (and (at ?r ?from) (link ?from ?to) (not (at ?r ?to)))
    :effect (and (not (at ?r ?from)) (at ?r ?to))))
