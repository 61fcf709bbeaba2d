# expect: either walkers[0].params.bg
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"bg": 5e-324}}], "output": {"rerun": false, "figures": false}}