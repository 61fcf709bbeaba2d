# expect: error walkers[0].params.beta
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"beta": .inf}}], "output": {"rerun": false, "figures": false}}