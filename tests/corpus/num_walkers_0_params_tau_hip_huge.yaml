# expect: either walkers[0].params.tau_hip
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"tau_hip": 1e+308}}], "output": {"rerun": false, "figures": false}}