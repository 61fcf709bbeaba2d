# expect: either walkers[0].params.tau_hip
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"tau_hip": 5e-324}}], "output": {"rerun": false, "figures": false}}