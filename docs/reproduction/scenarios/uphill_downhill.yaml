name: uphill_downhill
duration: 40.0
terrain:
  type: profile
  points:
  - - -10.0
    - 0.0
  - - 5.0
    - 0.0
  - - 15.0
    - 0.5
  - - 25.0
    - 0.0
  - - 200.0
    - 0.0
walkers:
- name: a
output:
  rerun: false
