# expect: error walkers[0].params.pfa
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"pfa": .nan}}], "output": {"rerun": false, "figures": false}}