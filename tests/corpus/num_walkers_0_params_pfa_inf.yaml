# expect: error walkers[0].params.pfa
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"pfa": .inf}}], "output": {"rerun": false, "figures": false}}