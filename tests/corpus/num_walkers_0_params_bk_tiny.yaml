# expect: either walkers[0].params.bk
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"bk": 5e-324}}], "output": {"rerun": false, "figures": false}}