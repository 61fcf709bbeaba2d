# expect: error walkers[0].params.pfk
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"pfk": true}}], "output": {"rerun": false, "figures": false}}