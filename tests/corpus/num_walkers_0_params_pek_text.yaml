# expect: error walkers[0].params.pek
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"pek": "5"}}], "output": {"rerun": false, "figures": false}}