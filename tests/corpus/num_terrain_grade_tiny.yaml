# expect: either terrain.grade
{"name": "t", "duration": 0.3, "walkers": [{"name": "a"}], "output": {"rerun": false, "figures": false}, "terrain": {"type": "slope", "grade": 5e-324, "start": 1.0}}