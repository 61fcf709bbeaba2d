# expect: error walkers[0].params.I2
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"I2": .inf}}], "output": {"rerun": false, "figures": false}}