(define (problem roverprob1) (:domain Rover)
(:objects general - Lander colour - Mode rover0 - Rover waypoint0 waypoint1 - Waypoint objective0 - Objective)
(:init (visible waypoint0 waypoint1) (at rover0 waypoint0) ; comment
 (at_lander general waypoint0))
(:goal (and (communicated_soil_data waypoint1) (not (at rover0 waypoint0))))
(:metric minimize (+ (total-cost) (* 2 (fuel))))
)
