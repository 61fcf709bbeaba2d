# expect: error walkers[0].params.bg
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"bg": "5"}}], "output": {"rerun": false, "figures": false}}