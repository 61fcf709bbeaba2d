# expect: error walkers[0].params.kk
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"kk": "5"}}], "output": {"rerun": false, "figures": false}}