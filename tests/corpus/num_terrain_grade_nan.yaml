# expect: error terrain.grade
{"name": "t", "duration": 0.3, "walkers": [{"name": "a"}], "output": {"rerun": false, "figures": false}, "terrain": {"type": "slope", "grade": .nan, "start": 1.0}}