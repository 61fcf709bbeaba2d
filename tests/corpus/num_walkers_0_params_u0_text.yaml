# expect: error walkers[0].params.u0
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"u0": "5"}}], "output": {"rerun": false, "figures": false}}