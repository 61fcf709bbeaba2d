# expect: error walkers[0].params.pfh
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"pfh": .nan}}], "output": {"rerun": false, "figures": false}}