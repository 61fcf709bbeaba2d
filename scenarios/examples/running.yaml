# §6-4: a higher tonic input gives running (flight phases instead of double support). u0 is
# ramped from the walk at 5.5 to 8.0 over 10 s: the walker switches to a steady run (flight
# ~22% of the stride, 2.0 m/s). The paper shows running at 8.3; in this model running at 8.3
# is lost within seconds, from rest (falls at ~1.8 s) or by ramp, through a growing alternation
# of long and short steps (see README, "The u0 study"). 8.0 is the highest value held for 60 s.
name: running
duration: 40.0
walkers:
  - name: a
schedule:
  - {walker: a, time: 5.0, set: {u0: 8.0}, ramp: 10.0}
analysis: {start: 25.0}
