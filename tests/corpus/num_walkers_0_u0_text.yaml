# expect: error walkers[0].u0
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "u0": "5"}], "output": {"rerun": false, "figures": false}}