# expect: error dt
{"name": "b", "duration": 0.3, "walkers": [{"name": "a"}], "output": {"rerun": false, "figures": false}, "dt": 5e-324}