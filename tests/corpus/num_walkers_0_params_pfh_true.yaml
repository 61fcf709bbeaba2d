# expect: error walkers[0].params.pfh
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"pfh": true}}], "output": {"rerun": false, "figures": false}}