# expect: either duration
{"name": "t", "duration": 5e-324, "walkers": [{"name": "a"}], "output": {"rerun": false, "figures": false}}