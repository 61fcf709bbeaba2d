# expect: error walkers[0].params.tau_knee_ankle
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"tau_knee_ankle": .inf}}], "output": {"rerun": false, "figures": false}}