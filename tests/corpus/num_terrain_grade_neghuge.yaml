# expect: either terrain.grade
{"name": "t", "duration": 0.3, "walkers": [{"name": "a"}], "output": {"rerun": false, "figures": false}, "terrain": {"type": "slope", "grade": -1e+308, "start": 1.0}}