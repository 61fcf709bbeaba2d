# expect: error walkers[0].params.M
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"M": .inf}}], "output": {"rerun": false, "figures": false}}