# expect: error walkers[0].params.peh
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"peh": true}}], "output": {"rerun": false, "figures": false}}