# expect: error walkers[0].params.w_fe
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"w_fe": true}}], "output": {"rerun": false, "figures": false}}