# expect: error walkers[0].params.g
{"name": "t", "duration": 0.3, "walkers": [{"name": "a", "params": {"g": -.inf}}], "output": {"rerun": false, "figures": false}}