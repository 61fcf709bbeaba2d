# expect: error walkers[0].u0
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "u0": -.inf}], "output": {"rerun": false, "figures": false}}