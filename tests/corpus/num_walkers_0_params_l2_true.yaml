# expect: error walkers[0].params.l2
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"l2": true}}], "output": {"rerun": false, "figures": false}}