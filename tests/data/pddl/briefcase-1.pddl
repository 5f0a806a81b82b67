; Take the paper to the office, out of the case. Optimal: put-in paper home, move home office,
; take-out paper = 3 steps (the paper moves only inside the case, must get in and then out).
(define (problem briefcase-1)
  (:domain briefcase)
  (:objects office - place paper - portable)
  (:init (at case home) (at paper home))
  (:goal (and (at paper office) (not (in paper)))))
