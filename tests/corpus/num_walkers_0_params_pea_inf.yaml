# expect: error walkers[0].params.pea
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"pea": .inf}}], "output": {"rerun": false, "figures": false}}