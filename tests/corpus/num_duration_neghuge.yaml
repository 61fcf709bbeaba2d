# expect: either duration
{"name": "t", "duration": -1e+308, "walkers": [{"name": "a"}], "output": {"rerun": false, "figures": false}}