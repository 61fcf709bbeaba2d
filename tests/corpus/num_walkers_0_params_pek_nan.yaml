# expect: error walkers[0].params.pek
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"pek": .nan}}], "output": {"rerun": false, "figures": false}}