# expect: error walkers[0].params.bk
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"bk": "5"}}], "output": {"rerun": false, "figures": false}}