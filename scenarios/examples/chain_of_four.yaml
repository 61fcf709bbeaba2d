# A row of four walkers with graded leg lengths (0, 3, 6, 9% longer), each coupled to its
# neighbours only (topology: chain). Does the lock propagate along the row? summary.json's
# sync block has every pair, neighbours and not. The lock spreads along the row slowly: 20 s
# after switch-on the row is still two locked pairs; by 50 s all neighbours are locked.
name: chain_of_four
duration: 80.0
walkers:
  - {name: w0, start: {x: 0.0, spread: 0.25}}
  - {name: w1, params: {l1: 0.515, l2: 0.618}, start: {x: -0.3, lead: left, spread: 0.25}}
  - {name: w2, params: {l1: 0.530, l2: 0.636}, start: {x: -0.6, spread: 0.25}}
  - {name: w3, params: {l1: 0.545, l2: 0.654}, start: {x: -0.9, lead: left, spread: 0.25}}
coupling:
  start: 10.0
  topology: chain
analysis: {start: 60.0}
output: {log_rate: 50}
