# expect: error walkers[0].params.w_rl
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"w_rl": true}}], "output": {"rerun": false, "figures": false}}